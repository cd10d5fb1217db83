//! Prescribed inputs: the steering angle φ(t) or the steering torque τ(t).

use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI};

/// One harmonic `amplitude · sin(multiple · ω t + phase)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Harmonic {
    /// Amplitude (rad for angle input, N·m for torque input).
    pub amplitude: f64,
    /// Frequency as a multiple of the base frequency ω.
    pub multiple: f64,
    /// Phase (rad).
    pub phase: f64,
}

/// Shape of a periodic input around its offset.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub enum Shape {
    /// A sum of harmonics (a plain sine is one harmonic of multiple 1).
    Harmonics {
        /// The harmonics, summed.
        terms: Vec<Harmonic>,
    },
    /// The prototype's triangle wave: `amplitude · (2/π) asin(sin(ω t + phase))`, in phase with a sine.
    Triangle {
        /// Peak value (rad for angle input, N·m for torque input).
        amplitude: f64,
        /// Phase ψ (rad).
        phase: f64,
    },
    /// The square wave `amplitude · sign(sin(ω t + phase))`, in phase with a sine: a torque
    /// only (an angle cannot jump), integrated piece by piece between its jumps.
    Square {
        /// Height (N·m).
        amplitude: f64,
        /// Phase ψ (rad).
        phase: f64,
    },
}

/// A prescribed signal `offset + shape(ω t)`, with its first two derivatives.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InputSignal {
    /// Constant part (φ0 or τ0).
    pub offset: f64,
    /// Base angular frequency ω (rad/s), > 0.
    pub omega: f64,
    /// The periodic part.
    pub shape: Shape,
}

/// Why an input signal cannot drive a simulation (a non-finite or negative setting, named).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InvalidSignal(pub &'static str);

impl std::fmt::Display for InvalidSignal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0)
    }
}

impl std::error::Error for InvalidSignal {}

impl InputSignal {
    /// `offset + amplitude · sin(ω t + phase)`.
    ///
    /// ```
    /// use twistcar_numeric::InputSignal;
    /// let phi = InputSignal::sine(0.0, 0.6, 1.0, 0.0);
    /// assert!((phi.value(1.0) - 0.6 * 1f64.sin()).abs() < 1e-15);
    /// ```
    pub fn sine(offset: f64, amplitude: f64, omega: f64, phase: f64) -> Self {
        Self { offset, omega, shape: Shape::Harmonics { terms: vec![Harmonic { amplitude, multiple: 1.0, phase }] } }
    }

    /// `offset + amplitude · tri(ω t + phase)`, a triangle wave with the zeros and peaks of a sine.
    pub fn triangle(offset: f64, amplitude: f64, omega: f64, phase: f64) -> Self {
        Self { offset, omega, shape: Shape::Triangle { amplitude, phase } }
    }

    /// `offset + amplitude · sign(sin(ω t + phase))`, a square wave with the zeros of a sine.
    pub fn square(offset: f64, amplitude: f64, omega: f64, phase: f64) -> Self {
        Self { offset, omega, shape: Shape::Square { amplitude, phase } }
    }

    /// A constant signal.
    pub fn constant(offset: f64) -> Self {
        Self { offset, omega: 1.0, shape: Shape::Harmonics { terms: vec![] } }
    }

    /// Checks that every number is finite and ω > 0; names the offending field.
    pub fn validate(&self) -> Result<(), InvalidSignal> {
        if !self.offset.is_finite() {
            return Err(InvalidSignal("offset must be finite"));
        }
        if !(self.omega.is_finite() && self.omega > 0.0) {
            return Err(InvalidSignal("omega must be finite and > 0"));
        }
        match &self.shape {
            Shape::Harmonics { terms } => {
                for h in terms {
                    if !(h.amplitude.is_finite() && h.multiple.is_finite() && h.phase.is_finite()) {
                        return Err(InvalidSignal("harmonic amplitude, multiple and phase must be finite"));
                    }
                    if h.multiple < 0.0 {
                        return Err(InvalidSignal("harmonic multiples must be >= 0"));
                    }
                }
            }
            Shape::Triangle { amplitude, phase } | Shape::Square { amplitude, phase } => {
                if !(amplitude.is_finite() && phase.is_finite()) {
                    return Err(InvalidSignal("amplitude and phase must be finite"));
                }
            }
        }
        Ok(())
    }

    /// The signal at t.
    pub fn value(&self, t: f64) -> f64 {
        self.eval(t).0
    }

