//! Initial values of a general expansion's free velocities (and, under torque input, the shape's
//! rate) besides v_x, as exact polynomials in ε: v(0) = c_0 + c_1 ε + c_2 ε² + ….
//!
//! c_0 moves the base state (which must stay a relative equilibrium of the locked vehicle: the
//! engine checks it); c_k for k ≥ 1 is the initial value of the order-k solution, which the
//! linear solve of that order takes as its start. A value that is not given is 0, as before.

use crate::reduced_speed::ReducedSpeed;
use twistcar_algebra::{rational, Rational};

/// An initial value given for a velocity the model does not leave free.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InitialValueError {
    /// `name` is not among the `free` velocities (none: only vx is free, and it starts at vx0).
    NotFree {
        /// The name given.
        name: String,
        /// What may be given.
        free: Vec<String>,
    },
}

impl std::fmt::Display for InitialValueError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NotFree { name, free } if free.is_empty() => write!(
                f,
                "initial value of {name}: the model has no free velocity besides vx, whose start is vx0 (the others \
                 follow from the constraints)"
            ),
            Self::NotFree { name, free } => write!(
                f,
                "initial value of {name}: not free here (free: {}; vx(0) is vx0, the others follow from the \
                 constraints)",
                free.join(", ")
            ),
        }
    }
}

impl std::error::Error for InitialValueError {}

/// Initial values by name, each the coefficients of ε⁰, ε¹, … (trailing zeros allowed).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InitialValues {
    entries: Vec<(String, Vec<Rational>)>,
    /// For a model of the paper's form in the general reduction: the steady series' neutral
    /// speed is the paper's reduced speed v, v_k(0) = 0 ([`ReducedSpeed`]).
    reduced_speed: Option<ReducedSpeed>,
}

impl InitialValues {
    /// No value given: every free velocity starts at its base value (vx at vx0, the others at 0).
    pub fn none() -> Self {
        Self::default()
    }

    /// Sets `name`'s initial value to Σ_k `coefficients[k]` ε^k (replacing an earlier one).
    pub fn set(&mut self, name: &str, coefficients: Vec<Rational>) {
        self.entries.retain(|(n, _)| n != name);
        self.entries.push((name.to_string(), coefficients));
    }

    /// The same values, the steady series' neutral speed being the paper's reduced speed.
    pub fn with_reduced_speed(mut self, speed: ReducedSpeed) -> Self {
        self.reduced_speed = Some(speed);
        self
    }

    /// The paper's reduced speed, where the steady series start it at 0.
    pub fn reduced_speed(&self) -> Option<&ReducedSpeed> {
        self.reduced_speed.as_ref()
    }

    /// Whether nothing is given (or everything given is 0).
    pub fn is_empty(&self) -> bool {
        self.entries.iter().all(|(_, c)| c.iter().all(|q| q == &rational(0, 1)))
    }

    /// The coefficient of ε^k in `name`'s initial value (0 if not given).
    pub fn coefficient(&self, name: &str, k: usize) -> Rational {
        self.entries
            .iter()
            .find(|(n, _)| n == name)
            .and_then(|(_, c)| c.get(k).cloned())
            .unwrap_or_else(|| rational(0, 1))
    }

    /// The ε^k parts of the values of `names`, in that order (0 where not given): the start of the
    /// order-k solution.
    pub fn start(&self, names: &[String], k: usize) -> Vec<Rational> {
        names.iter().map(|n| self.coefficient(n, k)).collect()
    }

    /// The names given, in the order given.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|(n, _)| n.as_str())
    }

    /// Refuses a name outside `allowed` (with what may be given instead).
    pub fn check_names(&self, allowed: &[String]) -> Result<(), InitialValueError> {
        match self.names().find(|n| !allowed.iter().any(|a| a == n)) {
            None => Ok(()),
            Some(n) => Err(InitialValueError::NotFree { name: n.to_string(), free: allowed.to_vec() }),
        }
    }

    /// The ε⁰ values given, as text (`thetadot = 1/3`), for the base-motion message.
    pub fn base_text(&self) -> Vec<String> {
        self.names()
            .filter_map(|n| {
                let c = self.coefficient(n, 0);
                (c != rational(0, 1)).then(|| format!("{n} = {c}"))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_default_to_zero_and_names_are_checked() {
        let mut v = InitialValues::none();
        assert!(v.is_empty());
        v.set("thetadot", vec![rational(0, 1), rational(1, 3)]);
        assert!(!v.is_empty());
        assert_eq!(v.coefficient("thetadot", 1), rational(1, 3));
        assert_eq!(v.coefficient("thetadot", 2), rational(0, 1));
        assert_eq!(v.coefficient("vy", 1), rational(0, 1));
        assert!(v.base_text().is_empty());
        v.set("thetadot", vec![rational(2, 1)]);
        assert_eq!(v.base_text(), vec!["thetadot = 2".to_string()]);
        assert!(v.check_names(&["thetadot".into()]).is_ok());
        let e = v.check_names(&["vy".into()]).unwrap_err().to_string();
        assert!(e.contains("not free here") && e.contains("vy"), "{e}");
        let e = v.check_names(&[]).unwrap_err().to_string();
        assert!(e.contains("no free velocity besides vx"), "{e}");
    }
}
