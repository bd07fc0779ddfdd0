#!/usr/bin/env python3
"""Parameter-study throughput and memory of the release CLI (stdlib only).

The study: the electro-hydraulic quarter car of scenarios/examples/hydraulic-open-loop-valve.toml
(6 states, the orifice square root every RK4 stage) for `--duration` s at dt = 1e-4, a Monte
Carlo of `--samples` samples over m_s (±30 %) and k_t (±40 %), no logs.

    python3 bench/sweep_throughput.py                 # 1 000 samples of 10 s, --jobs 1 and 2
    python3 bench/sweep_throughput.py --memory        # peak RSS, 1 000 vs 10 000 samples

After the flat-road figures, the same study (a fifth of the samples, --jobs 1) on a sine road
(1.27 cm, 2 Hz) and on a harmonic ISO 8608 road (class A at 20 m/s: rougher classes drive this
open-loop valve past the supply pressure), side by side: the ISO road's target is ≤ 1.2× the
sine road's ns per sample-step.

Throughput is simulated RK4 steps per wall-clock second (samples × duration / dt / wall time);
parallel efficiency is T(1 job) / (2 T(2 jobs)). Peak memory is the maximum resident set size
reported by /usr/bin/time -v; the memory runs use 0.05 s samples, since a sample's duration does
not change what the study keeps in memory (a sample's state and metric accumulators are fixed
size; only the statistics grow with N).
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BASE = ROOT / "scenarios" / "examples" / "hydraulic-open-loop-valve.toml"
DT = 1e-4


ROADS = {
    "sine": 'kind = "sine"\namplitude = 0.0127\nfrequency = 2.0',
    "iso8608": 'kind = "iso8608"\nclass = "A"\nspeed = 20.0',
}


def study(samples: int, duration: float, road: str | None = None) -> str:
    text = BASE.read_text()
    if road is not None:
        flat = '[road]\nkind = "flat"'
        assert flat in text, "the base scenario's road is flat"
        text = text.replace(flat, "[road]\n" + ROADS[road])
    text = re.sub(r"(?m)^duration = .*$", f"duration = {duration}", text)
    text = text.replace('name = "hydraulic-open-loop-valve"', 'name = "bench-sweep"')
    return text + (
        "\n[perturbation]\nsampling = \"monte-carlo\"\n"
        f"samples = {samples}\nseed = 1\nms = {{ rel = 0.3 }}\nkt = {{ rel = 0.4 }}\n"
    )


def run(susp: Path, file: Path, jobs: int, timed: bool) -> tuple[float, int | None]:
    cmd = [str(susp), "run", str(file), "--no-log", "--json", "--jobs", str(jobs)]
    if timed:
        cmd = ["/usr/bin/time", "-v", *cmd]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    rss = None
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr)
    if m:
        rss = int(m.group(1))
    return wall, rss


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--susp", type=Path, default=ROOT / "target" / "release" / "susp")
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--memory", action="store_true", help="peak RSS for 1 000 vs 10 000 samples")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "study.toml"
        if a.memory:
            for n in (1000, 10000):
                f.write_text(study(n, 0.05))
                # --json keeps every sample for printing; without it memory is the statistics only.
                cmd = ["/usr/bin/time", "-v", str(a.susp), "run", str(f), "--no-log"]
                p = subprocess.run(cmd, capture_output=True, text=True, check=True)
                rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr)
                print(f"samples {n:6d}: peak RSS {int(rss.group(1)) / 1024:.1f} MiB" if rss else p.stderr)
            return 0
        f.write_text(study(a.samples, a.duration))
        steps = a.samples * round(a.duration / DT)
        walls = {}
        for jobs in (1, 2):
            wall, _ = run(a.susp, f, jobs, timed=False)
            walls[jobs] = wall
            print(
                f"--jobs {jobs}: {a.samples} samples × {a.duration} s in {wall:.2f} s wall, "
                f"{steps / wall:.3e} steps/s ({wall / steps * 1e9 * jobs:.1f} ns per step per core)"
            )
        print(f"parallel efficiency (2 jobs): {walls[1] / (2 * walls[2]) * 100:.1f} %")
        per_sample_2 = walls[2] / a.samples
        print(f"projected 10 000 samples on 2 cores: {per_sample_2 * 10000:.1f} s (target 30 s)")
        n_roads = max(a.samples // 5, 4)
        per_step = {}
        for road in ROADS:
            f.write_text(study(n_roads, a.duration, road))
            wall, _ = run(a.susp, f, 1, timed=False)
            per_step[road] = wall / (n_roads * round(a.duration / DT)) * 1e9
            print(f"{road} road, --jobs 1: {n_roads} samples in {wall:.2f} s, {per_step[road]:.1f} ns per sample-step")
        ratio = per_step["iso8608"] / per_step["sine"]
        print(f"ISO 8608 / sine road: {ratio:.2f}x (target <= 1.2x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
