//! An output file: replaced atomically when it is a regular file or new, written in place when
//! it is a device or a pipe, refused when it is a directory or one of the inputs.

use crate::temporaries::Temporary;
use crate::{refuse_if_input, FileError};
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// An output being written. Bytes go to a temporary beside the target (or straight to a device);
/// [`commit`](Self::commit) puts them in place. Dropped uncommitted, it leaves the target as it
/// was and removes the temporary.
#[derive(Debug)]
pub struct Output {
    path: PathBuf,
    target: Target,
}

#[derive(Debug)]
enum Target {
    /// A device, FIFO or socket, written as standard output would be.
    InPlace(BufWriter<std::fs::File>),
    /// A regular file or a new path: a temporary, renamed over `at` (the link's target when the
    /// path is a symbolic link) on commit.
    Replace { temporary: Temporary, file: BufWriter<std::fs::File>, at: PathBuf },
}

impl Output {
    /// Opens an output at `path` (see the crate doc for what each kind of path gets).
    pub fn create(path: &Path) -> Result<Self, FileError> {
        refuse_if_input(path)?;
        let target = match std::fs::metadata(path) {
            Ok(meta) if meta.is_dir() => return Err(FileError::IsDirectory(path.to_path_buf())),
            Ok(meta) if !meta.is_file() => {
                let file = std::fs::OpenOptions::new().write(true).open(path).map_err(|e| FileError::io(path, e))?;
                Target::InPlace(BufWriter::new(file))
            }
            Ok(meta) => {
                let at = std::fs::canonicalize(path).map_err(|e| FileError::io(path, e))?;
                let (temporary, file) = Temporary::beside(&at)?;
                // The replacement keeps the replaced file's permissions.
                let _ = file.set_permissions(meta.permissions());
                Target::Replace { temporary, file: BufWriter::new(file), at }
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                if std::fs::symlink_metadata(path).is_ok() {
                    return Err(FileError::DanglingLink(path.to_path_buf()));
                }
                let (temporary, file) = Temporary::beside(path)?;
                Target::Replace { temporary, file: BufWriter::new(file), at: path.to_path_buf() }
            }
            Err(e) => return Err(FileError::io(path, e)),
        };
        Ok(Self { path: path.to_path_buf(), target })
    }

    /// The path the output was opened at.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes the bytes and puts them in place (the rename, for a regular file).
    pub fn commit(self) -> Result<(), FileError> {
        let path = self.path;
        match self.target {
            Target::InPlace(mut file) => file.flush().map_err(|e| FileError::io(&path, e)),
            Target::Replace { temporary, file, at } => {
                let file = file.into_inner().map_err(|e| FileError::io(&path, e.into_error()))?;
                file.sync_all().map_err(|e| FileError::io(&path, e))?;
                drop(file);
                temporary.persist(&at)
            }
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.target {
            Target::InPlace(f) => f.write(buf),
            Target::Replace { file, .. } => file.write(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.target {
            Target::InPlace(f) => f.flush(),
            Target::Replace { file, .. } => file.flush(),
        }
    }
}

/// Writes `bytes` to `path` as an [`Output`]: all of them, or (on any failure) nothing changed.
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    let mut out = Output::create(path)?;
    out.write_all(bytes).map_err(|e| FileError::io(path, e))?;
    out.commit()
}

/// Like [`write()`], but a regular file that already holds `bytes` is left untouched (its
/// modification time too, so builds that depend on it stay fresh). Returns whether it wrote.
pub fn write_if_changed(path: &Path, bytes: &[u8]) -> Result<bool, FileError> {
    if holds(path, bytes) {
        refuse_if_input(path)?;
        return Ok(false);
    }
    write(path, bytes)?;
    Ok(true)
}

/// Whether `path` is a regular file whose content is `bytes` (read no further than that).
fn holds(path: &Path, bytes: &[u8]) -> bool {
    let Ok(meta) = std::fs::metadata(path) else { return false };
    if !meta.is_file() || meta.len() != bytes.len() as u64 {
        return false;
    }
    let mut old = Vec::with_capacity(bytes.len());
    std::fs::File::open(path).and_then(|f| f.take(bytes.len() as u64 + 1).read_to_end(&mut old)).is_ok() && old == bytes
}
