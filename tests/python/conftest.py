"""Shared fixtures of the Python binding tests (run from the repo root: `pytest tests/python`).

The CLI binary is `$SUSP_BIN`, or `target/release/susp` (build it with
`cargo build --release -p susp-cli`; scripts/test.sh uses the `target/debug/susp` that `cargo test`
built, whose numerics are optimised as in release). It must be built from the same tree as the
installed `susp` package, or the bit-for-bit comparisons fail.
"""

from __future__ import annotations

import os
import signal
import subprocess
from collections.abc import Callable
from pathlib import Path

import pytest

from support import ROOT

# A test command started in the background of a non-interactive shell (`cmd &` without job
# control) inherits SIGINT ignored, and Python then leaves it ignored: Ctrl-C, interrupt_main()
# and a SIGINT sent to a child would do nothing, and the interrupt tests would fail for the way
# the suite was launched. Python's own handler here also gives every child the default again.
if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

Cli = Callable[..., "subprocess.CompletedProcess[str]"]


@pytest.fixture(scope="session")
def susp_bin() -> Path:
    path = Path(os.environ.get("SUSP_BIN", ROOT / "target" / "release" / "susp"))
    if not path.is_file():
        pytest.fail(
            f"susp CLI not found at {path}: run `cargo build --release -p susp-cli` "
            "or set SUSP_BIN"
        )
    return path


@pytest.fixture(scope="session")
def cli(susp_bin: Path) -> Cli:
    """Runs the CLI from the repo root; returns the CompletedProcess (text), failing on an error
    exit unless check=False."""

    def call(*args: str | os.PathLike[str], check: bool = True) -> subprocess.CompletedProcess[str]:
        proc = subprocess.run(
            [str(susp_bin), *map(str, args)], capture_output=True, text=True, cwd=ROOT
        )
        if check and proc.returncode != 0:
            raise AssertionError(f"susp {args} exited {proc.returncode}: {proc.stderr}")
        return proc

    return call


CliJson = Callable[[Path], "subprocess.CompletedProcess[str]"]


@pytest.fixture(scope="session")
def cli_json(cli: Cli) -> CliJson:
    """`susp run --json --no-log PATH`, run once per scenario and shared by every test that
    compares against it."""
    done: dict[Path, subprocess.CompletedProcess[str]] = {}

    def call(path: Path) -> subprocess.CompletedProcess[str]:
        if path not in done:
            done[path] = cli("run", "--json", "--no-log", path, check=False)
        return done[path]

    return call
