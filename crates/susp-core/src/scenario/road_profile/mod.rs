//! `[road] kind = "profile"` (std): a measured road read from a CSV file ([`csv`]) or an ASAM
//! OpenCRG text file ([`crg`]), driven at `speed` from distance `start`, as the sampled
//! [`Profile`] of the no_std core (linear interpolation; road velocity = speed × the segment's
//! slope).
//!
//! The path is relative to the scenario file's directory (to the working directory for a
//! scenario without a file, e.g. a Python dict); the resolved scenario holds its absolute path.
//! The file is read with the scenario files' bound
//! ([`MAX_SOURCE_BYTES`](super::MAX_SOURCE_BYTES), 16 MiB) and every value must be finite; an error
//! in it names the profile's file, line and column. The run must stay on the profile: the front
//! wheels reach `start + speed · duration`, which must not pass the last distance. Rear wheels
//! (multi-corner models) follow one wheelbase behind, and stand on the first height until they
//! reach the profile.
//!
//! Wheel tracks: a CSV `distance,height` file is one track, under every wheel; a
//! `distance,left,right` file gives the left (1, 3) and right (2, 4) wheels of a full car their
//! own. On an OpenCRG grid a track is the long section (or the linear blend of the two) at a
//! lateral position v: `offset` for one-track models, and `offset + d` (left wheels) and
//! `offset − c` (right wheels) for a full car, whose CG is `offset` m left of the reference line.

mod crg;
mod csv;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::keys::key;
use super::reader::{self, Table};
use super::road::profile;
use super::{BodyParams, LoadError, ScenarioError, Vehicle};
use crate::road::Profile;

/// A measured road: the distances and the heights of its left and right wheel tracks (the
/// same for a one-track profile).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileSpec {
    /// The file's absolute path (as the resolved scenario names it).
    pub file: String,
    /// Vehicle speed along the profile, m/s.
    pub speed: f64,
    /// Distance under the front wheels at t = 0, m.
    pub start: f64,
    distance: Arc<[f64]>,
    heights: [Arc<[f64]>; 2],
}

impl ProfileSpec {
    /// The road under the left (`right = false`) or right wheel track.
    pub fn track(&self, right: bool) -> Profile<Arc<[f64]>> {
        Profile::new(
            Arc::clone(&self.distance),
            Arc::clone(&self.heights[usize::from(right)]),
            self.speed,
            self.start,
        )
        .expect("the reader checked the samples")
    }

    /// First and last distance, m.
    pub fn span(&self) -> (f64, f64) {
        (self.distance[0], self.distance[self.distance.len() - 1])
    }

    /// Mean sample spacing, m.
    pub fn mean_spacing(&self) -> f64 {
        let (a, b) = self.span();
        (b - a) / (self.distance.len() - 1) as f64
    }
}

/// A located error in the profile file (the key is the scenario's `road.file`).
pub(super) fn located(
    file: &str,
    line: usize,
    column: usize,
    message: String,
    help: Option<String>,
) -> ScenarioError {
    ScenarioError {
        file: Some(file.to_owned()),
        line,
        column,
        key: "road.file".into(),
        message,
        help,
    }
}

/// `path` relative to the directory of the scenario file `scenario` (as given, without one).
fn resolve(scenario: Option<&str>, path: &str) -> PathBuf {
    let p = Path::new(path);
    match scenario.and_then(|s| Path::new(s).parent()) {
        Some(dir) if !p.is_absolute() => dir.join(p),
        _ => p.to_path_buf(),
    }
}

