//! Outputs that appear whole or not at all.
//!
//! Every file susp writes (MCAP logs, `--samples-csv`, `--log-samples`, Python's `log=`) goes
//! through [`AtomicFile`]: the bytes go to a new temporary file in the destination's directory
//! (same file system, so the rename below cannot degrade into a copy), which is flushed, synced
//! to disk (`fsync`) and renamed over the destination by [`AtomicFile::commit`]. Hence:
//!
//! - a reader never sees a half-written output, and a run that is killed, fails or hits a full
//!   disk leaves the previous file at that path untouched;
//! - two writers of one path (processes or threads) each write their own temporary file; the
//!   last rename wins and the result is always one complete file, never a mix;
//! - a symlink at the destination is not followed: the rename replaces the link itself, so the
//!   file it pointed to is never written (an attacker's link cannot redirect an output);
//! - an output that is dropped without [`AtomicFile::commit`] (an error, a panic) removes its
//!   temporary file, so no partial or empty file is left behind. Only `SIGKILL` or a power loss
//!   can leave a `.<name>.<pid>.<n>.susp-tmp` file next to the destination.
//!
//! A destination that already exists and is a character or block device, a FIFO or a socket
//! (`/dev/null`, `/dev/stdout`, a named pipe) is written in place: renaming over it would
//! replace the device node, and atomicity means nothing for a stream. A directory at the
//! destination is refused. A regular file that is replaced keeps its permissions.
//!
//! Errors name the destination and keep the operating system's error as their source (see
//! [`PathError`], whose `source()` is the OS error), so the CLI prints e.g. `logs/a.mcap: writing: No space
//! left on device (os error 28)` and Python raises `OSError` with `errno` and `filename`.

use std::fmt;
use std::fs::{self, File, OpenOptions};
use std::io::{self, ErrorKind, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// An I/O error on an output file, naming the destination and what was being done.
#[derive(Debug)]
pub struct PathError {
    /// The destination path the user asked for (not the temporary file).
    pub path: PathBuf,
    /// What failed: "creating", "writing", "syncing", "renaming into place", …
    pub what: &'static str,
    /// The underlying error (with its OS error code where there is one).
    pub source: io::Error,
}

impl fmt::Display for PathError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.path.display(), self.what, self.source)
    }
}

impl std::error::Error for PathError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.source)
    }
}

/// `e` as an error of the same kind that names `path` and `what`; an error that already names
/// a path (a [`PathError`]) is returned as it is, so messages never repeat the path.
pub fn path_error(path: &Path, what: &'static str, e: io::Error) -> io::Error {
    if e.get_ref().is_some_and(|inner| inner.is::<PathError>()) {
        return e;
    }
    io::Error::new(
        e.kind(),
        PathError {
            path: path.to_owned(),
            what,
            source: e,
        },
    )
}

/// The destination path of `e` when it is a [`PathError`].
pub fn error_path(e: &io::Error) -> Option<&Path> {
    e.get_ref()
        .and_then(|inner| inner.downcast_ref::<PathError>())
        .map(|p| p.path.as_path())
}

/// Distinguishes the temporary files of one process (threads, several outputs at once).
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// At most this many bytes of the destination's name go into the temporary file's name, so the
/// temporary name stays within the file system's limit (255 bytes) whatever the destination's.
const NAME_PREFIX: usize = 64;

/// A file written to a temporary path and renamed into place by [`AtomicFile::commit`].
#[derive(Debug)]
pub struct AtomicFile {
    file: Option<File>,
    dest: PathBuf,
    /// The temporary file while uncommitted; `None` for a device or FIFO written in place.
    tmp: Option<PathBuf>,
}

impl AtomicFile {
    /// Starts an output at `dest`: creates a new temporary file next to it (see the module
    /// documentation for devices, FIFOs, symlinks and directories at `dest`). Nothing at `dest`
    /// changes until [`commit`](Self::commit).
    pub fn create(dest: &Path) -> io::Result<Self> {
        let err = |what, e| path_error(dest, what, e);
        // A regular file being replaced keeps its permissions (a log made private stays so).
        let mut keep_permissions = None;
        match fs::symlink_metadata(dest) {
            Ok(m) if m.is_dir() => {
                return Err(err(
                    "creating",
                    io::Error::new(ErrorKind::IsADirectory, "is a directory"),
                ));
            }
            Ok(m) if !m.is_file() && !m.file_type().is_symlink() => {
                // A device, FIFO or socket: write in place (renaming would replace the node).
                let file = OpenOptions::new()
                    .write(true)
                    .truncate(true)
                    .open(dest)
                    .map_err(|e| err("opening", e))?;
                return Ok(Self {
                    file: Some(file),
                    dest: dest.to_owned(),
                    tmp: None,
                });
            }
            Ok(m) if m.is_file() => keep_permissions = Some(m.permissions()),
            Ok(_) => {}
            Err(e) if e.kind() == ErrorKind::NotFound => {}
            Err(e) => return Err(err("creating", e)),
        }
        let name = dest.file_name().ok_or_else(|| {
            err(
                "creating",
                io::Error::new(ErrorKind::InvalidInput, "the path names no file"),
            )
        })?;
        let dir = match dest.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let shown: String = name
            .to_string_lossy()
            .chars()
            .scan(0, |len, c| {
                *len += c.len_utf8();
                (*len <= NAME_PREFIX).then_some(c)
            })
            .collect();
        // create_new (O_EXCL) never opens an existing file, nor one planted as a symlink; a
        // leftover of a killed process with the same pid and counter is skipped.
        for _ in 0..100 {
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let tmp = dir.join(format!(".{shown}.{}.{n}.susp-tmp", std::process::id()));
            match OpenOptions::new().write(true).create_new(true).open(&tmp) {
                Ok(file) => {
                    let out = Self {
                        file: Some(file),
                        dest: dest.to_owned(),
                        tmp: Some(tmp),
                    };
                    if let (Some(p), Some(f)) = (keep_permissions, out.file.as_ref()) {
                        // Dropping `out` on error removes the temporary file.
                        f.set_permissions(p).map_err(|e| err("creating", e))?;
                    }
                    return Ok(out);
                }
                Err(e) if e.kind() == ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(err("creating", e)),
            }
        }
        Err(err(
            "creating",
            io::Error::new(
                ErrorKind::AlreadyExists,
                "no free temporary file name in the directory",
            ),
        ))
    }

