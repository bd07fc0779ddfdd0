//! Outputs are atomic and their failures are reported, not hidden.
//!
//! Every output (`-o`/`--out-dir` MCAP logs, `--samples-csv`, `--log-samples`) is written to a
//! temporary file and renamed into place when complete: a killed rerun keeps the previous log,
//! concurrent writers leave one valid file, a symlink at the path is replaced rather than
//! followed, two outputs of one call at one path are refused up front. A log that cannot be
//! written (a file-size limit, a full device, a full file system) costs the log only: the
//! metrics are printed, the error names the path and the OS error, no partial file is left,
//! exit 1.
//!
//! The write failures are made without root where possible: `RLIMIT_FSIZE` (with `SIGXFSZ`
//! ignored) makes writes past a size fail with `EFBIG` on any file system, and `/dev/full`
//! fails every write with `ENOSPC`. A real full file system (a 64 KiB tmpfs) needs root and is
//! skipped, with a note on stderr, where it cannot be mounted.

use std::os::unix::fs::FileTypeExt;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{code, files_in, text, tmpdir};

const SUSP: &str = env!("CARGO_BIN_EXE_susp");

/// A passive quarter car on a sine road: `duration` s, logged at `log_rate` Hz.
fn scenario(name: &str, duration: f64, log_rate: f64) -> String {
    format!(
        r#"name = "{name}"
[sim]
duration = {duration:?}
dt = 1e-3
log_rate = {log_rate:?}
[vehicle]
model = "quarter-car"
[road]
kind = "sine"
amplitude = 0.01
frequency = 2.0
[controller]
kind = "passive"
"#
    )
}

/// A small Monte Carlo study of `scenario`.
fn study(name: &str, duration: f64, log_rate: f64) -> String {
    scenario(name, duration, log_rate)
        + r#"[perturbation]
sampling = "monte-carlo"
samples = 6
seed = 3
ms = { rel = 0.2 }
"#
}

fn write(dir: &Path, file: &str, body: &str) -> PathBuf {
    let p = dir.join(file);
    std::fs::write(&p, body).unwrap();
    p
}

fn cmd(dir: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(SUSP);
    c.current_dir(dir).args(args);
    c
}

fn run(dir: &Path, args: &[&str]) -> Output {
    cmd(dir, args).output().expect("run susp")
}

/// `susp` with writes past `bytes` per file failing with EFBIG (instead of SIGXFSZ killing it).
fn run_with_file_limit(dir: &Path, args: &[&str], bytes: u64) -> Output {
    let mut c = cmd(dir, args);
    // SAFETY: setrlimit and signal are async-signal-safe; nothing else runs between fork and exec.
    unsafe {
        c.pre_exec(move || {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            let lim = libc::rlimit {
                rlim_cur: bytes as libc::rlim_t,
                rlim_max: bytes as libc::rlim_t,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &lim) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    c.output().expect("run susp")
}
/// The number of messages of a complete MCAP (summary, footer and every message readable), or
/// why it is not one.
fn mcap_messages(bytes: &[u8]) -> Result<u64, String> {
    let summary = mcap::read::Summary::read(bytes)
        .map_err(|e| e.to_string())?
        .ok_or("no summary")?;
    let stats = summary.stats.ok_or("no statistics")?;
    let mut n = 0;
    for m in mcap::MessageStream::new(bytes).map_err(|e| e.to_string())? {
        m.map_err(|e| e.to_string())?;
        n += 1;
    }
    if n != stats.message_count {
        return Err(format!(
            "{n} messages, the summary says {}",
            stats.message_count
        ));
    }
    Ok(n)
}

/// `susp run --json` printed the metrics of scenario `name`.
#[track_caller]
fn printed_metrics(o: &Output, name: &str) {
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "no JSON metrics on stdout ({e}):\n{}\n--- stderr:\n{}",
            text(&o.stdout),
            text(&o.stderr)
        )
    });
    assert_eq!(v["name"], name, "{v}");
    assert!(
        v["metrics"]["sprung_accel_rms"].as_f64().unwrap() > 0.0,
        "{v}"
    );
}

#[test]
fn a_killed_rerun_leaves_the_previous_log_intact() {
    let d = tmpdir("killed");
    write(&d, "short.toml", &scenario("same", 1.0, 100.0));
    // Long enough never to finish before it is killed.
    write(&d, "long.toml", &scenario("same", 10_000.0, 1000.0));
    code(&run(&d, &["run", "-o", "log.mcap", "short.toml"]), 0);
    let good = std::fs::read(d.join("log.mcap")).unwrap();
    assert!(mcap_messages(&good).is_ok());

    let mut child = cmd(
        &d,
        &["run", "--max-log-size", "1T", "-o", "log.mcap", "long.toml"],
    )
    .stdout(Stdio::null())
    .stderr(Stdio::null())
    .spawn()
    .unwrap();
    // Kill it once it has started writing: a temporary file appeared, or (the defect) the
    // log itself changed.
    let start = Instant::now();
    let writing =
        || files_in(&d).len() > 3 || std::fs::read(d.join("log.mcap")).ok().as_ref() != Some(&good);
    while !writing() && start.elapsed() < Duration::from_secs(20) {
        std::thread::sleep(Duration::from_millis(5));
    }
    // Let it write for a moment longer, then SIGKILL: no handler, no cleanup runs.
    std::thread::sleep(Duration::from_millis(200));
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(writing(), "the rerun never started writing");
    let after = std::fs::read(d.join("log.mcap")).unwrap();
    assert!(
        after == good,
        "the killed rerun changed the previous log ({} bytes, was {})",
        after.len(),
        good.len()
    );
}

