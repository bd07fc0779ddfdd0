"""The committed docs/reproductions/hashemipour-2014.md is what the shipped scenarios give."""

import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SUSP = ROOT / "target" / "release" / "susp"


@pytest.mark.skipif(not SUSP.exists(), reason="needs the release CLI (cargo build --release -p susp-cli)")
def test_reproduction_doc_is_current():
    script = ROOT / "scripts" / "reports" / "reproduce_hashemipour_2014.py"
    r = subprocess.run([sys.executable, str(script), "--check", "--susp", str(SUSP)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
