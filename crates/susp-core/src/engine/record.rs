//! Where a run's signals go: the MCAP log, in-memory columns for Python, or nowhere.

use crate::SimError;
use crate::metrics::MetricSet;
use crate::signal::SignalInfo;

/// Names and units of the fields of each channel of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// `/plant` fields: states, then derived outputs.
    pub plant: Vec<SignalInfo>,
    /// `/road` fields.
    pub road: Vec<SignalInfo>,
    /// `/control` fields: the command components, then the controller's internals.
    pub control: Vec<SignalInfo>,
}

/// Fields of `/road`.
pub const ROAD_FIELDS: [SignalInfo; 2] = [
    SignalInfo::new("height", "m", "road height z_r under the wheel"),
    SignalInfo::new("velocity", "m/s", "road vertical velocity z_r'"),
];

/// A consumer of one run's signals at the log rate.
///
/// The engine calls [`Recorder::begin`] with the run's [`Layout`], [`Recorder::record`] at every
/// logged grid point, [`Recorder::warn`] for each warning and [`Recorder::end`] once. A
/// recorder of the peak suspension travel, m:
///
/// ```
/// use susp_core::SimError;
/// use susp_core::control::Passive;
/// use susp_core::engine::{Hooks, Layout, Recorder, SimConfig, simulate};
/// use susp_core::metrics::MetricSet;
/// use susp_core::plant::{QuarterCar, params};
/// use susp_core::road::{Bump, Road};
///
/// #[derive(Default)]
/// struct PeakTravel { field: usize, peak: f64 }
///
/// impl Recorder for PeakTravel {
///     fn begin(&mut self, layout: &Layout) -> std::io::Result<()> {
///         self.field = layout.plant.iter().position(|s| s.name == "susp_travel").unwrap_or(0);
///         Ok(())
///     }
///     fn record(&mut self, _t: f64, plant: &[f64], _road: &[f64], _control: &[f64]) -> std::io::Result<()> {
///         self.peak = self.peak.max(plant[self.field].abs());
///         Ok(())
///     }
///     fn end(&mut self, _t: f64, _outcome: Result<&MetricSet, &SimError>) -> std::io::Result<()> {
///         Ok(())
///     }
/// }
///
/// let car = QuarterCar { p: params::ALLEYNE_HEDRICK.car };
/// let mut road = Bump { height: 0.05, duration: 0.4, start: 0.2 };
/// let cfg = SimConfig::new(2.0, 1e-3)?;                  // every grid point logged
/// let mut peak = PeakTravel::default();
/// let m = simulate(&cfg, &car, &mut Passive, |t| road.sample(t), &mut [&mut peak], &mut Hooks::default())?;
/// // Logged at every step, the recorder sees the peak the metrics report.
/// assert_eq!(Some(peak.peak), m.get("susp_travel_peak").map(|v| v.as_f64()));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait Recorder {
    /// Called once before the first sample.
    fn begin(&mut self, layout: &Layout) -> std::io::Result<()>;
    /// One sample at time `t` (s); slices follow the layout.
    fn record(
        &mut self,
        t: f64,
        plant: &[f64],
        road: &[f64],
        control: &[f64],
    ) -> std::io::Result<()>;
    /// A warning at time `t`.
    fn warn(&mut self, _t: f64, _message: &str) -> std::io::Result<()> {
        Ok(())
    }
    /// When the caller interrupted the run (its progress hook returned false, e.g. on Ctrl-C):
    /// the metrics of the part that ran, up to time `t` (s), just before [`Recorder::end`] gets
    /// the interruption. A CLI prints them marked as interrupted; a finished or failed run never
    /// calls this.
    fn interrupted(&mut self, _t: f64, _metrics: &MetricSet) {}
    /// Called once at the end, with the metrics or the error that stopped the run.
    fn end(&mut self, t: f64, outcome: Result<&MetricSet, &SimError>) -> std::io::Result<()>;
}

/// Keeps every sample in memory, one column per field (Python's `Result.signals`).
#[derive(Debug, Clone, Default)]
pub struct Columns {
    /// Column names: `t`, the plant fields, `road_height`, `road_velocity`, the control fields.
    pub names: Vec<String>,
    /// Units, parallel to `names`.
    pub units: Vec<String>,
    /// The columns.
    pub data: Vec<Vec<f64>>,
}

impl Columns {
    /// The column `name` (a signal name, `t`, or `road_<field>`), if it was recorded.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.data[i])
    }
}

impl Recorder for Columns {
    fn begin(&mut self, layout: &Layout) -> std::io::Result<()> {
        let mut push = |n: String, u: &str| {
            self.names.push(n);
            self.units.push(u.to_owned());
        };
        push("t".into(), "s");
        layout
            .plant
            .iter()
            .for_each(|s| push(s.name.into(), s.unit));
        layout
            .road
            .iter()
            .for_each(|s| push(format!("road_{}", s.name), s.unit));
        layout
            .control
            .iter()
            .for_each(|s| push(s.name.into(), s.unit));
        self.data = vec![Vec::new(); self.names.len()];
        Ok(())
    }

    fn record(
        &mut self,
        t: f64,
        plant: &[f64],
        road: &[f64],
        control: &[f64],
    ) -> std::io::Result<()> {
        let values = std::iter::once(&t).chain(plant).chain(road).chain(control);
        for (col, v) in self.data.iter_mut().zip(values) {
            col.push(*v);
        }
        Ok(())
    }

    fn end(&mut self, _t: f64, _outcome: Result<&MetricSet, &SimError>) -> std::io::Result<()> {
        Ok(())
    }
}
