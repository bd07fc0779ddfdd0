"""Constants shared by the Python binding tests."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCENARIO_DIR = ROOT / "scenarios"
SCENARIOS = sorted(SCENARIO_DIR.rglob("*.toml"))

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["ROOT", "SCENARIOS", "SCENARIO_DIR", "tomllib", "scenario_id"]


def scenario_id(p: Path) -> str:
    return str(p.relative_to(SCENARIO_DIR))
