"""Every shipped scenario gives the metrics committed in tests/fixtures/metrics.json, bit for bit
(scripts/metrics_fixture.py generates it): the proof that a refactoring changed no result. A
deliberate change regenerates the fixture in the same commit, with the reason."""

from __future__ import annotations

import copy
import importlib.util
import json
import sys
from pathlib import Path
from types import ModuleType

import pytest

from conftest import CliJson
from support import ROOT, SCENARIOS, scenario_id


def _script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("metrics_fixture", ROOT / "scripts" / "metrics_fixture.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["metrics_fixture"] = mod
    spec.loader.exec_module(mod)
    return mod


SCRIPT = _script()
FIXTURE: dict[str, object] = json.loads(SCRIPT.FIXTURE.read_text())


def test_fixture_covers_exactly_the_shipped_scenarios() -> None:
    assert sorted(FIXTURE) == sorted(SCRIPT.scenario_id(p) for p in SCENARIOS)


@pytest.mark.parametrize("path", SCENARIOS, ids=scenario_id)
def test_metrics_equal_the_fixture(path: Path, cli_json: CliJson) -> None:
    proc = cli_json(path)
    got = SCRIPT.record(proc.returncode, proc.stdout, proc.stderr)
    want = FIXTURE[SCRIPT.scenario_id(path)]
    assert SCRIPT.differences({"s": want}, {"s": got}) == []


def test_a_changed_bit_is_a_difference() -> None:
    """The comparison can fail: one ulp in one metric, a missing scenario, a new one."""
    name, entry = next((k, v) for k, v in FIXTURE.items() if isinstance(v, dict) and "metrics" in v)
    changed = copy.deepcopy(FIXTURE)
    metrics = changed[name]["metrics"]  # type: ignore[index]
    metric = next(k for k, v in metrics.items() if isinstance(v, float) and v != 0.0)
    metrics[metric] = float.fromhex(float(metrics[metric]).hex()) * (1 + 2**-52)
    assert SCRIPT.differences(FIXTURE, changed) != []
    fewer = {k: v for k, v in FIXTURE.items() if k != name}
    assert len(SCRIPT.differences(FIXTURE, fewer)) == 1
    assert len(SCRIPT.differences(fewer, FIXTURE)) == 1
    assert entry == FIXTURE[name]
