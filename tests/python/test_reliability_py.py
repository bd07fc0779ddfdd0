"""The Python side of reliability: nothing crashes the interpreter, nothing wrong comes back silently.

* self-containing or absurdly deep dicts and lists raise ScenarioError naming the key path
  (each case runs in a subprocess, so a SIGSEGV is a failed test instead of a dead pytest);
* ``susp.road`` refuses non-finite and out-of-range times, bounds the work of a filtered-noise
  road and honours Ctrl-C while generating one;
* OSError from a log that cannot be written carries ``errno`` and ``filename``;
* a one-line str that names no file says "no such file" (FileNotFoundError).
"""

from __future__ import annotations

import errno
import json
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import susp

GOOD: dict[str, Any] = {
    "name": "good",
    "sim": {"duration": 0.2, "dt": 1e-3},
    "vehicle": {"model": "quarter-car"},
    "road": {"kind": "sine", "amplitude": 0.01, "frequency": 1.0},
}

# A child process: builds the hostile value with SETUP, calls CALL, prints what happened as one
# JSON line. A crash (SIGSEGV, abort) shows as a negative return code.
CHILD = """
import json, sys
import susp
GOOD = {good!r}
{setup}
try:
    {call}
    out = {{"raised": None}}
except susp.ScenarioError as e:
    out = {{"raised": "ScenarioError", "key": e.key, "message": e.message, "line": e.line}}
except BaseException as e:
    out = {{"raised": type(e).__name__, "message": str(e)}}
print(json.dumps(out))
"""


def in_child(setup: str, call: str, timeout: float = 60.0) -> dict[str, Any]:
    code = CHILD.format(good=GOOD, setup=textwrap.dedent(setup), call=call)
    p = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=timeout
    )
    assert p.returncode == 0, f"child died with status {p.returncode}: {p.stderr[-2000:]}"
    out: dict[str, Any] = json.loads(p.stdout.strip().splitlines()[-1])
    return out


# (id, setup, call, expected key path, words expected in the message)
HOSTILE = [
    (
        "dict-contains-itself-as-description",
        'd = {}\nd["x"] = d\nscn = dict(GOOD, description=d)',
        "susp.check(scn)",
        "description.x",
        "contains itself",
    ),
    (
        "scenario-contains-itself",
        'scn = dict(GOOD)\nscn["me"] = scn',
        "susp.run(scn)",
        "me",
        "contains itself",
    ),
    (
        "list-contains-itself",
        "l = [1.0]\nl.append(l)\nscn = dict(GOOD, metrics={'window': l})",
        "susp.run(scn)",
        "metrics.window[1]",
        "contains itself",
    ),
    (
        "road-spec-contains-itself",
        'spec = {"kind": "flat"}\nspec["x"] = [spec]',
        "susp.road(spec, [0.0])",
        "road.x[0]",
        "contains itself",
    ),
    (
        "dicts-nested-10000-deep",
        'd = {}\nfor _ in range(10000):\n    d = {"a": d}\nscn = dict(GOOD, description=d)',
        "susp.check(scn)",
        "description" + ".a" * 63,
        "64 levels",
    ),
    (
        "lists-nested-10000-deep",
        "l = []\nfor _ in range(10000):\n    l = [l]\nscn = dict(GOOD, description=l)",
        "susp.run(scn)",
        "description" + "[0]" * 63,
        "64 levels",
    ),
    (
        "road-spec-nested-10000-deep",
        'd = {}\nfor _ in range(10000):\n    d = {"a": d}\nspec = {"kind": "flat", "d": d}',
        "susp.road(spec, [0.0])",
        "road.d" + ".a" * 63,
        "64 levels",
    ),
    (
        "shared-list-expanding-to-2**40-values",
        "x = [0.0]\nfor _ in range(40):\n    x = [x, x]\nscn = dict(GOOD, description=x)",
        "susp.check(scn)",
        None,
        "more than 1000000 values",
    ),
]


