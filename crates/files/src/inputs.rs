//! Inputs: read only when they are regular files of bounded size, and remembered so that no
//! output of the same process replaces them.
//!
//! The set is the process's (a static): a command reads its model, gait files and checked
//! files in several places before it writes, and every output must be checked against all of
//! them without each command threading a list through.

use crate::FileError;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

static INPUTS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Reads a regular file of at most `limit` bytes and remembers it as an input. A device, FIFO
/// or directory is refused before it is opened (so `/dev/zero` or a pipe cannot exhaust memory
/// or block), and a file larger than `limit` is refused, also when its size was not known in
/// advance (files under /proc report 0).
pub fn read_input(path: &Path, limit: u64) -> Result<String, FileError> {
    let meta = std::fs::metadata(path).map_err(|e| FileError::io(path, e))?;
    if !meta.is_file() {
        return Err(FileError::NotRegular(path.to_path_buf()));
    }
    if meta.len() > limit {
        return Err(FileError::TooLarge { path: path.to_path_buf(), limit });
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(limit + 1).read_to_end(&mut bytes))
        .map_err(|e| FileError::io(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(FileError::TooLarge { path: path.to_path_buf(), limit });
    }
    let text = String::from_utf8(bytes)
        .map_err(|_| FileError::io(path, std::io::Error::new(std::io::ErrorKind::InvalidData, "not UTF-8 text")))?;
    if let Ok(mut inputs) = INPUTS.lock() {
        inputs.push(path.to_path_buf());
    }
    Ok(text)
}

/// Refuses `path` when it is (the same file as) one of the inputs read so far.
pub fn refuse_if_input(path: &Path) -> Result<(), FileError> {
    let inputs = INPUTS.lock().map(|i| i.clone()).unwrap_or_default();
    if inputs.iter().any(|input| same_file(input, path)) {
        return Err(FileError::IsInput(path.to_path_buf()));
    }
    Ok(())
}

/// Whether `a` and `b` are one file, from their metadata: opening them (as `same-file` does)
/// would block on a FIFO until a writer comes — the writer being this process.
#[cfg(unix)]
fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => (x.dev(), x.ino()) == (y.dev(), y.ino()),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(a: &Path, b: &Path) -> bool {
    same_file::is_same_file(a, b).unwrap_or(false)
}