    /// (value, first derivative, second derivative) at t. For the triangle wave the second
    /// derivative is zero between kinks (its impulses are handled at [`InputSignal::kinks`]).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let w = self.omega;
        match &self.shape {
            Shape::Harmonics { terms } => {
                let (mut v, mut d, mut dd) = (self.offset, 0.0, 0.0);
                for h in terms {
                    let k = h.multiple * w;
                    let (s, c) = (k * t + h.phase).sin_cos();
                    v += h.amplitude * s;
                    d += h.amplitude * k * c;
                    dd -= h.amplitude * k * k * s;
                }
                (v, d, dd)
            }
            Shape::Triangle { amplitude, phase } => {
                let arg = w * t + phase;
                let tri = arg.sin().asin() / FRAC_PI_2;
                let slope = if arg.cos() >= 0.0 { 1.0 } else { -1.0 };
                (self.offset + amplitude * tri, amplitude * slope * w / FRAC_PI_2, 0.0)
            }
            Shape::Square { .. } => (self.value_within(t, t), 0.0, 0.0),
        }
    }

    /// The value at t as seen from inside the piece between jumps that contains `inside`: at a
    /// jump the square wave takes the value of the side being integrated (every other signal is
    /// continuous, and this is [`InputSignal::value`]).
    pub fn value_within(&self, t: f64, inside: f64) -> f64 {
        match &self.shape {
            Shape::Square { amplitude, phase } => {
                let s = (self.omega * inside + phase).sin();
                self.offset
                    + if s > 0.0 {
                        *amplitude
                    } else if s < 0.0 {
                        -amplitude
                    } else {
                        0.0
                    }
            }
            _ => self.eval(t).0,
        }
    }

    /// The rate just after t (right limit), which differs from [`InputSignal::eval`] at kinks.
    pub fn rate_after(&self, t: f64) -> f64 {
        match &self.shape {
            Shape::Triangle { amplitude, phase } => {
                let arg = self.omega * t + phase;
                // Half-period index just after the kink decides the slope's sign.
                let k = ((arg - FRAC_PI_2) / PI + 1e-9).floor();
                let slope = if (k as i64).rem_euclid(2) == 0 { -1.0 } else { 1.0 };
                amplitude * slope * self.omega / FRAC_PI_2
            }
            Shape::Harmonics { .. } => self.eval(t).1,
            Shape::Square { .. } => 0.0,
        }
    }

    /// Times in the open interval (t0, t1) where the rate jumps (triangle corners) or the value
    /// jumps (square-wave steps).
    pub fn kinks(&self, t0: f64, t1: f64) -> Vec<f64> {
        match &self.shape {
            Shape::Harmonics { .. } => vec![],
            Shape::Square { amplitude, phase } | Shape::Triangle { amplitude, phase } => {
                if *amplitude == 0.0 {
                    return vec![];
                }
                // Jumps at ω t + ψ = kπ, corners at ω t + ψ = π/2 + kπ.
                let base = if matches!(self.shape, Shape::Square { .. }) { 0.0 } else { FRAC_PI_2 };
                let mut k = ((self.omega * t0 + phase - base) / PI).floor() as i64;
                let mut out = vec![];
                loop {
                    let t = (base + k as f64 * PI - phase) / self.omega;
                    if t >= t1 {
                        break;
                    }
                    if t > t0 {
                        out.push(t);
                    }
                    k += 1;
                }
                out
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_wave_jumps_at_the_sines_zeros_and_each_side_keeps_its_value() {
        let tau = InputSignal::square(0.25, 2.0, 1.0, 0.0);
        let jumps = tau.kinks(0.0, 7.0);
        assert_eq!(jumps.len(), 2);
        assert!((jumps[0] - PI).abs() < 1e-15 && (jumps[1] - 2.0 * PI).abs() < 1e-15);
        // At the jump t = π: the value of the piece being integrated.
        assert_eq!(tau.value_within(PI, 0.5 * PI), 2.25);
        assert_eq!(tau.value_within(PI, 1.5 * PI), -1.75);
        assert_eq!(tau.eval(1.0), (2.25, 0.0, 0.0));
        assert_eq!(tau.eval(4.0).0, -1.75);
        // A phase shifts the jumps: ω t + ψ = kπ.
        let shifted = InputSignal::square(0.0, 1.0, 2.0, 1.0);
        let jumps = shifted.kinks(0.0, 4.0);
        assert!(jumps.iter().all(|t| ((2.0 * t + 1.0) / PI - ((2.0 * t + 1.0) / PI).round()).abs() < 1e-12));
        assert_eq!(jumps.len(), 2);
        assert!(InputSignal::square(0.0, 0.0, 1.0, 0.0).kinks(0.0, 10.0).is_empty());
        assert!(InputSignal::square(0.0, f64::NAN, 1.0, 0.0).validate().is_err());
    }
}