@pytest.mark.parametrize(
    ("setup", "call", "key", "words"),
    [h[1:] for h in HOSTILE],
    ids=[h[0] for h in HOSTILE],
)
def test_hostile_values_raise_scenario_error(
    setup: str, call: str, key: str | None, words: str
) -> None:
    out = in_child(setup, call)
    assert out["raised"] == "ScenarioError", out
    if key is not None:
        assert out["key"] == key
    assert words in out["message"]


def test_shared_but_acyclic_values_are_not_cycles() -> None:
    # The same dict twice (siblings, not ancestors) is not a cycle: the error is the unknown key.
    shared = {"k": 1}
    with pytest.raises(susp.ScenarioError) as info:
        susp.check(dict(GOOD, extra={"a": shared, "b": shared}))
    assert info.value.key.startswith("extra")
    assert "contains itself" not in info.value.message
    window = [0.05, 0.2]
    scn = dict(GOOD, metrics={"window": window})
    assert susp.check(scn)["metrics"]["window"] == window


# ---------------------------------------------------------------------------------------------
# susp.road: times


SPECS = {
    "sine": {"kind": "sine", "amplitude": 0.01, "frequency": 1.0},
    "bump": {"kind": "bump", "height": 0.05, "duration": 0.2, "start": 1.0},
    "harmonic": {"kind": "iso8608", "class": "C", "speed": 20.0},
    "filtered-noise": {"kind": "iso8608", "class": "C", "speed": 20.0, "method": "filtered-noise"},
}


@pytest.mark.parametrize("spec", SPECS.values(), ids=SPECS.keys())
@pytest.mark.parametrize("bad", [math.inf, -math.inf, math.nan, 1e30, 1e6 * (1 + 1e-9), -1.0])
def test_road_refuses_times_it_does_not_support(spec: dict[str, Any], bad: float) -> None:
    with pytest.raises(ValueError) as info:
        susp.road(spec, [0.0, 0.5, bad])
    msg = str(info.value)
    assert "t[2]" in msg and "[0, 1e6] s" in msg


@pytest.mark.parametrize("spec", SPECS.values(), ids=SPECS.keys())
def test_road_samples_are_finite_up_to_the_longest_run(spec: dict[str, Any]) -> None:
    t = np.concatenate([np.linspace(0.0, 10.0, 101), [1e3, 1e4]])
    if spec.get("method") != "filtered-noise":
        t = np.concatenate([t, [1e6]])
    h, v = susp.road(spec, t)
    assert np.isfinite(h).all() and np.isfinite(v).all()
    # The filtered-noise and harmonic roads have a few cm of standard deviation, never more
    # than a metre; the old code returned 1e31 m at t = 1e30 s.
    assert np.abs(h).max() < 1.0


def test_road_results_do_not_depend_on_the_order_of_times() -> None:
    spec = SPECS["filtered-noise"]
    t = np.array([700.0, 0.0, 3.0, 699.99, 1.5])
    h, v = susp.road(spec, t)
    order = np.argsort(t)
    hs, vs = susp.road(spec, t[order])
    assert np.array_equal(h[order], hs) and np.array_equal(v[order], vs)
    for i, s in enumerate(t):
        h1, v1 = susp.road(spec, [s])
        assert h1[0] == h[i] and v1[0] == v[i]


def run_code(code: str, timeout: float = 60.0) -> str:
    """Runs `code` in a child Python (so a hang is a failed test, not a stuck suite)."""
    p = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert p.returncode == 0, f"child died with status {p.returncode}: {p.stderr[-2000:]}"
    return p.stdout.strip()


REFUSED_OR_RETURNED = """
import susp
try:
    susp.road({spec!r}, {t!r})
    print("returned")
except (ValueError, susp.ScenarioError) as e:
    print("refused:", e)
"""


