//! # twistcar-figures
//!
//! SVG line plots (with plotters) and the CSV behind each one, and the recipes that reproduce
//! the paper's simulation figures (Figs. 2–4) from the numeric crate.
//!
//! It owns: plot layout, vehicle snapshots, file writing. It must not know how the data was
//! derived: it takes samples from `twistcar-numeric` (or any (x, y) series) and draws them.

mod paper;
mod plot;

pub use paper::{paper_figures, FigureFile};
pub use plot::{write_csv, LinePlot, LineStyle, Series, VehicleSnapshot};

/// Why a figure could not be written.
#[derive(Debug)]
pub enum FigureError {
    /// Writing a file failed.
    Io(std::path::PathBuf, std::io::Error),
    /// Drawing failed (plotters' message).
    Draw(String),
    /// A simulation behind a figure failed.
    Simulation(String),
}

impl std::fmt::Display for FigureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Io(p, e) => write!(f, "cannot write {}: {e}", p.display()),
            Self::Draw(m) => write!(f, "drawing failed: {m}"),
            Self::Simulation(m) => write!(f, "simulation failed: {m}"),
        }
    }
}

impl std::error::Error for FigureError {}
