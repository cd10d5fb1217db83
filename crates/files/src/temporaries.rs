//! Temporary files beside an output: named `.NAME.PID-N.twistcar-tmp`, registered while they
//! live so that SIGINT, SIGTERM and SIGHUP remove them, and removed by the next write to the
//! same output when the process that made them is gone.

use crate::FileError;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, Once};

/// The suffix every temporary carries.
pub const SUFFIX: &str = ".twistcar-tmp";

static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static HANDLER: Once = Once::new();
static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A temporary file that is removed when dropped, unless it was [`persist`](Self::persist)ed.
#[derive(Debug)]
pub(crate) struct Temporary {
    path: PathBuf,
    kept: bool,
}

impl Temporary {
    /// A new, empty temporary beside `target` (created exclusively, so no file is clobbered);
    /// errors name `target`, the path the user gave.
    pub(crate) fn beside(target: &Path) -> Result<(Self, std::fs::File), FileError> {
        install_cleanup_on_signals();
        let dir = parent(target);
        let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        remove_stale(dir, &name);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let path = dir.join(format!(".{name}.{}-{n}{SUFFIX}", std::process::id()));
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
            .map_err(|e| FileError::io(target, e))?;
        if let Ok(mut live) = LIVE.lock() {
            live.push(path.clone());
        }
        Ok((Self { path, kept: false }, file))
    }

    /// Renames the temporary over `target`.
    pub(crate) fn persist(mut self, target: &Path) -> Result<(), FileError> {
        std::fs::rename(&self.path, target).map_err(|e| FileError::io(target, e))?;
        self.kept = true;
        Ok(())
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        if !self.kept {
            let _ = std::fs::remove_file(&self.path);
        }
        if let Ok(mut live) = LIVE.lock() {
            live.retain(|p| p != &self.path);
        }
    }
}

/// The directory a path lies in ("." for a bare file name).
pub(crate) fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// On SIGINT, SIGTERM or SIGHUP: remove the live temporaries, then exit with 130. Installed
/// once, when the first temporary is made; a handler the program installed itself is kept.
fn install_cleanup_on_signals() {
    HANDLER.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            remove_live();
            std::process::exit(130);
        });
    });
}

/// Removes every temporary this process has open (what the signal handler does).
pub fn remove_live() {
    let live = LIVE.lock().map(|l| l.clone()).unwrap_or_default();
    for p in live {
        let _ = std::fs::remove_file(p);
    }
}

/// The temporaries of output `name` in `dir` left by processes that no longer run. Only where
/// `/proc` tells which processes run (Linux); elsewhere nothing is judged stale.
pub fn stale(dir: &Path, name: &str) -> Vec<PathBuf> {
    if !Path::new("/proc/self").exists() {
        return Vec::new();
    }
    let prefix = format!(".{name}.");
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    entries
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let file = e.file_name().to_string_lossy().into_owned();
            let pid = file.strip_prefix(&prefix)?.strip_suffix(SUFFIX)?.split('-').next()?.parse::<u32>().ok()?;
            let running = Path::new("/proc").join(pid.to_string()).exists();
            (!running).then(|| e.path())
        })
        .collect()
}

fn remove_stale(dir: &Path, name: &str) {
    for p in stale(dir, name) {
        let _ = std::fs::remove_file(p);
    }
}
