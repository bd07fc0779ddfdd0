"""The stubs match the module (stubtest), an example script type-checks against them under
`mypy --strict`, and the example produces its figure."""

from __future__ import annotations

import importlib.util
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
