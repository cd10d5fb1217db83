//! # twistcar-files
//!
//! The files a command reads and writes, handled so that no run can destroy one:
//!
//! - an output over a regular file (or at a new path) is written to a temporary beside it and
//!   renamed over it only when complete ([`Output`], [`write()`]); a symbolic link is followed, so
//!   the link stays and its target is replaced;
//! - an output that is a device, a FIFO or a socket (`/dev/null`, `/dev/stdout`, a named pipe) is
//!   written in place, as standard output would be, never replaced by a regular file;
//! - an output that is one of the files this process read as input ([`read_input`]) is
//!   refused: `simulate --model m.toml -o m.toml` cannot overwrite the model;
//! - a temporary is removed when its write fails, when its [`Output`] is dropped uncommitted
//!   (an error or a panic), and on SIGINT, SIGTERM or SIGHUP (the process then exits with 130);
//!   one left behind by a process that died without a chance to clean up (a `kill -9`, an
//!   abort) is removed by the next write to the same path ([`temporaries`]);
//! - an input is read only if it is a regular file of bounded size, so `@/dev/zero` or a FIFO
//!   can neither exhaust memory nor block.
//!
//! It owns: the policy above and its errors. It must not know what is written (figures, CSV,
//! generated code) or which command writes it.
//!
//! Hand-written rather than taken from `tempfile`/`atomicwrites`: those replace whatever is at
//! the path (the defect this crate exists to prevent) and know nothing of inputs or signals.
//! Signals go through `ctrlc`, small and made for it; file identity is (device, inode) from the
//! metadata on Unix (`same-file` elsewhere: it opens the files, which blocks on a FIFO).
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("twistcar-files-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let path = dir.join("out.csv");
//! twistcar_files::write(&path, b"t,x\n0,1\n").unwrap();
//! assert_eq!(std::fs::read_to_string(&path).unwrap(), "t,x\n0,1\n");
//! // Unchanged content leaves the file untouched.
//! assert!(!twistcar_files::write_if_changed(&path, b"t,x\n0,1\n").unwrap());
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

#![warn(missing_docs)]

mod dirs;
mod error;
mod inputs;
mod output;
pub mod temporaries;

pub use dirs::create_dir;
pub use error::FileError;
pub use inputs::{read_input, refuse_if_input};
pub use output::{write, write_if_changed, Output};