#[test]
fn concurrent_writers_of_one_path_leave_one_valid_log() {
    let d = tmpdir("concurrent");
    write(&d, "a.toml", &scenario("a", 4.0, 1000.0));
    write(&d, "b.toml", &scenario("b", 6.0, 1000.0));
    // Each log written alone, for its message count.
    let expected: Vec<u64> = ["a", "b"]
        .iter()
        .map(|n| {
            code(
                &run(&d, &["run", "-o", "alone.mcap", &format!("{n}.toml")]),
                0,
            );
            mcap_messages(&std::fs::read(d.join("alone.mcap")).unwrap()).unwrap()
        })
        .collect();
    std::fs::remove_file(d.join("alone.mcap")).unwrap();
    assert_ne!(expected[0], expected[1]);
    for trial in 0..3 {
        let a = cmd(&d, &["run", "--json", "-o", "shared.mcap", "a.toml"])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let b = cmd(&d, &["run", "--json", "-o", "shared.mcap", "b.toml"])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
        code(&a, 0);
        code(&b, 0);
        let bytes = std::fs::read(d.join("shared.mcap")).unwrap();
        match mcap_messages(&bytes) {
            Ok(n) => assert!(
                expected.contains(&n),
                "trial {trial}: {n} messages, expected one whole log: {expected:?}"
            ),
            Err(e) => panic!("trial {trial}: corrupt log ({} bytes): {e}", bytes.len()),
        }
        assert_eq!(
            files_in(&d),
            ["a.toml", "b.toml", "shared.mcap"],
            "no temporary file left"
        );
    }
}

#[test]
fn two_outputs_at_one_path_are_refused_before_anything_runs() {
    let d = tmpdir("dup");
    write(&d, "a.toml", &scenario("same", 1.0, 100.0));
    write(&d, "b.toml", &scenario("same", 2.0, 100.0));
    let o = run(&d, &["run", "--out-dir", "logs", "a.toml", "b.toml"]);
    code(&o, 2);
    let err = text(&o.stderr);
    assert!(err.contains("a.toml") && err.contains("b.toml"), "{err}");
    assert!(err.contains("same.mcap") && err.contains("`same`"), "{err}");
    assert!(o.stdout.is_empty(), "nothing ran: {}", text(&o.stdout));
    assert!(!d.join("logs").exists(), "nothing was written");

    // The same scenario twice, in the current directory.
    let o = run(&d, &["run", "a.toml", "./a.toml"]);
    code(&o, 2);
    assert!(!d.join("same.mcap").exists());

    // --samples-csv at the nominal log's path.
    write(&d, "s.toml", &study("st", 0.2, 100.0));
    let o = run(
        &d,
        &["run", "-o", "x.out", "--samples-csv", "x.out", "s.toml"],
    );
    code(&o, 2);
    let err = text(&o.stderr);
    assert!(
        err.contains("--samples-csv") && err.contains("x.out"),
        "{err}"
    );
    assert!(!d.join("x.out").exists());
}

#[test]
fn a_symlink_at_the_log_path_is_replaced_not_followed() {
    let d = tmpdir("symlink");
    write(&d, "a.toml", &scenario("a", 1.0, 100.0));
    write(&d, "precious.txt", "do not overwrite\n");
    std::os::unix::fs::symlink("precious.txt", d.join("link.mcap")).unwrap();
    code(&run(&d, &["run", "-o", "link.mcap", "a.toml"]), 0);
    assert_eq!(
        std::fs::read_to_string(d.join("precious.txt")).unwrap(),
        "do not overwrite\n",
        "the symlink's target is untouched"
    );
    let meta = std::fs::symlink_metadata(d.join("link.mcap")).unwrap();
    assert!(meta.is_file(), "the link itself was replaced by the log");
    assert!(mcap_messages(&std::fs::read(d.join("link.mcap")).unwrap()).is_ok());
}

