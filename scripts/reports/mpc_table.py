#!/usr/bin/env python3
"""Regenerates the comparison table of docs/mpc.md from scenarios/mpc/*.toml.

Two tables. The quarter car: every road × controller on the linear car (plus the LQR retuned
to the travel limit and the preview MPC with twice the look-ahead on the bump), then the bump
with the LQR and MPC laws over the force loops of the fast-valve and hydraulic actuators. The
full car: the five controllers on the IFAC 2008 case II axle bumps.

Runs the release CLI (`target/release/susp`, or $SUSP_BIN) with `run --json --no-log` on every
shipped MPC scenario and rewrites the blocks between the table markers of docs/mpc.md.
`--check` exits 1 instead when a committed table differs from a fresh run (solve times are
machine dependent, so they are reported but excluded from the check); `--doc PATH` works on
another copy of the document; `--metrics FIXTURE` checks against the metrics of
`tests/fixtures/metrics.json` (`scripts/metrics_fixture.py`, whose test compares them with a
fresh run) instead of running the scenarios again. Stdlib only.
"""
import json
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "mpc.md"
CTRLS = ["passive", "skyhook", "lqr", "mpc", "mpc-preview"]
ACTUATED = [f"bump-{c}-{p}" for p in ["force-actuator", "hydraulic"] for c in ["lqr", "mpc", "mpc-preview"]]
QUARTER = ([f"bump-{c}" for c in CTRLS] + ["bump-lqr-travel", "bump-mpc-preview-long"]
           + [f"iso-{c}" for c in CTRLS] + ACTUATED)
FULL = [f"full-car-bump-{c}" for c in CTRLS]
QUARTER_COLS = [
    ("sprung_accel_rms", "body accel RMS m/s²", 3),
    ("sprung_accel_peak", "body accel peak m/s²", 2),
    ("susp_travel_peak", "travel peak m", 4),
    ("travel_limit_exceeded", "travel > ±8 cm", None),
    ("tyre_load_ratio_rms", "tyre load ratio RMS", 4),
    ("actuator_force_peak", "force peak N", 0),
    ("force_tracking_rms", "force tracking RMS N", 1),
]
FULL_COLS = [
    ("heave_accel_rms", "heave accel RMS m/s²", 3),
    ("pitch_accel_rms", "pitch accel RMS rad/s²", 3),
    ("roll_accel_rms", "roll accel RMS rad/s²", 3),
    ("susp_travel_peak", "travel peak (max corner) m", 4),
    ("travel_limit_exceeded", "travel > ±12 cm", None),
    ("tyre_load_ratio_rms", "tyre load ratio RMS (worst corner)", 4),
    ("actuator_force_peak", "force peak N", 0),
]
TIMES = [("qp_solve_time_median", "QP median µs"), ("qp_solve_time_p99", "QP p99 µs")]
# (begin marker, end marker, scenarios, columns) of each generated table.
TABLES = [
    ("<!-- TABLE BEGIN -->", "<!-- TABLE END -->", QUARTER, QUARTER_COLS),
    ("<!-- FULL CAR TABLE BEGIN -->", "<!-- FULL CAR TABLE END -->", FULL, FULL_COLS),
]


def run(files):
    if "--metrics" in sys.argv:
        fixture = json.loads(pathlib.Path(sys.argv[sys.argv.index("--metrics") + 1]).read_text())
        return [fixture[f.relative_to(ROOT / "scenarios").as_posix()] for f in files]
    exe = os.environ.get("SUSP_BIN", str(ROOT / "target" / "release" / "susp"))
    out = subprocess.run([exe, "run", "--json", "--no-log", *map(str, files)],
                         check=True, capture_output=True, text=True).stdout
    res = json.loads(out)
    return res if isinstance(res, list) else [res]


def fmt(v, digits):
    if isinstance(v, bool):
        return "yes" if v else "no"
    return f"{v:.{digits}f}"


def table(names, cols):
    files = [ROOT / "scenarios" / "mpc" / f"{n}.toml" for n in names]
    results = run(files)
    head = ["scenario"] + [c[1] for c in cols] + [t[1] for t in TIMES]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for f, res in zip(files, results):
        m = res["metrics"]
        row = [f"`{f.stem}`"] + [fmt(m[k], d) if k in m else "—" for k, _, d in cols]
        row += [f"{m[k] * 1e6:.0f}" if k in m else "—" for k, _ in TIMES]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def main():
    check = "--check" in sys.argv
    # --doc PATH: another copy of the document (the stale-check test corrupts one on purpose).
    doc_path = pathlib.Path(sys.argv[sys.argv.index("--doc") + 1]) if "--doc" in sys.argv else DOC
    doc = doc_path.read_text()
    strip = lambda t: [l.rsplit("|", len(TIMES) + 1)[0] for l in t.strip().splitlines()]
    for begin, end, names, cols in TABLES:
        pre, rest = doc.split(begin)
        old, post = rest.split(end)
        new = table(names, cols)
        if check and strip(old) != strip(new):
            print(f"{doc_path} is stale ({begin}): run scripts/reports/mpc_table.py", file=sys.stderr)
            sys.exit(1)
        doc = pre + begin + "\n" + new + "\n" + end + post
    if not check:
        doc_path.write_text(doc)


if __name__ == "__main__":
    main()