    /// The destination path.
    pub fn path(&self) -> &Path {
        &self.dest
    }

    fn committed() -> io::Error {
        io::Error::other("output already committed")
    }

    /// Syncs the temporary file to disk and renames it over the destination. On error nothing
    /// is left: the temporary file is removed and the destination keeps its previous content.
    pub fn commit(mut self) -> io::Result<()> {
        let Some(file) = self.file.take() else {
            return Ok(());
        };
        let Some(tmp) = self.tmp.clone() else {
            // Written in place (a device or FIFO): nothing to sync or rename.
            return Ok(());
        };
        file.sync_all()
            .map_err(|e| path_error(&self.dest, "syncing to disk", e))?;
        drop(file);
        fs::rename(&tmp, &self.dest)
            .map_err(|e| path_error(&self.dest, "renaming into place", e))?;
        self.tmp = None;
        // Make the rename itself durable. Best effort: the file is complete and in place, and
        // some file systems refuse to sync a directory (EINVAL), which must not turn a written
        // output into a reported failure.
        if let Some(dir) = self.dest.parent() {
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            if let Ok(d) = File::open(dir) {
                let _ = d.sync_all();
            }
        }
        Ok(())
    }
}

// Closures capture `self.dest` and `self.file` separately, so errors name the destination
// without cloning it on every call.
impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self.file.as_mut() {
            Some(f) => f
                .write(buf)
                .map_err(|e| path_error(&self.dest, "writing", e)),
            None => Err(Self::committed()),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match self.file.as_mut() {
            Some(f) => f.flush().map_err(|e| path_error(&self.dest, "writing", e)),
            None => Err(Self::committed()),
        }
    }
}

impl Seek for AtomicFile {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        match self.file.as_mut() {
            Some(f) => f
                .seek(pos)
                .map_err(|e| path_error(&self.dest, "seeking", e)),
            None => Err(Self::committed()),
        }
    }
}

impl Drop for AtomicFile {
    /// An output that was not committed is discarded: no partial file stays behind.
    fn drop(&mut self) {
        self.file = None;
        if let Some(tmp) = self.tmp.take() {
            let _ = fs::remove_file(tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("susp-atomic-unit-{}-{tag}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    fn names(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn nothing_changes_until_commit_and_a_dropped_output_leaves_nothing() {
        let d = dir("commit");
        let dest = d.join("out.txt");
        fs::write(&dest, "old").unwrap();
        let mut f = AtomicFile::create(&dest).unwrap();
        f.write_all(b"new").unwrap();
        assert_eq!(fs::read_to_string(&dest).unwrap(), "old");
        assert_eq!(
            names(&d).len(),
            2,
            "the temporary file is beside the destination"
        );
        drop(f);
        assert_eq!(fs::read_to_string(&dest).unwrap(), "old");
        assert_eq!(names(&d), ["out.txt"], "the temporary file is removed");

        let mut f = AtomicFile::create(&dest).unwrap();
        f.write_all(b"new").unwrap();
        f.commit().unwrap();
        assert_eq!(fs::read_to_string(&dest).unwrap(), "new");
        assert_eq!(names(&d), ["out.txt"]);
        fs::remove_dir_all(&d).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_replaced_file_keeps_its_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let d = dir("mode");
        let dest = d.join("private.mcap");
        fs::write(&dest, "old").unwrap();
        fs::set_permissions(&dest, fs::Permissions::from_mode(0o600)).unwrap();
        let mut f = AtomicFile::create(&dest).unwrap();
        f.write_all(b"new").unwrap();
        f.commit().unwrap();
        let mode = fs::metadata(&dest).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o600);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_directory_is_refused_and_errors_keep_the_os_error() {
        let d = dir("isdir");
        let e = AtomicFile::create(&d).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::IsADirectory);
        assert_eq!(error_path(&e), Some(d.as_path()));
        let missing = d.join("no/such/dir/out.txt");
        let e = AtomicFile::create(&missing).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::NotFound);
        let os = e
            .get_ref()
            .and_then(|inner| std::error::Error::source(inner))
            .and_then(|s| s.downcast_ref::<io::Error>())
            .and_then(io::Error::raw_os_error);
        assert!(os.is_some(), "errno survives the wrapping: {e:?}");
        assert!(
            e.to_string().starts_with(&missing.display().to_string()),
            "{e}"
        );
        // Wrapping again does not repeat the path.
        let again = path_error(Path::new("other"), "writing", e);
        assert!(!again.to_string().contains("other"), "{again}");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_long_destination_name_still_gets_a_temporary_file() {
        let d = dir("long");
        let dest = d.join("x".repeat(250));
        let mut f = AtomicFile::create(&dest).unwrap();
        f.write_all(b"ok").unwrap();
        f.commit().unwrap();
        assert_eq!(fs::read_to_string(&dest).unwrap(), "ok");
        fs::remove_dir_all(&d).unwrap();
    }
}
