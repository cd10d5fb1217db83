//! # twistcar-verify
//!
//! Independent evidence for the expansions: the series of `twistcar-perturb`, evaluated exactly
//! at a parameter point, against the numeric crate's integration of the full dimensional model
//! (constraints, singular mass matrix, 6×6 solve — no shared derivation). Reports the maximum
//! error over a time window for a grid of ε, the fitted log-log slope, and the slope the series
//! predicts: the first omitted order whose coefficient does not vanish (found by expanding
//! further, not assumed).
//!
//! It owns the comparison and its report; it must not derive anything itself.

#![warn(missing_docs)]

mod angle_check;
mod compare;
mod error;
mod file_vehicle;
mod gait_signal;
mod model_check;
mod point;
mod report;
mod torque_check;
mod torque_figures;

pub use angle_check::{angle_spec, fig5_data, simulate_angle, verify_angle, Fig5Data};
pub(crate) use compare::{compare, eval, track_of, vanishing, Exact, PointSeries, Track};
pub use error::VerifyError;
pub use file_vehicle::FileVehicle;
pub use gait_signal::gait_signal;
pub use model_check::{simulate_model, verify_model, ModelPoint};
pub use point::{default_points, default_torque_points, ParameterPoint};
pub use report::{ErrorRow, LongTimeCheck, SlopeFit, VerifyReport};
pub use torque_check::{
    long_time_torque, simulate_torque, simulate_torque_from, steady_after_transient, torque_spec, torque_window,
    verify_torque, TorqueStart,
};
pub use torque_figures::{fig6_data, fig7_data, fig8_data, Fig6Data, Fig7Data, Fig8Data};