/// `[road] kind = "profile"` for `vehicle` (module doc).
pub(super) fn parse(
    t: &mut Table<'_, '_>,
    vehicle: &Vehicle,
) -> Result<ProfileSpec, ScenarioError> {
    let file = t.text(key!(profile::KEYS, "file"))?.unwrap_or_default();
    let speed = t.real_req(key!(profile::KEYS, "speed"))?;
    let start = t.real(key!(profile::KEYS, "start"), None)?;
    let offset = t.real_req(key!(profile::KEYS, "offset"))?;
    // A base file (`extends`) holds its own relative paths: the directory of the file that
    // holds the key.
    let path = resolve(t.src.file_at(t.span_of("file").start), &file);
    let shown = path.display().to_string();
    let kind = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !matches!(kind.as_deref(), Some("csv" | "crg")) {
        return Err(t.error(
            "file",
            format!("road profile \"{file}\" is neither a .csv nor a .crg (OpenCRG) file"),
            Some(
                "name a CSV file `*.csv` (distance,height columns) or an OpenCRG text file `*.crg`"
                    .into(),
            ),
        ));
    }
    let text =
        reader::read_text(&path, &shown, "road profile", "CSV or OpenCRG").map_err(
            |e| match e {
                LoadError::Io(_, err) => t.error(
                    "file",
                    format!("cannot read the road profile {shown}: {err}"),
                    Some("a relative path is taken from the scenario file's directory".into()),
                ),
                LoadError::Scenario(e) => *e,
            },
        )?;
    // The resolved scenario (logs, Python's `Result.scenario`, `susp.road`) names the file by
    // its absolute path: it is read from there whatever the working directory, and reading the
    // resolved scenario back gives the same road.
    let file = std::fs::canonicalize(&path)
        .ok()
        .and_then(|p| p.to_str().map(str::to_owned))
        .unwrap_or(shown.clone());
    t.out
        .insert("file".into(), toml::Value::String(file.clone()));
    // Lateral positions v of the tracks the model drives (OpenCRG).
    let (full, lateral) = match vehicle.body {
        Some(BodyParams::Full(p)) => (true, vec![offset + p.d, offset - p.c]),
        _ => (false, vec![offset]),
    };
    let (distance, mut tracks) = if kind.as_deref() == Some("csv") {
        // The default 0 is accepted (a resolved scenario read back has it), and not recorded.
        t.out.remove("offset");
        if offset != 0.0 {
            return Err(t.error(
                "offset",
                "`offset` places the wheel tracks on an OpenCRG grid; a CSV profile names its tracks by column".into(),
                Some("remove `offset`".into()),
            ));
        }
        let c = csv::read(&text, &shown)?;
        if c.tracks.len() == 2 && !full {
            return Err(located(
                &shown,
                c.header_line,
                1,
                format!(
                    "a two-track profile (`left`, `right`) needs model \"full-car\"; model \"{}\" runs on one track",
                    vehicle.model.name()
                ),
                Some("give one `height` column".into()),
            ));
        }
        (c.distance, c.tracks)
    } else {
        let g = crg::read(&text, &shown)?;
        let (lo, hi) = (g.v[0], g.v[g.v.len() - 1]);
        let mut tracks = Vec::with_capacity(lateral.len());
        for &w in &lateral {
            if !(lo..=hi).contains(&w) {
                return Err(t.error(
                    "offset",
                    format!(
                        "a wheel track at v = {w} m lies outside the grid's long sections, v = {lo} m to {hi} m (offset = {offset} m{})",
                        if full { "; the full car's wheels run at offset + d and offset − c" } else { "" }
                    ),
                    None,
                ));
            }
            tracks.push(g.track(w, &shown)?);
        }
        (g.u, tracks)
    };
    let (first, last) = (distance[0], distance[distance.len() - 1]);
    let start = start.unwrap_or(first);
    if !(first..last).contains(&start) {
        return Err(t.error(
            "start",
            format!(
                "start = {start} m lies outside the profile, which runs from {first} m to {last} m"
            ),
            None,
        ));
    }
    t.out.insert("start".into(), toml::Value::Float(start));
    let right: Arc<[f64]> = tracks.pop().expect("one track or two").into();
    let left = tracks.pop().map_or_else(|| Arc::clone(&right), Arc::from);
    Ok(ProfileSpec {
        file,
        speed,
        start,
        distance: distance.into(),
        heights: [left, right],
    })
}

/// The run of `duration` s must stay on the profile: the front wheels reach
/// start + speed · duration.
pub(super) fn check_covers(
    t: &Table<'_, '_>,
    p: &ProfileSpec,
    duration: f64,
) -> Result<(), ScenarioError> {
    let (first, last) = p.span();
    let end = p.start + p.speed * duration;
    if end <= last {
        return Ok(());
    }
    Err(t.error(
        "file",
        format!(
            "the road profile \"{}\" is {} m long ({first} m to {last} m); the run needs {} m of it: from start = {} m, speed {} m/s × duration {duration} s reaches {end} m",
            p.file,
            last - first,
            end - p.start,
            p.start,
            p.speed,
        ),
        Some(format!(
            "shorten [sim] duration to at most {} s, lower the speed, or use a longer profile",
            (last - p.start) / p.speed
        )),
    ))
}
