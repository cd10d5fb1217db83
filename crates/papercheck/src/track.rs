//! Sampling a run of the paper vehicle where a comparison needs it.

use twistcar_paper_vehicle::Simulation;

use twistcar_verify::{Track, VerifyError};

/// (v_x, θ) of a dedicated-simulator run at `times`.
pub(crate) fn track_of(sim: Result<Simulation, VerifyError>, times: &[f64]) -> Result<Track, VerifyError> {
    let sim = sim?;
    times
        .iter()
        .map(|&t| {
            sim.sample(t)
                .map(|s| (s.vx, s.theta))
                .ok_or_else(|| VerifyError::Request(format!("t = {t} is outside the simulated window")))
        })
        .collect()
}
