"""The committed docs/reproductions/hashemipour-2014.md is what the shipped scenarios give."""

import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_reproduction_doc_is_current(susp_bin: pathlib.Path) -> None:
    script = ROOT / "scripts" / "reports" / "reproduce_hashemipour_2014.py"
    r = subprocess.run([sys.executable, str(script), "--check", "--susp", str(susp_bin)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
