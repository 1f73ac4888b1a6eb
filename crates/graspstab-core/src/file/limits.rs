//! The limits on what a grasp file (or a constant-force file) may hold, and reading a file
//! under them.
//!
//! A file is read through a cap of [`MAX_FILE_BYTES`] (16 MiB) bytes: the read itself
//! stops one byte past the cap, so a stream without a size (`/dev/zero`, a pipe) is refused
//! as quickly as a large regular file, in bounded memory. The largest grasp has
//! [`MAX_FINGERS`] fingers of at most [`MAX_JOINTS`] joints each; a file with more is
//! refused at the key that exceeds the limit, before the rest is read.
//!
//! ```
//! use std::io::Read;
//! use graspstab_core::file::{read_text_capped, MAX_FILE_BYTES};
//! let zeros = std::io::repeat(0).take(MAX_FILE_BYTES as u64 + 10);
//! let err = read_text_capped(zeros, "<stdin>").unwrap_err();
//! assert!(err.reason.contains("16 MiB"));
//! let ok = read_text_capped("format = 1\n".as_bytes(), "x.toml").unwrap();
//! assert_eq!(ok, "format = 1\n");
//! ```

use std::io::Read;
use std::path::Path;

use super::FileError;

/// The largest file (bytes) read: 16 MiB, some thousand times a grasp of
/// [`MAX_FINGERS`] fingers with [`MAX_JOINTS`] joints each.
pub const MAX_FILE_BYTES: usize = 16 * 1024 * 1024;

/// The largest number of `[[finger]]` tables in a grasp file.
pub const MAX_FINGERS: usize = 64;

/// The largest number of `[[finger.joint]]` tables in one finger.
pub const MAX_JOINTS: usize = 64;

fn whole_file_error(origin: &str, reason: String) -> FileError {
    FileError {
        file: origin.to_owned(),
        line: None,
        column: None,
        key: String::new(),
        reason,
    }
}

fn too_large(origin: &str, what: &str) -> FileError {
    whole_file_error(
        origin,
        format!(
            "{what} is larger than {} MiB, the largest file read (MAX_FILE_BYTES); a grasp \
             file is a few kilobytes",
            MAX_FILE_BYTES >> 20
        ),
    )
}

/// Refuses a text longer than [`MAX_FILE_BYTES`] (for text already in memory, e.g. a
/// Python string given to `loads`).
pub(crate) fn check_text_size(text: &str, origin: &str) -> Result<(), FileError> {
    if text.len() > MAX_FILE_BYTES {
        return Err(too_large(origin, "the text"));
    }
    Ok(())
}

/// Reads all of `reader` as UTF-8 text, refusing it as soon as more than
/// [`MAX_FILE_BYTES`] bytes have come (the read stops there: an endless stream is
/// refused in bounded time and memory). `origin` names it in errors.
pub fn read_text_capped(reader: impl Read, origin: &str) -> Result<String, FileError> {
    let mut bytes = Vec::new();
    reader
        .take(MAX_FILE_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| whole_file_error(origin, format!("cannot read the file: {e}")))?;
    if bytes.len() > MAX_FILE_BYTES {
        return Err(too_large(origin, "the input"));
    }
    String::from_utf8(bytes).map_err(|e| {
        whole_file_error(
            origin,
            format!(
                "the file is not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// Reads the file `path` as text under the cap of [`read_text_capped`]; a regular file
/// whose size is already over the cap is refused without reading it. Errors name the
/// file as `path` displays.
///
/// ```
/// use graspstab_core::file::read_file_capped;
/// let err = read_file_capped(std::path::Path::new("/no/such/grasp.toml")).unwrap_err();
/// assert!(err.reason.starts_with("cannot read the file"));
/// ```
pub fn read_file_capped(path: &Path) -> Result<String, FileError> {
    let origin = path.display().to_string();
    let file = std::fs::File::open(path)
        .map_err(|e| whole_file_error(&origin, format!("cannot read the file: {e}")))?;
    if let Ok(meta) = file.metadata() {
        if meta.is_file() && meta.len() > MAX_FILE_BYTES as u64 {
            return Err(too_large(&origin, "the file"));
        }
    }
    read_text_capped(file, &origin)
}
