//! The errno of a `std::io::Error`, for the `OSError` Python raises.
//!
//! The engine does not always hand back the operating system's error as it came: the MCAP
//! writer wraps it (`io::Error::other(McapError::Io(e))`), and messages are added on the way
//! (`io::Error::new(kind, "path: …")`). A Python caller needs `e.errno` (ENOSPC on a full disk,
//! EACCES, …) to react, so the wrapped errors are searched for the original code, and where only
//! the kind survived, the kind is mapped back to its errno.

use std::io::{self, ErrorKind};

use pyo3::prelude::*;

/// The errno of `e`: its own OS code, else that of an `io::Error` wrapped inside it (through
/// `get_ref` and `source`), else the errno of the outermost error kind that has one.
pub fn errno(py: Python<'_>, e: &io::Error) -> Option<i32> {
    let mut kind = None;
    let mut node: Option<&(dyn std::error::Error + 'static)> = None;
    let mut io_err = Some(e);
    // Bounded: a chain of errors is short, and a cyclic one must not hang.
    for _ in 0..32 {
        if let Some(io) = io_err {
            if let Some(code) = io.raw_os_error() {
                return Some(code);
            }
            if kind.is_none() {
                kind = kind_errno_name(io.kind());
            }
            // `io::Error::source` skips the wrapped error itself: look at it first.
            node = io
                .get_ref()
                .map(|inner| inner as &(dyn std::error::Error + 'static));
        } else {
            node = node.and_then(|n| n.source());
        }
        match node {
            None => break,
            Some(n) => io_err = n.downcast_ref::<io::Error>(),
        }
    }
    let name = kind?;
    py.import("errno")
        .and_then(|m| m.getattr(name)?.extract::<i32>())
        .ok()
}

/// The errno name of an error kind that has one (its value is looked up in Python's `errno`
/// module, so it is that of the platform).
fn kind_errno_name(kind: ErrorKind) -> Option<&'static str> {
    use ErrorKind as K;
    Some(match kind {
        K::NotFound => "ENOENT",
        K::PermissionDenied => "EACCES",
        K::AlreadyExists => "EEXIST",
        K::NotADirectory => "ENOTDIR",
        K::IsADirectory => "EISDIR",
        K::FileTooLarge => "EFBIG",
        K::StorageFull => "ENOSPC",
        K::ReadOnlyFilesystem => "EROFS",
        K::BrokenPipe => "EPIPE",
        K::InvalidFilename => "ENAMETOOLONG",
        K::DirectoryNotEmpty => "ENOTEMPTY",
        K::QuotaExceeded => "EDQUOT",
        K::Interrupted => "EINTR",
        K::ResourceBusy => "EBUSY",
        K::CrossesDevices => "EXDEV",
        K::TooManyLinks => "EMLINK",
        K::Deadlock => "EDEADLK",
        K::StaleNetworkFileHandle => "ESTALE",
        _ => return None,
    })
}
