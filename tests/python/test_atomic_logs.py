"""`susp.run(..., log=PATH)` writes its log atomically and reports a failing one.

The log goes to a temporary file beside PATH that is renamed into place when complete, so
threads sharing one path leave one whole log, a symlink at PATH is replaced (its target is never
written), and a log that cannot be written raises ``OSError`` with ``errno`` and ``filename``
while the previous file at PATH stays as it was and no partial file is left.
"""

from __future__ import annotations

import errno
import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from mcap.reader import make_reader

import susp


def scenario(name: str, duration: float, log_rate: float = 500.0) -> str:
    return f"""
name = "{name}"
[sim]
duration = {duration!r}
dt = 1e-3
log_rate = {log_rate!r}
[vehicle]
model = "quarter-car"
[road]
kind = "sine"
amplitude = 0.01
frequency = 2.0
[controller]
kind = "passive"
"""


def summary_count(path: Path) -> int:
    """The message count a complete MCAP's summary gives (read from its end only: fast)."""
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.statistics is not None, "no summary"
    return summary.statistics.message_count


def message_count(path: Path) -> int:
    """Messages of a complete MCAP: the summary must be there and agree with the messages."""
    with path.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None, "no summary"
        n = sum(1 for _ in reader.iter_messages())
    assert n == summary.statistics.message_count
    return n


def test_eight_threads_sharing_one_log_path_leave_one_whole_log(tmp_path: Path) -> None:
    # Different durations, so a mix of two logs cannot pass for one; long enough (several zstd
    # chunks each) that the writes of the threads overlap.
    durations = [5.0 + 0.5 * i for i in range(8)]
    expected = set()
    for i, d in enumerate(durations):
        alone = tmp_path / f"alone-{i}.mcap"
        susp.run(scenario(f"t{i}", d, 1000.0), log=alone)
        expected.add(summary_count(alone))
        alone.unlink()
    assert len(expected) == 8

    shared = tmp_path / "shared.mcap"
    errors: list[BaseException] = []
    barrier = threading.Barrier(8)

    def work(i: int) -> None:
        try:
            barrier.wait()
            susp.run(scenario(f"t{i}", durations[i], 1000.0), log=shared)
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert message_count(shared) in expected
    assert sorted(p.name for p in tmp_path.iterdir()) == ["shared.mcap"], "no temporary file"


def test_a_symlink_at_the_log_path_is_replaced_not_followed(tmp_path: Path) -> None:
    target = tmp_path / "precious.txt"
    target.write_text("do not overwrite\n")
    link = tmp_path / "link.mcap"
    link.symlink_to(target.name)
    susp.run(scenario("a", 0.5), log=link)
    assert target.read_text() == "do not overwrite\n"
    assert not link.is_symlink() and link.is_file()
    assert message_count(link) > 0


def test_a_full_device_raises_oserror_with_errno_and_filename() -> None:
    with pytest.raises(OSError) as info:
        susp.run(scenario("a", 1.0), log="/dev/full")
    assert info.value.errno == errno.ENOSPC, info.value
    assert info.value.filename == "/dev/full"
    assert "No space left on device" in str(info.value)


# Runs in a child process whose files may not grow past 32 KiB (RLIMIT_FSIZE, with SIGXFSZ
# ignored so that writes fail with EFBIG instead of killing the process).
CHILD = """
import errno, json, resource, signal, sys
import susp
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
resource.setrlimit(resource.RLIMIT_FSIZE, (32 * 1024, 32 * 1024))
try:
    susp.run(sys.argv[1], log=sys.argv[2])
    print(json.dumps({"raised": None}))
except OSError as e:
    print(json.dumps({"raised": type(e).__name__, "errno": e.errno, "filename": e.filename,
                      "message": str(e)}))
"""


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs RLIMIT_FSIZE (POSIX)")
def test_a_log_that_cannot_be_written_leaves_the_previous_file_and_no_partial(
    tmp_path: Path,
) -> None:
    import json

    scn = tmp_path / "big.toml"
    # About 1 MB of log, far past the limit.
    scn.write_text(scenario("big", 20.0, 1000.0))
    log = tmp_path / "big.mcap"
    log.write_bytes(b"previous")
    proc = subprocess.run(
        [sys.executable, "-c", CHILD, str(scn), str(log)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["raised"] is not None, "the failing log was not reported"
    assert out["errno"] == errno.EFBIG, out
    assert out["filename"] == str(log), out
    assert log.read_bytes() == b"previous", "the previous file is untouched"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.mcap", "big.toml"], "no partial"
