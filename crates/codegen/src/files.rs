//! Generated files on disk: written atomically, left untouched when unchanged, and compared
//! with the generator's output by the drift check.

use std::path::{Path, PathBuf};

/// A generated file: its name (relative to the output directory) and contents.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeneratedFile {
    /// File name, relative to the output directory.
    pub name: String,
    /// The file's text.
    pub contents: String,
}

/// Writes a file atomically: a temporary file in the same directory, then a rename; the
/// temporary is removed if either fails. A file whose content is already identical is left
/// untouched (its modification time too, so builds that depend on it stay fresh).
pub fn write_atomic(dir: &Path, file: &GeneratedFile) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let path = dir.join(&file.name);
    if read_bounded(&path, file.contents.len() as u64).is_ok_and(|old| old == file.contents) {
        return Ok(path);
    }
    let tmp = dir.join(format!(".{}.tmp{}", file.name, std::process::id()));
    std::fs::write(&tmp, &file.contents).and_then(|_| std::fs::rename(&tmp, &path)).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })?;
    Ok(path)
}

/// Largest checked-in file `check` reads (the biggest generated module is ~2 MB).
pub const MAX_CHECKED_FILE: u64 = 64 << 20;

/// Reads a regular file of at most `limit` bytes: a FIFO, a device (a symlink to /dev/zero) or
/// a huge file is refused without reading it, so a check can neither hang nor exhaust memory.
fn read_bounded(path: &Path, limit: u64) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind, Read};
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(Error::new(ErrorKind::InvalidInput, "not a regular file"));
    }
    if meta.len() > limit {
        return Err(Error::new(ErrorKind::InvalidInput, format!("larger than {limit} bytes")));
    }
    let mut text = String::new();
    std::fs::File::open(path)?.take(limit + 1).read_to_string(&mut text)?;
    if text.len() as u64 > limit {
        return Err(Error::new(ErrorKind::InvalidInput, format!("larger than {limit} bytes")));
    }
    Ok(text)
}

/// The files in `dir` that differ from (or are missing for) the generated ones, each with a reason.
pub fn check(dir: &Path, files: &[GeneratedFile]) -> Vec<String> {
    let mut out = Vec::new();
    for f in files {
        let path = dir.join(&f.name);
        match read_bounded(&path, MAX_CHECKED_FILE) {
            Err(e) => out.push(format!("{}: cannot be read ({e})", path.display())),
            Ok(text) if text != f.contents => {
                let line = text
                    .lines()
                    .zip(f.contents.lines())
                    .position(|(a, b)| a != b)
                    .map_or_else(|| text.lines().count().min(f.contents.lines().count()) + 1, |i| i + 1);
                out.push(format!("{}: differs from the generator's output (first at line {line})", path.display()));
            }
            Ok(_) => {}
        }
    }
    out
}