def test_filtered_noise_work_is_bounded() -> None:
    # t * speed / dx = 1e6 * 200 / 1e-3 = 2e11 grid values: refused up front, not an hour of work.
    spec = dict(SPECS["filtered-noise"], speed=200.0, dx=1e-3)
    out = run_code(REFUSED_OR_RETURNED.format(spec=spec, t=[1e6]))
    assert out.startswith("refused:") and "grid values" in out, out


def test_filtered_noise_dx_near_zero_is_refused() -> None:
    # The old code saturated the grid index and returned garbage for dx = 1e-300.
    spec = dict(SPECS["filtered-noise"], dx=1e-300)
    out = run_code(REFUSED_OR_RETURNED.format(spec=spec, t=[1.0]))
    assert out.startswith("refused:"), out


def test_ctrl_c_interrupts_a_long_filtered_noise_road() -> None:
    # 5e9 grid values (minutes of work uninterrupted); SIGINT 0.3 s after the call starts must
    # raise KeyboardInterrupt instead of being held until the road is generated.
    spec = dict(SPECS["filtered-noise"], speed=100.0)
    code = f"""
        import os, signal, threading
        import susp
        threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        try:
            susp.road({spec!r}, [1e6])
            print("finished")
        except KeyboardInterrupt:
            print("interrupted")
        """
    assert run_code(code, timeout=45) == "interrupted"


# ---------------------------------------------------------------------------------------------
# OSError: errno and filename


def test_full_disk_log_has_errno_and_filename() -> None:
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    with pytest.raises(OSError) as info:
        susp.run(GOOD, log="/dev/full")
    assert info.value.errno == errno.ENOSPC
    assert info.value.filename == "/dev/full"
    assert os.strerror(errno.ENOSPC) in str(info.value)


def test_missing_directory_log_has_errno_and_filename(tmp_path: Path) -> None:
    log = tmp_path / "missing-dir" / "x.mcap"
    with pytest.raises(FileNotFoundError) as info:
        susp.run(GOOD, log=log)
    assert info.value.errno == errno.ENOENT
    assert info.value.filename == str(log)


def test_log_under_a_file_has_errno_and_filename(tmp_path: Path) -> None:
    (tmp_path / "file").write_text("x")
    log = tmp_path / "file" / "x.mcap"
    with pytest.raises(NotADirectoryError) as info:
        susp.run(GOOD, log=log)
    assert info.value.errno == errno.ENOTDIR
    assert info.value.filename == str(log)


@pytest.mark.skipif(
    not hasattr(os, "geteuid") or os.geteuid() == 0, reason="root may write anywhere"
)
def test_read_only_directory_log_has_errno_and_filename(tmp_path: Path) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        with pytest.raises(PermissionError) as info:
            susp.run(GOOD, log=ro / "x.mcap")
        assert info.value.errno == errno.EACCES
        assert info.value.filename == str(ro / "x.mcap")
    finally:
        ro.chmod(0o700)


# ---------------------------------------------------------------------------------------------
# A mistyped path is not TOML text


@pytest.mark.parametrize(
    "name",
    [
        "scenarios/alleyne-hedrick/skyhook-sine-1hz",  # .toml forgotten
        "scenarios/no-such.tml",
        "skyhook-sine-1hz",
        "",
        "   ",
        "# a comment = nothing",
        "[sim]",
    ],
)
def test_one_line_str_naming_no_file_is_file_not_found(name: str) -> None:
    for f in (susp.check, susp.run):
        with pytest.raises(FileNotFoundError) as info:
            f(name)
        assert info.value.errno == errno.ENOENT
        assert info.value.filename == name
        assert "no such file" in str(info.value)


def test_one_line_toml_is_still_toml() -> None:
    # An assignment on one line is TOML text: its located error says what is missing.
    with pytest.raises(susp.ScenarioError) as info:
        susp.check('name = "x"')
    assert "sim" in str(info.value)
