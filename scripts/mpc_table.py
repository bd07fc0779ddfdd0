#!/usr/bin/env python3
"""Regenerates the comparison table of docs/mpc.md from scenarios/mpc/*.toml.

Rows: every road × controller on the linear car, then the bump with the LQR and MPC laws over
the force loops of the fast-valve and hydraulic actuators.

Runs the release CLI (`target/release/susp`, or $SUSP_BIN) with `run --json --no-log` on every
shipped MPC scenario and rewrites the block between the TABLE markers of docs/mpc.md.
`--check` exits 1 instead when the committed table differs from a fresh run (solve times are
machine dependent, so they are reported but excluded from the check); `--doc PATH` works on
another copy of the document. Stdlib only.
"""
import json
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "mpc.md"
BEGIN, END = "<!-- TABLE BEGIN -->", "<!-- TABLE END -->"
ROADS = ["bump", "iso"]
CTRLS = ["passive", "skyhook", "lqr", "mpc", "mpc-preview"]
ACTUATED = [f"bump-{c}-{p}" for p in ["force-actuator", "hydraulic"] for c in ["lqr", "mpc", "mpc-preview"]]
COLS = [
    ("sprung_accel_rms", "body accel RMS m/s²", 3),
    ("sprung_accel_peak", "body accel peak m/s²", 2),
    ("susp_travel_peak", "travel peak m", 4),
    ("travel_limit_exceeded", "travel > ±8 cm", None),
    ("tyre_load_ratio_rms", "tyre load ratio RMS", 4),
    ("actuator_force_peak", "force peak N", 0),
    ("force_tracking_rms", "force tracking RMS N", 1),
]
TIMES = [("qp_solve_time_median", "QP median µs"), ("qp_solve_time_p99", "QP p99 µs")]


def run(files):
    exe = os.environ.get("SUSP_BIN", str(ROOT / "target" / "release" / "susp"))
    out = subprocess.run([exe, "run", "--json", "--no-log", *map(str, files)],
                         check=True, capture_output=True, text=True).stdout
    res = json.loads(out)
    return res if isinstance(res, list) else [res]


def fmt(v, digits):
    if isinstance(v, bool):
        return "yes" if v else "no"
    return f"{v:.{digits}f}"


def table(with_times=True):
    names = [f"{r}-{c}" for r in ROADS for c in CTRLS] + ACTUATED
    files = [ROOT / "scenarios" / "mpc" / f"{n}.toml" for n in names]
    results = run(files)
    head = ["scenario"] + [c[1] for c in COLS] + ([t[1] for t in TIMES] if with_times else [])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for f, res in zip(files, results):
        m = res["metrics"]
        row = [f"`{f.stem}`"] + [fmt(m[k], d) if k in m else "—" for k, _, d in COLS]
        if with_times:
            row += [f"{m[k] * 1e6:.0f}" if k in m else "—" for k, _ in TIMES]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def main():
    check = "--check" in sys.argv
    # --doc PATH: another copy of the document (the stale-check test corrupts one on purpose).
    doc_path = pathlib.Path(sys.argv[sys.argv.index("--doc") + 1]) if "--doc" in sys.argv else DOC
    doc = doc_path.read_text()
    pre, rest = doc.split(BEGIN)
    old, post = rest.split(END)
    if check:
        strip = lambda t: [l.rsplit("|", len(TIMES) + 1)[0] for l in t.strip().splitlines()]
        if strip(old) != strip(table()):
            print("docs/mpc.md is stale: run scripts/mpc_table.py", file=sys.stderr)
            sys.exit(1)
        return
    doc_path.write_text(pre + BEGIN + "\n" + table() + "\n" + END + post)


if __name__ == "__main__":
    main()
