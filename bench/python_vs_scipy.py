"""susp versus scipy on the electro-hydraulic quarter car, and the cost of the Python binding.

1. The 6-state hydraulic quarter car (crates/susp-core/src/plant/hydraulic.rs, preset
   alleyne-hedrick) driven open loop by a 0.5 mm, 2 Hz sine valve command on a flat road, as
   scenarios/examples/hydraulic-open-loop-valve.toml but integrated with Dormand-Prince 5(4):
   written in Python for scipy's ``solve_ivp`` (RK45, rtol 1e-6) and run through ``susp.run``
   with ``method = "dopri5"`` at the same tolerances. Both are timed in this process (best of
   --repeat); the two trajectories are compared at the 1 kHz log samples. A dopri5 run also
   evaluates its metrics (RMS, W_k-weighted, peaks, limits) on the uniform grid of ``[sim] dt``
   (dense output between the steps): susp is timed with the scenario's 10 kHz grid and with a
   1 kHz grid, the output grid scipy is asked for (``t_eval``). The adaptive steps, and so the
   trajectory, are the same on both grids (checked).

2. Binding overhead: ``susp.run`` versus the CLI (``susp run --no-log``, a new process each time,
   as a user runs it) on a 10 s run of the same scenario with its own RK4 settings.

    pip install "./crates/susp-py[test]"   # scipy
    cargo build --release -p susp-cli       # for part 2 (or set SUSP_BIN)
    python bench/python_vs_scipy.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

import susp

ROOT = Path(__file__).resolve().parent.parent
BASE = ROOT / "scenarios" / "examples" / "hydraulic-open-loop-valve.toml"
RTOL = 1e-6
ATOL = 1e-9  # the engine's default atol; scipy gets the same


def best_of(n: int, f: Callable[[], Any]) -> tuple[float, Any]:
    best, out = math.inf, None
    for _ in range(n):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def scenario_text(duration: float, method: str, dt: float | None = None) -> str:
    text = BASE.read_text()
    text = text.replace("duration = 5.0", f"duration = {duration}", 1)
    text = text.replace('method = "rk4"', f'method = "{method}"\nrtol = {RTOL}\natol = {ATOL}', 1)
    assert f"duration = {duration}" in text and f'method = "{method}"' in text
    if dt is not None:
        assert "dt = 1e-4" in text
        text = text.replace("dt = 1e-4", f"dt = {dt}", 1)
    return text


def hydraulic_rhs(scn: dict[str, Any]) -> Callable[[float, np.ndarray], list[float]]:
    """x' = f(t, x) of plant/hydraulic.rs with the open-loop sine valve command of `scn`."""
    v, c = scn["vehicle"], scn["controller"]
    ms, mu, ks, bs, kt, bt = (v[k] for k in ("ms", "mu", "ks", "bs", "kt", "bt"))
    area, ps, alpha, beta, gamma, tau = (
        v[k] for k in ("area", "ps", "alpha", "beta", "gamma", "tau")
    )
    amp, freq, offset, start = c["amplitude"], c["frequency"], c["offset"], c["start"]
    assert c["waveform"] == "sine" and scn["road"]["kind"] == "flat"
    two_pi_f = 2.0 * math.pi * freq
    sqrt, sin = math.sqrt, math.sin

    def f(t: float, x: np.ndarray) -> list[float]:
        zs, vs, zu, vu, pl, xv = x
        u = offset + (amp * sin(two_pi_f * (t - start)) if t >= start else 0.0)
        force = area * pl
        susp_f = ks * (zs - zu) + bs * (vs - vu)
        tyre_f = kt * zu + bt * vu  # flat road: z_r = z_r' = 0
        sgn = 1.0 if xv >= 0.0 else -1.0
        orifice = gamma * xv * sqrt(max(ps - sgn * pl, 0.0))
        p_dot = -beta * pl - alpha * area * (vs - vu) + orifice
        return [vs, (force - susp_f) / ms, vu, (susp_f - tyre_f - force) / mu, p_dot, (u - xv) / tau]

    return f


STATES = ["z_s", "z_s_dot", "z_u", "z_u_dot", "p_l", "x_v"]


