//! What can go wrong with a file, named by its path.

use std::path::PathBuf;

/// A file that could not be read or written, with the reason.
#[derive(Debug)]
pub enum FileError {
    /// An operating-system error on `path`.
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The output path is a directory.
    IsDirectory(PathBuf),
    /// An output directory's path is something else (a file, a device).
    NotDirectory(PathBuf),
    /// The output path is a symbolic link to nothing: replacing it would destroy the link.
    DanglingLink(PathBuf),
    /// The output path is a file this process read as input.
    IsInput(PathBuf),
    /// An input that is not a regular file (a device, a FIFO, a directory).
    NotRegular(PathBuf),
    /// An input larger than its limit.
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit in bytes.
        limit: u64,
    },
}

impl FileError {
    /// An I/O error on `path`.
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io { path: path.into(), source }
    }
}

impl std::fmt::Display for FileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Self::IsDirectory(p) => write!(f, "{}: is a directory; give a file name", p.display()),
            Self::NotDirectory(p) => {
                write!(f, "{}: not a directory (this output is a directory of files; give its path)", p.display())
            }
            Self::DanglingLink(p) => {
                write!(f, "{}: is a symbolic link to a missing file; writing would replace the link", p.display())
            }
            Self::IsInput(p) => write!(
                f,
                "{}: is one of this command's inputs; writing it would destroy it, so choose another output",
                p.display()
            ),
            Self::NotRegular(p) => write!(f, "{}: not a regular file (a device, pipe or directory)", p.display()),
            Self::TooLarge { path, limit } => write!(f, "{}: larger than {limit} bytes", path.display()),
        }
    }
}

impl std::error::Error for FileError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}
