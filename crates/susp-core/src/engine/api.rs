//! Small pure helpers for callers other than the CLI (the Python bindings): a road outside a
//! scenario.

use crate::SimError;
use crate::scenario::keys::{self, Kind};
use crate::scenario::{IsoMethod, RoadSpec, Scenario, ScenarioError};

use super::Hooks;

/// Validates a road description (the keys of a scenario's `[road]` table) on its own.
///
/// The table is wrapped in a minimal scenario (a 1 s passive quarter car), so the keys, ranges,
/// defaults and error messages are exactly those of `[road]` in a scenario file; error keys read
/// `road.<key>`.
pub fn road_from_table(road: &toml::Table, file: Option<&str>) -> Result<RoadSpec, ScenarioError> {
    let mut sim = toml::Table::new();
    sim.insert("duration".into(), toml::Value::Float(1.0));
    sim.insert("dt".into(), toml::Value::Float(1e-3));
    let mut vehicle = toml::Table::new();
    vehicle.insert("model".into(), toml::Value::String("quarter-car".into()));
    let mut root = toml::Table::new();
    root.insert("name".into(), toml::Value::String("road".into()));
    root.insert("sim".into(), toml::Value::Table(sim));
    root.insert("vehicle".into(), toml::Value::Table(vehicle));
    root.insert("road".into(), toml::Value::Table(road.clone()));
    Scenario::from_table(&root, file).map(|s| s.road)
}

/// The most grid values (z_k of the filtered-noise ISO 8608 road) [`sample_road`] generates for
/// one call: 1e10, what the longest scenario (1e6 s) at the top speed (200 m/s) needs on the
/// default 0.02 m grid. Each value costs a few ns, so this bounds a call to minutes of work (and
/// keeps the grid index far from saturating); Ctrl-C is honoured throughout.
pub const MAX_ROAD_GRID_VALUES: f64 = 1e10;

/// Grid values a filtered-noise road generates between two calls of the progress hook (a few
/// tens of ms of work), so a single far-away time does not block Ctrl-C.
const GRID_VALUES_PER_CHECK: f64 = 4_194_304.0;

/// Samples of an analytic road computed between two calls of the progress hook.
const SAMPLES_PER_CHECK: usize = 4096;

/// Why [`sample_road`] returned no samples.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RoadError {
    /// A time that is not finite or lies outside `[0, max]`.
    #[error(
        "t[{index}] = {value:e} s: road times must be finite and within [0, {max:e}] s (0 to the longest `sim.duration` a scenario may have)"
    )]
    Time {
        /// Position of the offending time in the input.
        index: usize,
        /// The time, s.
        value: f64,
        /// The latest time accepted, s.
        max: f64,
    },
    /// The filtered-noise road would generate more grid values than [`MAX_ROAD_GRID_VALUES`].
    #[error(
        "t = {time:e} s needs {values:.3e} filtered-noise grid values (t · speed / dx), more than the {max:e} allowed: use a coarser `dx`, a lower `speed`, earlier times or method = \"harmonic\""
    )]
    TooMuchWork {
        /// The latest requested time, s.
        time: f64,
        /// Grid values it needs.
        values: f64,
        /// [`MAX_ROAD_GRID_VALUES`].
        max: f64,
    },
    /// A sample came out NaN or infinite (state `road_height` or `road_velocity`), or the
    /// progress hook stopped the sampling ([`SimError::Interrupted`], at the time reached).
    #[error(transparent)]
    Simulation(#[from] SimError),
}

/// The latest road time accepted: the upper bound of `[sim] duration`.
fn max_time() -> f64 {
    keys::SIM
        .iter()
        .find(|k| k.name == "duration")
        .and_then(|k| match k.kind {
            Kind::Real { max, .. } => Some(max),
            _ => None,
        })
        .unwrap_or(1e6)
}

/// Road height (m) and vertical velocity (m/s) at the times `t` (s), in the order given.
///
/// Every time must be finite and within `[0, longest sim.duration]` (a road is only defined
/// where a run can sample it; far beyond, `f64` time has too little resolution for the phase of
/// a sine, and a filtered-noise road would need an unbounded number of grid values), every
/// sample is checked to be finite, and a filtered-noise road needs at most
/// [`MAX_ROAD_GRID_VALUES`] grid values. The times are sampled in increasing order (each sample
/// depends on its time alone, so the result is the same as in the given order, and a generated
/// road is walked once), and `hooks.progress` is called at least every few tens of ms of work
/// with the fraction done: returning false stops with [`SimError::Interrupted`].
pub fn sample_road(
    spec: &RoadSpec,
    t: &[f64],
    hooks: &mut Hooks<'_>,
) -> Result<(Vec<f64>, Vec<f64>), RoadError> {
    let max = max_time();
    if let Some((index, &value)) = t
        .iter()
        .enumerate()
        .find(|(_, s)| !(s.is_finite() && (0.0..=max).contains(*s)))
    {
        return Err(RoadError::Time { index, value, max });
    }
    let t_last = t.iter().copied().fold(0.0, f64::max);
    // The grid step in time of a generated road, whose cost grows with the time sampled.
    let grid_dt = match spec {
        RoadSpec::Iso8608 {
            spec: iso,
            method: IsoMethod::FilteredNoise,
            dx,
            ..
        } => {
            let values = t_last * iso.speed / dx;
            if values.is_nan() || values > MAX_ROAD_GRID_VALUES {
                return Err(RoadError::TooMuchWork {
                    time: t_last,
                    values,
                    max: MAX_ROAD_GRID_VALUES,
                });
            }
            Some(dx / iso.speed)
        }
        _ => None,
    };

    let mut order: Vec<usize> = (0..t.len()).collect();
    order.sort_by(|&a, &b| t[a].total_cmp(&t[b]));
    let mut road = super::build_road(spec);
    let mut keep_going = |fraction: f64| match hooks.progress.as_mut() {
        Some(p) => p(fraction),
        None => true,
    };
    let (mut height, mut velocity) = (vec![0.0; t.len()], vec![0.0; t.len()]);
    // How far the generated road has been walked, s.
    let mut reached = 0.0;
    for (n, &i) in order.iter().enumerate() {
        let s = t[i];
        if let Some(h) = grid_dt {
            let stride = GRID_VALUES_PER_CHECK * h;
            while s - reached > stride {
                reached += stride;
                road.sample(reached);
                if !keep_going(n as f64 / t.len() as f64) {
                    return Err(SimError::Interrupted { time: reached }.into());
                }
            }
        }
        if n % SAMPLES_PER_CHECK == SAMPLES_PER_CHECK - 1 && !keep_going(n as f64 / t.len() as f64)
        {
            return Err(SimError::Interrupted { time: s }.into());
        }
        let r = road.sample(s);
        for (state, value) in [("road_height", r.height), ("road_velocity", r.velocity)] {
            if !value.is_finite() {
                return Err(SimError::NonFinite {
                    time: s,
                    state,
                    value,
                }
                .into());
            }
        }
        reached = reached.max(s);
        height[i] = r.height;
        velocity[i] = r.velocity;
    }
    Ok((height, velocity))
}
