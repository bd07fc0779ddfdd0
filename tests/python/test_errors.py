"""Each exception type for a matching bad input, with its attributes set."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest

import susp
from support import SCENARIOS

BAD_KEY = """name = "bad-key"

[sim]
duration = 1.0
dtt = 1e-3

[vehicle]
model = "quarter-car"

[road]
kind = "flat"
"""

GOOD: dict[str, Any] = {
    "name": "good",
    "sim": {"duration": 1.0, "dt": 1e-3},
    "vehicle": {"model": "quarter-car"},
    "road": {"kind": "sine", "amplitude": 0.01, "frequency": 1.0},
}

# The Lyapunov law of Hashemipour et al. 2014 on a body 100 kg lighter and a tyre 40 % softer
# than its model, unlimited spool: the loop is unstable and the state grows past f64 (t ≈ 0.95 s).
DIVERGING: dict[str, Any] = {
    "name": "diverges",
    "sim": {"duration": 1.0, "dt": 1e-4},
    "vehicle": {"model": "quarter-car-hydraulic", "preset": "hashemipour-2014", "tyre_contact": "bilateral", "ms": 190.0, "kt": 114000.0},
    "road": {"kind": "bump", "height": 0.05, "length": 5.0, "speed": 10.0, "start": 0.25},
    "controller": {"kind": "lyapunov"},
}


def with_(base: dict[str, Any], table: str, **keys: Any) -> dict[str, Any]:
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
    out[table] = {**out.get(table, {}), **keys}
    return out


def test_hierarchy() -> None:
    assert issubclass(susp.SuspError, Exception)
    assert issubclass(susp.ScenarioError, susp.SuspError)
    assert issubclass(susp.SimulationError, susp.SuspError)
    assert susp.ScenarioError.__module__ == "susp"


def test_unknown_key_in_toml_text() -> None:
    with pytest.raises(susp.ScenarioError) as info:
        susp.run(BAD_KEY)
    e = info.value
    assert (e.line, e.column, e.key) == (5, 1, "sim.dtt")
    assert e.file is None
    assert e.help is not None and "`dt`" in e.help
    assert "dtt" in e.message
    assert str(e).startswith("<scenario>:5:1: `sim.dtt`: ")


def test_scenario_error_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "range.toml"
    path.write_text(SCENARIOS[0].read_text().replace("duration = ", "duration = -", 1))
    with pytest.raises(susp.ScenarioError) as info:
        susp.check(path)
    e = info.value
    assert e.file == str(path)
    assert e.key == "sim.duration"
    assert e.line >= 1 and e.column >= 1
    assert str(e).startswith(f"{path}:{e.line}:{e.column}: ")


def test_toml_syntax_error() -> None:
    with pytest.raises(susp.ScenarioError) as info:
        susp.check('name = "x"\n[sim\nduration = 1.0\n')
    assert info.value.line == 2


def test_wrong_type_in_dict() -> None:
    with pytest.raises(susp.ScenarioError) as info:
        susp.run(with_(GOOD, "sim", duration="long"))
    e = info.value
    assert e.key == "sim.duration"
    assert e.line >= 1  # in the dict's TOML rendering


def test_unknown_road_kind_in_dict() -> None:
    with pytest.raises(susp.ScenarioError) as info:
        susp.check(with_(GOOD, "road", kind="sinus"))
    assert info.value.key == "road.kind"
    assert info.value.help is not None and "sine" in info.value.help


def test_unconvertible_dict_value() -> None:
    with pytest.raises(susp.ScenarioError) as info:
        susp.run(with_(GOOD, "road", amplitude=None))
    e = info.value
    assert (e.key, e.line, e.column) == ("road.amplitude", 0, 0)
    assert "NoneType" in e.message


def test_numpy_scalars_are_accepted() -> None:
    import numpy as np

    a = susp.run(GOOD)
    b = susp.run(with_(GOOD, "road", amplitude=np.float64(0.01), frequency=np.int64(1)))
    assert a.metrics == b.metrics


def test_road_spec_error() -> None:
    with pytest.raises(susp.ScenarioError) as info:
        susp.road({"kind": "sine", "amplitud": 0.01, "frequency": 1.0}, [0.0])
    assert info.value.key == "road.amplitud"


def test_simulation_error_attributes() -> None:
    with pytest.raises(susp.SimulationError) as info:
        susp.run(DIVERGING)
    e = info.value
    assert e.kind == "non-finite"
    assert e.state == "z_s"
    assert isinstance(e.time, float) and 0.0 < e.time < 2.0
    assert f"t = {e.time:.6f} s" in str(e)


def test_simulation_error_leaves_a_partial_log(tmp_path: Path) -> None:
    log = tmp_path / "partial.mcap"
    with pytest.raises(susp.SimulationError) as info:
        susp.run(DIVERGING, log=log)
    assert "partial log" in str(info.value)
    assert log.stat().st_size > 0


def test_missing_file_is_file_not_found() -> None:
    with pytest.raises(FileNotFoundError) as info:
        susp.run("no/such/scenario.toml")
    assert info.value.filename == "no/such/scenario.toml"
    assert not isinstance(info.value, susp.SuspError)


def test_directory_is_not_a_scenario(tmp_path: Path) -> None:
    with pytest.raises(IsADirectoryError):
        susp.check(tmp_path)
    with pytest.raises(IsADirectoryError):
        susp.check(str(tmp_path))


def test_unwritable_log(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError) as info:
        susp.run(GOOD, log=tmp_path / "missing-dir" / "x.mcap")
    assert info.value.filename == str(tmp_path / "missing-dir" / "x.mcap")
    with pytest.raises(IsADirectoryError):
        susp.run(GOOD, log=tmp_path)


@pytest.mark.parametrize("bad", [42, None, b"name = 'x'", ["a"]])
def test_wrong_argument_type(bad: Any) -> None:
    with pytest.raises(TypeError):
        susp.run(bad)


def test_road_times_must_be_one_dimensional() -> None:
    with pytest.raises((TypeError, ValueError)):
        susp.road({"kind": "flat"}, [[0.0, 1.0]])


def test_class_defaults_exist() -> None:
    e = susp.SimulationError("raised from Python")
    assert math.isnan(e.time) and e.state is None
    s = susp.ScenarioError("raised from Python")
    assert (s.line, s.column, s.key, s.file, s.help) == (0, 0, "", None, None)
