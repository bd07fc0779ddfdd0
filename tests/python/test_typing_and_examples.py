"""The stubs match the module (stubtest), an example script type-checks against them under
`mypy --strict`, and the example produces its figure."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

from support import ROOT

EXAMPLES = sorted((ROOT / "examples").glob("*.py"))
needs_mypy = pytest.mark.skipif(
    importlib.util.find_spec("mypy") is None, reason="mypy not installed (pip install mypy)"
)


@needs_mypy
def test_stubtest_stubs_match_the_module() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "susp"], capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


@needs_mypy
def test_mypy_strict_accepts_the_examples() -> None:
    assert EXAMPLES
    proc = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", *map(str, EXAMPLES)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


@needs_mypy
def test_mypy_strict_rejects_a_misuse(tmp_path: Path) -> None:
    bad = tmp_path / "bad.py"
    bad.write_text(
        "import susp\n"
        "r = susp.run('x.toml')\n"
        "n: str = r.signals['t']\n"  # an array, not a str
        "susp.run('x.toml', log=3)\n"  # log is a path
    )
    proc = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", str(bad)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 1
    assert proc.stdout.count("error:") == 2, proc.stdout


@pytest.mark.skipif(
    importlib.util.find_spec("matplotlib") is None, reason="matplotlib not installed ([plot] extra)"
)
def test_passive_vs_skyhook_writes_a_png(tmp_path: Path) -> None:
    out = tmp_path / "figure.png"
    proc = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "passive_vs_skyhook.py"), str(out)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out.stat().st_size > 20_000


def test_custom_controller_example_runs_and_logs(tmp_path: Path, susp_bin: Path) -> None:
    """crates/susp-core/examples/custom_controller.rs: a law written outside the crate, run
    through `simulate` with a SimConfig (no TOML), beats passive and writes a readable MCAP with
    its own signal. The example is looked for beside the CLI (`cargo test` builds both into
    target/debug, `cargo build --release` into target/release)."""
    from mcap.reader import make_reader

    exe = susp_bin.parent / "examples" / "custom_controller"
    if not exe.is_file():
        pytest.fail(f"{exe} not built: cargo build [--release] -p susp-core --example custom_controller")
    out = tmp_path / "custom.mcap"
    proc = subprocess.run([str(exe), str(out)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    rows = {line.split()[0]: line.split()[1:] for line in proc.stdout.splitlines()[1:-1]}
    passive, limited = (float(v) for v in rows["sprung_accel_rms"])
    assert 0.0 < limited < passive
    assert float(rows["actuator_force_peak"][1]) <= 400.0 + 1e-9
    with out.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None
        topics = {c.topic for c in summary.channels.values()}
        assert {"/plant", "/control", "/metrics"} <= topics
        control = [json.loads(m.data) for _, ch, m in reader.iter_messages() if ch.topic == "/control"]
    assert len(control) == 601  # 3 s at 200 Hz, both ends
    assert all(abs(c["force"]) <= 400.0 for c in control)
    assert any(abs(c["demand"]) > 400.0 for c in control)
