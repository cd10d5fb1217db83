//! A gait as the numeric crate's input: s(t) = offset + amplitude · g(ω t), g's harmonics as
//! amplitude–phase pairs (the one place the exact gait becomes floating-point input).

use twistcar_numeric::{Harmonic, InputSignal, Shape};
use twistcar_perturb::Gait;

/// offset + amplitude · g(ω t) as an [`InputSignal`].
pub fn gait_signal(gait: &Gait, offset: f64, amplitude: f64, omega: f64) -> InputSignal {
    let (constant, harmonics) = gait.harmonics();
    InputSignal {
        offset: offset + amplitude * constant,
        omega,
        shape: Shape::Harmonics {
            terms: harmonics
                .into_iter()
                .map(|(a, n, phase)| Harmonic { amplitude: amplitude * a, multiple: f64::from(n), phase })
                .collect(),
        },
    }
}