#[test]
fn a_log_past_the_file_size_limit_keeps_the_metrics_and_leaves_no_file() {
    let d = tmpdir("efbig");
    // About 1 MB of log (20 000 samples), far past the 32 KiB limit.
    write(&d, "big.toml", &scenario("big", 20.0, 1000.0));
    std::fs::write(d.join("big.mcap"), b"previous").unwrap();
    let o = run_with_file_limit(
        &d,
        &["run", "--json", "-o", "big.mcap", "big.toml"],
        32 << 10,
    );
    code(&o, 1);
    printed_metrics(&o, "big");
    let err = text(&o.stderr);
    assert!(err.contains("big.mcap"), "names the path: {err}");
    assert!(err.contains("File too large"), "names the OS error: {err}");
    assert!(
        !err.contains("I/O error from writing, or reading a compression stream"),
        "{err}"
    );
    assert_eq!(
        std::fs::read(d.join("big.mcap")).unwrap(),
        b"previous",
        "the previous file is untouched"
    );
    assert_eq!(files_in(&d), ["big.mcap", "big.toml"], "no partial file");
}

#[test]
fn a_full_device_keeps_the_metrics_and_names_enospc() {
    let d = tmpdir("devfull");
    write(&d, "a.toml", &scenario("a", 2.0, 200.0));
    let o = run(&d, &["run", "--json", "-o", "/dev/full", "a.toml"]);
    code(&o, 1);
    printed_metrics(&o, "a");
    let err = text(&o.stderr);
    assert!(err.contains("/dev/full"), "{err}");
    assert!(err.contains("No space left on device"), "{err}");
    assert!(
        std::fs::symlink_metadata("/dev/full")
            .unwrap()
            .file_type()
            .is_char_device()
    );
}

#[test]
fn a_failing_samples_csv_still_prints_the_statistics() {
    let d = tmpdir("csv");
    write(&d, "s.toml", &study("st", 0.2, 100.0));
    let o = run(
        &d,
        &["run", "--no-log", "--samples-csv", "/dev/full", "s.toml"],
    );
    code(&o, 1);
    let out = text(&o.stdout);
    assert!(
        out.contains("st: monte-carlo study, 6 of 6 samples"),
        "{out}"
    );
    let err = text(&o.stderr);
    assert!(
        err.contains("/dev/full") && err.contains("No space left on device"),
        "{err}"
    );

    // A CSV that can be written appears whole, with no temporary file beside it.
    let o = run(&d, &["run", "--no-log", "--samples-csv", "s.csv", "s.toml"]);
    code(&o, 0);
    let csv = std::fs::read_to_string(d.join("s.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7, "{csv}");
    assert_eq!(files_in(&d), ["s.csv", "s.toml"]);
}

#[test]
fn a_failing_sample_log_is_an_io_error_not_a_sample_failure() {
    let d = tmpdir("samplelog");
    // Each sample's log (4 000 samples at 1 kHz) is far past the 16 KiB limit.
    write(&d, "s.toml", &study("st", 4.0, 1000.0));
    std::fs::create_dir(d.join("samples")).unwrap();
    let o = run_with_file_limit(
        &d,
        &[
            "run",
            "--no-log",
            "--jobs",
            "1",
            "--log-samples",
            "samples",
            "s.toml",
        ],
        16 << 10,
    );
    code(&o, 1);
    let out = text(&o.stdout);
    let err = text(&o.stderr);
    // The statistics of the samples that ran are printed and none of them "failed".
    assert!(out.contains("st: monte-carlo study"), "{out}\n{err}");
    assert!(out.contains(" 0 failed"), "{out}");
    assert!(!out.contains("failed: sample"), "{out}");
    assert!(err.contains("log of sample 0"), "{err}");
    assert!(
        err.contains("st-000000.mcap") && err.contains("File too large"),
        "{err}"
    );
    assert!(
        files_in(&d.join("samples")).is_empty(),
        "no partial sample log"
    );
}

/// A 64 KiB tmpfs mounted on `dir`, unmounted on drop; `None` without the privilege to mount.
struct TinyFs(PathBuf);

impl TinyFs {
    fn mount(dir: &Path) -> Option<Self> {
        std::fs::create_dir_all(dir).unwrap();
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", "size=64k", "tmpfs"])
            .arg(dir)
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        ok.then(|| Self(dir.to_owned()))
    }
}

impl Drop for TinyFs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_full_file_system_keeps_the_metrics_and_leaves_no_file() {
    let d = tmpdir("enospc");
    write(&d, "a.toml", &scenario("a", 20.0, 1000.0));
    let Some(fs) = TinyFs::mount(&d.join("full")) else {
        eprintln!("skipped: cannot mount a tmpfs here (needs root); EFBIG and /dev/full cover it");
        return;
    };
    let o = run(&d, &["run", "--json", "--out-dir", "full", "a.toml"]);
    let listing = files_in(&fs.0);
    drop(fs);
    code(&o, 1);
    printed_metrics(&o, "a");
    let err = text(&o.stderr);
    assert!(
        err.contains("full/a.mcap") && err.contains("No space left on device"),
        "{err}"
    );
    assert!(listing.is_empty(), "no partial or empty file: {listing:?}");
}
