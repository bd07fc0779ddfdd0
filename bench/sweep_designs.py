#!/usr/bin/env python3
"""Parameter studies of controllers with a solved design: two builds of the CLI side by side
(stdlib only).

The studies: a Monte Carlo of `--samples` samples over m_s and k_t (±20 %) of the shipped
H∞ (examples/hinf-bump.toml), LQG (zhang-2007/lqg-bump-nominal.toml) and MPC
(mpc/bump-mpc.toml) scenarios, each shortened to `--duration` s: a study of the vehicle's
parameters, so the controller's design (designed on its nominal model) is the same for every
sample. Each build runs each study `--repeat` times, alternating with the other build so that
both see the same load; the figure is the best wall time of each and their ratio.

    python3 bench/sweep_designs.py --before old/susp --after target/release/susp
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
STUDIES = {
    "hinf": "examples/hinf-bump.toml",
    "lqg": "zhang-2007/lqg-bump-nominal.toml",
    "mpc": "mpc/bump-mpc.toml",
}


def study(rel: str, samples: int, duration: float) -> str:
    text = (ROOT / "scenarios" / rel).read_text().split("[perturbation]")[0]
    text = re.sub(r"(?m)^duration = .*$", f"duration = {duration}", text)
    text = re.sub(r"(?m)^window = .*$", "", text)  # a metric window past the shorter run
    return text + (
        '\n[perturbation]\nsampling = "monte-carlo"\n'
        f"samples = {samples}\nseed = 1\nms = {{ rel = 0.2 }}\nkt = {{ rel = 0.2 }}\n"
    )


def wall(susp: str, file: Path) -> tuple[float, object]:
    """The wall time of the study and its report without the MPC's measured QP solve times."""
    cmd = [susp, "run", str(file), "--no-log", "--json", "--jobs", "1"]
    t0 = time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    t = time.perf_counter() - t0
    return t, measured_out(json.loads(out))


def measured_out(doc: object) -> object:
    """`doc` without the MPC's QP solve times (wall clock: never equal between two runs)."""
    if isinstance(doc, dict):
        return {k: measured_out(v) for k, v in doc.items() if not k.startswith("qp_solve_time_")}
    if isinstance(doc, list):
        return [measured_out(v) for v in doc]
    return doc


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", required=True)
    ap.add_argument("--after", required=True)
    ap.add_argument("--samples", type=int, default=64)
    ap.add_argument("--duration", type=float, default=1.0)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    print(f"{a.samples} samples of {a.duration} s, --jobs 1, best of {a.repeat}")
    print(f"{'study':6} {'before s':>9} {'after s':>9} {'before/after':>13}")
    with tempfile.TemporaryDirectory() as d:
        for name, rel in STUDIES.items():
            file = Path(d) / f"{name}.toml"
            file.write_text(study(rel, a.samples, a.duration))
            best = {"before": float("inf"), "after": float("inf")}
            outs = {}
            for _ in range(a.repeat):
                for which in ("before", "after"):
                    t, out = wall(getattr(a, which), file)
                    best[which] = min(best[which], t)
                    outs[which] = out
            same = "same report" if outs["before"] == outs["after"] else "REPORTS DIFFER"
            ratio = best["before"] / best["after"]
            print(f"{name:6} {best['before']:9.3f} {best['after']:9.3f} {ratio:13.2f}  {same}")


if __name__ == "__main__":
    main()