def part1(repeat: int) -> None:
    text = scenario_text(5.0, "dopri5")
    t_susp, r = best_of(repeat, lambda: susp.run(text))
    t_susp_out, r_out = best_of(repeat, lambda: susp.run(scenario_text(5.0, "dopri5", 1e-3)))
    t = r.signals["t"]
    # The grid changes where the metrics are sampled, not the adaptive steps: the log samples
    # agree up to the rounding of their times (k dt on two grids).
    for name in STATES:
        a, b = r.signals[name], r_out.signals[name]
        assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(a)), name
    rhs = hydraulic_rhs(r.scenario)
    x0 = np.zeros(6)  # equilibrium on a flat road (plant.equilibrium)

    def scipy_run() -> Any:
        return solve_ivp(rhs, (0.0, float(t[-1])), x0, method="RK45", rtol=RTOL, atol=ATOL, t_eval=t)

    t_scipy, sol = best_of(repeat, scipy_run)
    assert sol.success, sol.message

    print(f"1. hydraulic quarter car, 5 s, open-loop 0.5 mm 2 Hz valve sine; rtol {RTOL}, atol {ATOL}")
    print(f"   scipy solve_ivp RK45 (Python rhs): {t_scipy * 1e3:9.1f} ms  ({sol.nfev} rhs evaluations)")
    print(f"   susp.run dopri5, metrics on the 10 kHz grid: {t_susp * 1e3:9.1f} ms"
          f"   speed-up susp / scipy: {t_scipy / t_susp:5.0f} x")
    print(f"   susp.run dopri5, metrics on the  1 kHz grid: {t_susp_out * 1e3:9.1f} ms"
          f"   speed-up susp / scipy: {t_scipy / t_susp_out:5.0f} x   (scipy's output grid)")
    # A tight reference tells tolerance-level differences from model differences.
    ref = solve_ivp(rhs, (0.0, float(t[-1])), x0, method="DOP853", rtol=1e-12, atol=1e-15, t_eval=t)
    print(f"   agreement at {len(t)} log samples: max |susp - scipy| (and / max |x|); each against a")
    print("   DOP853 rtol 1e-12 reference, relative:")
    print(f"     {'state':8s} {'|susp - scipy|':>15s} {'rel':>9s}   {'susp err':>9s} {'scipy err':>9s}")
    for i, name in enumerate(STATES):
        a, b, c = r.signals[name], sol.y[i], ref.y[i]
        scale = float(np.max(np.abs(c)))
        err = float(np.max(np.abs(a - b)))
        e_susp = float(np.max(np.abs(a - c))) / scale
        e_scipy = float(np.max(np.abs(b - c))) / scale
        print(
            f"     {name:8s} {err:10.3e} {r.units[name]:4s} {err / scale:9.2e}   "
            f"{e_susp:9.2e} {e_scipy:9.2e}"
        )


def cli_path() -> Path | None:
    p = Path(os.environ.get("SUSP_BIN", ROOT / "target" / "release" / "susp"))
    return p if p.is_file() else None


def part2(repeat: int) -> None:
    text = scenario_text(10.0, "rk4")
    print("2. binding overhead: 10 s hydraulic run, RK4 dt = 1e-4 s (100 000 steps), log 1 kHz")
    t_py, r = best_of(repeat, lambda: susp.run(text))
    bin_ = cli_path()
    if bin_ is None:
        print("   (CLI not found: build it with `cargo build --release -p susp-cli` or set SUSP_BIN)")
        print(f"   susp.run: {t_py * 1e3:.1f} ms")
        return
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "hydraulic-10s.toml"
        f.write_text(text)
        cmd = [str(bin_), "run", "--no-log", str(f)]
        t_cli, _ = best_of(
            repeat, lambda: subprocess.run(cmd, check=True, capture_output=True)
        )
        t_check, _ = best_of(
            repeat, lambda: subprocess.run([str(bin_), "check", str(f)], check=True, capture_output=True)
        )
    print(f"   susp.run (signals kept in memory):  {t_py * 1e3:8.1f} ms")
    print(f"   susp run --no-log (new process):    {t_cli * 1e3:8.1f} ms   "
          f"(of which process start + parse ~{t_check * 1e3:.1f} ms: `susp check`)")
    print(f"   ratio susp.run / CLI:               {t_py / t_cli:8.2f}   (target <= 1.2)")
    n = len(r.signals["t"])
    print(f"   ({n} samples x {len(r.signals)} signals returned as numpy arrays)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    ap.add_argument("--repeat", type=int, default=5, help="timing repeats, best taken")
    args = ap.parse_args()
    print(f"susp {susp.__version__}, Python {sys.version.split()[0]}, numpy {np.__version__}")
    part1(args.repeat)
    part2(args.repeat)


if __name__ == "__main__":
    main()
