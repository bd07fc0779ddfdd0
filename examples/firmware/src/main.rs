//! susp-core's no_std laws closed on their plants on a Cortex-M4F.
//!
//! Two runs, each a plant and a law of `susp-core` integrated by its RK4 on a fixed grid, for a
//! fixed road (the input sequence):
//!
//! - `skyhook`: the sky-hook force F = −c_sky z_s' (c_sky = 3000 N s/m) on the linear quarter
//!   car (Alleyne & Hedrick preset), 1-inch 1 Hz sine road, dt = 1 ms, 2 s;
//! - `sliding`: Hashemipour et al.'s two-surface sliding law on the hydraulic quarter car
//!   (hashemipour-2014 preset), whose LQR sky-hook reference is designed here, on the MCU, by
//!   the core's Riccati solver; a 1 − cos bump 5 cm high, 0.5 s long from t = 0.25 s,
//!   dt = 0.1 ms, 1 s.
//!
//! Each run prints `run NAME`, `cols t <states> <inputs> road_height`, one row of values every
//! `log_every` steps (`{:e}`: the shortest decimal that reads back as the same f64) and
//! `end NAME` over semihosting, each followed by `stack NAME BYTES` (the stack it took), and
//! ends QEMU with exit status 0, or 1 after a simulation error or a panic. `scenarios/*.toml` beside this crate are the same two runs as
//! scenarios: `tests/python/test_firmware.py` runs them with the host engine and compares.
//!
//! The loop is the engine's (`susp_core::engine::simulate`, std only) reduced to what a
//! microcontroller needs: at each grid point t_k = k dt the outputs are measured with the held
//! command, the law is updated (every step: no `controller_rate`), and RK4 steps to t_{k+1}
//! with the road at t_k + h/2 and t_k + h. No allocation: the state is an `SVector<f64, N>`.
#![no_std]
#![no_main]

use core::panic::PanicInfo;

// Linked for its critical-section implementation only.
use cortex_m as _;
use cortex_m_rt::{STACK_PAINT_VALUE, entry};
use cortex_m_semihosting::{debug, hprint, hprintln};
use nalgebra::SVector;
use susp_core::SimError;
use susp_core::control::hydraulic::inverse::AccelSource;
use susp_core::control::{Context, Controller, ReferenceDesign, Skyhook, SlidingGains};
use susp_core::control::{SlidingTwoSurface, hydraulic::sliding_two_surface};
use susp_core::integrate::rk4_step;
use susp_core::linalg::RiccatiError;
use susp_core::plant::params::{ALLEYNE_HEDRICK, HASHEMIPOUR_2014};
use susp_core::plant::{HydraulicQuarterCar, Plant, QuarterCar};
use susp_core::road::{Bump, Road, RoadSample, Sine};
use susp_core::signal::InputVector;

/// A fixed-step run: step dt (s), `steps` steps, a row every `log_every` steps.
struct Grid {
    dt: f64,
    steps: u64,
    log_every: u64,
}

/// Runs `ctrl` on `plant` over `road` on `grid`, printing the header, the rows and the end line.
fn closed_loop<const N: usize, P, C, R>(
    name: &str,
    plant: &P,
    ctrl: &mut C,
    mut road: R,
    grid: &Grid,
) -> Result<(), SimError>
where
    P: Plant<N, Road = RoadSample>,
    C: Controller<N, P>,
    R: Road,
{
    hprintln!("run {}", name);
    hprint!("cols t");
    for s in plant.states().iter().chain(plant.inputs()) {
        hprint!(" {}", s.name);
    }
    hprintln!(" road_height");
    let mut r = road.sample(0.0);
    let mut x = plant.equilibrium(&r);
    let mut u = P::Input::default();
    let mut t = 0.0;
    let mut last_update: Option<f64> = None;
    for k in 0..=grid.steps {
        let y = plant.outputs(&x, &u, &r);
        u = ctrl.update(&Context {
            t,
            dt: last_update.map_or(0.0, |t0| t - t0),
            x: &x,
            y: &y,
            road: &r,
        })?;
        last_update = Some(t);
        if k % grid.log_every == 0 {
            row(t, x.as_slice(), u.as_slice(), r.height);
        }
        if k == grid.steps {
            break;
        }
        // t_{k+1} as the engine computes it (k dt, not a running sum), and h = t_{k+1} − t_k,
        // so that t_k + h is t_{k+1} exactly and the road there serves the next grid point.
        let t_next = (k + 1) as f64 * grid.dt;
        let h = t_next - t;
        let k1 = plant.derivative(&x, &u, &r);
        let mut f = |s: f64, xs: &SVector<f64, N>| plant.derivative(xs, &u, &road.sample(s));
        x = rk4_step(&mut f, t, &x, h, &k1);
        plant.check(t_next, &x)?;
        r = road.sample(t_next);
        t = t_next;
    }
    hprintln!("end {}", name);
    Ok(())
}

/// One output row: time, states, command, road height.
fn row(t: f64, x: &[f64], u: &[f64], height: f64) {
    hprint!("{:e}", t);
    for v in x.iter().chain(u) {
        hprint!(" {:e}", v);
    }
    hprintln!(" {:e}", height);
}

