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

/// Writes a generated file into `dir` through [`twistcar_files::write_if_changed`]: atomically
/// over a regular file, in place on a device, never over an input; a file whose content is
/// already identical is left untouched (its modification time too, so builds that depend on it
/// stay fresh). Returns the path and whether the file changed.
pub fn write_atomic(dir: &Path, file: &GeneratedFile) -> Result<(PathBuf, bool), twistcar_files::FileError> {
    twistcar_files::create_dir(dir)?;
    let path = dir.join(&file.name);
    let changed = twistcar_files::write_if_changed(&path, file.contents.as_bytes())?;
    Ok((path, changed))
}

/// Largest checked-in file `check` reads (the biggest generated module is ~2 MB).
pub const MAX_CHECKED_FILE: u64 = 64 << 20;

/// The files in `dir` that differ from (or are missing for) the generated ones, each with a reason.
pub fn check(dir: &Path, files: &[GeneratedFile]) -> Vec<String> {
    let mut out = Vec::new();
    for f in files {
        let path = dir.join(&f.name);
        match twistcar_files::read_input(&path, MAX_CHECKED_FILE) {
            Err(e) => out.push(format!("cannot be read: {e}")),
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
