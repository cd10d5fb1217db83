//! # twistcar-verify
//!
//! Independent evidence for the expansions of any model: the series of `twistcar-perturb`,
//! evaluated exactly at a parameter point, against `twistcar-numeric`'s integration of the model
//! file's full constrained equations ([`FileVehicle`]: its entries as written, in floating point,
//! dual-number derivatives — no shared derivation). Reports the maximum error over a time window
//! for a grid of ε, the fitted log-log slope, and the slope the series predicts: the first omitted
//! order whose coefficient does not vanish (found by expanding further, not assumed).
//!
//! It owns the comparison ([`compare`], for any kind of point and simulator) and its report; it
//! must not derive anything itself, nor know any vehicle: the paper's twistcar against its
//! dedicated integrator is `twistcar-papercheck`'s, built on [`compare`].

#![warn(missing_docs)]

mod compare;
mod compiled_entry;
mod error;
mod file_vehicle;
mod gait_signal;
mod model_check;
mod report;

pub use compare::{compare, eval, vanishing, Exact, PointQuantity, PointSeries, Track, TrackFn, SLOPE_TOLERANCE};
pub use error::VerifyError;
pub use file_vehicle::FileVehicle;
pub use gait_signal::gait_signal;
pub use model_check::{simulate_model, verify_model, ModelPoint};
pub use report::{ErrorRow, LongTimeCheck, SlopeFit, VerifyReport};
