//! # twistcar-figures
//!
//! SVG line plots (with plotters) and the CSV behind each one, and the recipes that reproduce
//! the paper's figures: the simulations of Figs. 2–4 from the numeric crate, and Figs. 5–8, the
//! engine's series beside the simulations, from the verify crate.
//!
//! It owns: plot layout (legends drawn as their curves, placed where they cover the fewest data
//! points; tick labels without rounding noise or "-0"), colour maps with arrows and paths over a
//! plane of two shapes ([`FieldPlot`], sysplotter's pictures), vehicle snapshots, file writing. It must
//! not know how the data was derived: it takes samples and curves and draws them.

#![warn(missing_docs)]
mod field;
mod paper;
mod plot;
mod series;
mod symbols;

pub use field::{FieldPlot, OnGrid};
pub use paper::{paper_figures, FigureFile};
pub use plot::{tick_label, write_csv, LinePlot, LineStyle, Series, VehicleSnapshot};
pub use series::series_figures;
pub use symbols::symbol;

/// Why a figure could not be written.
#[derive(Debug)]
pub enum FigureError {
    /// Writing a file failed.
    Io(std::path::PathBuf, std::io::Error),
    /// Writing a figure or its CSV failed (or was refused: a directory, one of the inputs).
    File(twistcar_files::FileError),
    /// Drawing failed (plotters' message).
    Draw(String),
    /// A simulation behind a figure failed.
    Simulation(String),
}

impl std::fmt::Display for FigureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Io(p, e) => write!(f, "cannot write {}: {e}", p.display()),
            Self::File(e) => write!(f, "cannot write {e}"),
            Self::Draw(m) => write!(f, "drawing failed: {m}"),
            Self::Simulation(m) => write!(f, "simulation failed: {m}"),
        }
    }
}

impl std::error::Error for FigureError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io(_, e) => Some(e),
            Self::File(e) => Some(e),
            _ => None,
        }
    }
}
