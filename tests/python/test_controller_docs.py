"""docs/controllers.md is what scripts/reports/controller_keys.py makes of the controller
registry (`susp list --json`): a kind added to the registry is documented by rerunning the
script, and a page left behind fails here."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from support import ROOT

SCRIPT = ROOT / "scripts" / "reports" / "controller_keys.py"


def test_controller_reference_is_current(susp_bin: Path) -> None:
    proc = subprocess.run(
        [sys.executable, str(SCRIPT), "--check", "--bin", str(susp_bin)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr

