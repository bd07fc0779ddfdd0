"""The committed IFAC 2008 reproduction document matches the shipped scenarios.

Runs scripts/reports/reproduce_ifac_2008.py --check against the release CLI; skipped when the binary
is not built.
"""
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("SUSP_BIN", os.path.join(ROOT, "target", "release", "susp"))


@pytest.mark.skipif(not os.path.exists(BIN), reason="release CLI not built")
def test_ifac_2008_doc_is_up_to_date():
    r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "reports", "reproduce_ifac_2008.py"),
                        "--check"], capture_output=True, text=True, env={**os.environ, "SUSP_BIN": BIN})
    assert r.returncode == 0, r.stderr