/// Why the program stopped early.
enum Failure {
    /// The LQR design of the sliding law's sky-hook reference model.
    Design(RiccatiError),
    /// A run (a non-finite state, a violated invariant of the plant).
    Sim(SimError),
}

impl From<SimError> for Failure {
    fn from(e: SimError) -> Self {
        Self::Sim(e)
    }
}

/// Both runs; the first error stops them.
fn run() -> Result<(), Failure> {
    // examples/firmware/scenarios/skyhook.toml
    let car = QuarterCar {
        p: ALLEYNE_HEDRICK.car,
    };
    let sine = Sine {
        amplitude: 0.0254, // m
        frequency: 1.0,    // Hz
        start: 0.0,        // s
    };
    let grid = Grid {
        dt: 1e-3,
        steps: 2000,
        log_every: 10,
    };
    measured("skyhook", || {
        closed_loop("skyhook", &car, &mut Skyhook::new(3000.0, car), sine, &grid)
    })?;

    // examples/firmware/scenarios/sliding.toml: the registry's defaults of
    // `sliding-two-surface`, the controller's nominal model equal to the plant.
    let plant = HydraulicQuarterCar {
        car: HASHEMIPOUR_2014.car,
        hyd: HASHEMIPOUR_2014.hydraulic,
    };
    let gains = SlidingGains {
        reference: ReferenceDesign::PAPER,
        k1: 90.0, // 1/s
        k2: 90.0, // 1/s
        accel: AccelSource::Model,
        switching: None::<sliding_two_surface::Switching>,
    };
    // The LQR design of the reference model runs here, on the board.
    let mut law = measured("sliding-design", || SlidingTwoSurface::new(plant, gains))
        .map_err(Failure::Design)?;
    let bump = Bump {
        height: 0.05,         // m
        duration: 5.0 / 10.0, // s: 5 m at 10 m/s
        start: 0.25,          // s
    };
    let grid = Grid {
        dt: 1e-4,
        steps: 10_000,
        log_every: 50,
    };
    Ok(measured("sliding", || {
        closed_loop("sliding", &plant, &mut law, bump, &grid)
    })?)
}

unsafe extern "C" {
    // cortex-m-rt's linker script: the top of the stack and the lowest address it may reach.
    static _stack_start: u32;
    static _stack_end: u32;
}

/// Paints the free stack below the caller's frame (less a margin for this call) with
/// `STACK_PAINT_VALUE` again, so that [`stack_high_water`] measures what follows alone.
#[inline(never)]
fn repaint_stack() {
    let marker = 0u32;
    let below_caller = core::ptr::addr_of!(marker) as usize - 256;
    let mut p = (&raw const _stack_end) as usize;
    while p < below_caller {
        // SAFETY: [_stack_end, below_caller) is stack that no live frame uses.
        unsafe { core::ptr::write_volatile(p as *mut u32, STACK_PAINT_VALUE) };
        p += 4;
    }
}

/// The deepest the stack has gone since it was last painted (cortex-m-rt's `paint-stack` at
/// reset, or [`repaint_stack`]), bytes from its top: the lowest word no longer holding the
/// paint value (a word written with that very value would under-count by that word).
fn stack_high_water() -> usize {
    let top = (&raw const _stack_start) as usize;
    let mut p = (&raw const _stack_end) as usize;
    // SAFETY: [_stack_end, _stack_start) is RAM reserved for the stack, aligned to 4 bytes.
    while p < top && unsafe { core::ptr::read_volatile(p as *const u32) } == STACK_PAINT_VALUE {
        p += 4;
    }
    top - p
}

/// Runs `f`, then prints `stack NAME BYTES`: the stack it took, from the top of the stack.
fn measured<T>(name: &str, f: impl FnOnce() -> T) -> T {
    repaint_stack();
    let out = f();
    hprintln!("stack {} {}", name, stack_high_water());
    out
}

/// A `fmt::Write` that drops what it is given.
struct Discard;

impl core::fmt::Write for Discard {
    fn write_str(&mut self, _: &str) -> core::fmt::Result {
        Ok(())
    }
}

#[entry]
fn main() -> ! {
    // The stack that printing one value of a row takes by itself (core::fmt's shortest-decimal
    // search), to tell it from the stack of the loops.
    measured("fmt-f64", || {
        use core::fmt::Write as _;
        write!(
            Discard,
            "{:e}",
            core::hint::black_box(-1.2345678901234567e-89)
        )
        .ok()
    });
    match run() {
        Ok(()) => debug::exit(debug::EXIT_SUCCESS),
        Err(Failure::Design(e)) => {
            hprintln!(
                "error: the LQR design of the sky-hook reference failed: {}",
                e
            );
            debug::exit(debug::EXIT_FAILURE);
        }
        Err(Failure::Sim(e)) => {
            hprintln!("error: {}", e);
            debug::exit(debug::EXIT_FAILURE);
        }
    }
    // Only reached without a semihosting host (real hardware, no debugger attached).
    loop {
        core::hint::spin_loop();
    }
}

/// A panic prints its message and ends QEMU with status 1, so a test sees it.
#[panic_handler]
fn panic(info: &PanicInfo) -> ! {
    hprintln!("panic: {}", info);
    debug::exit(debug::EXIT_FAILURE);
    loop {
        core::hint::spin_loop();
    }
}
