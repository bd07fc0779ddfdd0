"""The MCAP log the CLI writes, read with the official `mcap` package, and the same log from
`susp.run(..., log=...)`."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from mcap.reader import make_reader

import susp
from conftest import Cli
from support import SCENARIOS

SKYHOOK = next(p for p in SCENARIOS if p.name == "skyhook-sine-1hz.toml")


def read(path: Path) -> tuple[dict[str, Any], list[tuple[str, str, int, bytes]]]:
    """(metadata `susp`, [(topic, schema name, log_time ns, data)])."""
    with path.open("rb") as f:
        reader = make_reader(f)
        meta = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        messages = [
            (ch.topic, schema.name if schema else "", msg.log_time, msg.data)
            for schema, ch, msg in reader.iter_messages(log_time_order=False)
        ]
    return meta["susp"], messages


@pytest.fixture(scope="module")
def cli_log(cli: Cli, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("mcap") / "cli.mcap"
    cli("run", "-o", out, SKYHOOK)
    return out


def test_channels_schemas_and_counts(cli_log: Path) -> None:
    r = susp.run(SKYHOOK)
    n = len(r.signals["t"])
    meta, messages = read(cli_log)
    counts = Counter(topic for topic, *_ in messages)
    assert counts == {"/plant": n, "/road": n, "/control": n, "/metrics": 1, "/log": 1}
    schemas = {topic: schema for topic, schema, *_ in messages}
    assert schemas == {
        "/plant": "susp.Plant",
        "/road": "susp.Road",
        "/control": "susp.Control",
        "/metrics": "susp.Metrics",
        "/log": "foxglove.Log",
    }
    with cli_log.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.statistics is not None
    assert summary.statistics.message_count == 3 * n + 2
    assert meta["scenario_name"] == r.name
    assert meta["susp_version"] == susp.__version__


def test_plant_signal_equals_result_signals(cli_log: Path) -> None:
    r = susp.run(SKYHOOK)
    _, messages = read(cli_log)
    plant = [(t, json.loads(d)) for topic, _, t, d in messages if topic == "/plant"]
    plant.sort(key=lambda m: m[0])
    times_ns = np.array([t for t, _ in plant])
    np.testing.assert_array_equal(times_ns, np.round(r.signals["t"] * 1e9).astype(np.int64))
    for field in ("z_s", "sprung_accel", "susp_travel"):
        logged = np.array([m[field] for _, m in plant])
        assert np.array_equal(logged, r.signals[field]), field
    control = [json.loads(d) for topic, _, _, d in messages if topic == "/control"]
    assert np.array_equal(np.array([m["f_des"] for m in control]), r.signals["f_des"])
    metrics = next(json.loads(d) for topic, _, _, d in messages if topic == "/metrics")
    assert metrics == pytest.approx(r.metrics, rel=0, abs=0)


def test_python_log_equals_cli_log(cli_log: Path, tmp_path: Path) -> None:
    py_log = tmp_path / "py.mcap"
    susp.run(SKYHOOK, log=py_log)
    cli_meta, cli_msgs = read(cli_log)
    py_meta, py_msgs = read(py_log)
    assert py_msgs == cli_msgs
    for k in ("susp_version", "scenario_name", "scenario_file", "scenario_source", "scenario_resolved"):
        assert py_meta[k] == cli_meta[k], k
