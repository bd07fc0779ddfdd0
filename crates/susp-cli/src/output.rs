//! The outputs of one `susp run` call: refusing two outputs at one path up front, and turning a
//! log's I/O failure into its own error beside the run's metrics.
//!
//! Every file is written atomically (`susp_core::engine::AtomicFile`: a temporary file renamed
//! into place), so two outputs of one call at the same path would silently leave only the last
//! one; the call is refused before anything runs instead (exit 2).

use std::path::{Component, Path, PathBuf};

use susp_core::engine::{KeepRunning, McapRecorder};
use susp_core::scenario::Scenario;

/// One output of the call and who writes it, for the message.
struct Output {
    key: PathBuf,
    shown: PathBuf,
    owner: String,
    name: Option<String>,
}

/// `path` made absolute and free of `.`/`..`, with its directory resolved when it exists
/// (symlinked directories), so two spellings of one file compare equal. The file name itself is
/// kept as given: a symlink there is replaced, not followed, by the atomic rename.
fn key(path: &Path) -> PathBuf {
    let abs = match std::env::current_dir() {
        Ok(cwd) if path.is_relative() => cwd.join(path),
        _ => path.to_owned(),
    };
    let mut lexical = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                lexical.pop();
            }
            other => lexical.push(other),
        }
    }
    match (lexical.parent(), lexical.file_name()) {
        (Some(dir), Some(name)) => dir
            .canonicalize()
            .map(|d| d.join(name))
            .unwrap_or_else(|_| lexical.clone()),
        _ => lexical,
    }
}

/// Refuses a call in which two outputs are one file: two scenarios with the same `name` (whose
/// logs are both `<name>.mcap`), a scenario given twice, or `--samples-csv` at a log's path.
/// The message names both scenario files and the shared path.
pub fn check_unique(
    scenarios: &[Scenario],
    log: impl Fn(&Scenario) -> Option<PathBuf>,
    samples_csv: Option<&Path>,
) -> Result<(), String> {
    let mut seen: Vec<Output> = Vec::new();
    let logs = scenarios.iter().filter_map(|s| {
        log(s).map(|p| Output {
            key: key(&p),
            shown: p,
            owner: format!("the log of {}", s.file.as_deref().unwrap_or("<scenario>")),
            name: Some(s.name.clone()),
        })
    });
    let csv = samples_csv.map(|p| Output {
        key: key(p),
        shown: p.to_owned(),
        owner: "--samples-csv".into(),
        name: None,
    });
    for out in logs.chain(csv) {
        if let Some(first) = seen.iter().find(|o| o.key == out.key) {
            let why = match (&first.name, &out.name) {
                (Some(a), Some(b)) if a == b => {
                    format!(
                        " (both scenarios are named `{a}`: give one another `name`, or run them in separate calls)"
                    )
                }
                _ => String::new(),
            };
            return Err(format!(
                "{} and {} are the same file {}{why}; one call writes each output once",
                first.owner,
                out.owner,
                out.shown.display(),
            ));
        }
        seen.push(out);
    }
    Ok(())
}

/// What became of a run's log: `Ok(Some(path))` written, `Ok(None)` none (not asked for, or the
/// run stopped before its log began), `Err` why it could not be written — the path and the OS
/// error, e.g. `logs/a.mcap: writing: No space left on device (os error 28)`. Nothing is left at
/// the path then (the previous file, if any, is untouched).
pub fn log_outcome(log: Option<KeepRunning<McapRecorder>>) -> Result<Option<PathBuf>, String> {
    match log.map(KeepRunning::into_result) {
        None | Some(Ok(None)) => Ok(None),
        Some(Ok(Some(rec))) => Ok(rec.is_written().then(|| rec.path().to_owned())),
        Some(Err(e)) => Err(format!("log not written: {e}")),
    }
}
