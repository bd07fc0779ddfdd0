"""docs/mpc.md cannot drift from the shipped MPC scenarios: its comparison table is what
scripts/reports/mpc_table.py computes from the metrics of scenarios/mpc/ (solve-time columns
excluded) — those of tests/fixtures/metrics.json, which test_metrics_fixture.py compares with a
fresh CLI run of every scenario, so they are not run a second time here — and the figure script
runs on them. Needs the release CLI (`$SUSP_BIN`, see conftest)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from support import ROOT

TABLE = ROOT / "scripts" / "reports" / "mpc_table.py"
DOC = ROOT / "docs" / "mpc.md"
FIXTURE = ROOT / "tests" / "fixtures" / "metrics.json"


def check(susp_bin: Path, doc: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, str(TABLE), "--check", "--doc", str(doc), "--metrics", str(FIXTURE)],
        capture_output=True,
        text=True,
        env={**os.environ, "SUSP_BIN": str(susp_bin)},
    )


def test_mpc_table_is_up_to_date(susp_bin: Path) -> None:
    r = check(susp_bin, DOC)
    assert r.returncode == 0, r.stderr


def test_stale_table_is_detected(susp_bin: Path, tmp_path: Path) -> None:
    # The check must be able to fail: change one committed number in a copy of the document.
    text = DOC.read_text()
    row = next(line for line in text.splitlines() if line.startswith("| `bump-mpc-preview` |"))
    cells = row.split(" | ")
    cells[1] = f"{float(cells[1]) + 0.001:.3f}"
    stale = tmp_path / "mpc.md"
    stale.write_text(text.replace(row, " | ".join(cells)))
    r = check(susp_bin, stale)
    assert r.returncode == 1 and "stale" in r.stderr, (r.returncode, r.stderr)


def test_figure_script_runs(susp_bin: Path, tmp_path: Path) -> None:
    out = tmp_path / "mpc-bump.png"
    r = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "reports" / "plot_mpc.py"), "--susp", str(susp_bin),
         "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
