//! The local connection A(s): ξ = (v_x, v_y, θ̇) = −A(s) ṡ, read off the general reduction with
//! every shape moving.

use crate::trig::{canonical, Angle};
use crate::GeometryError;
use std::collections::HashMap;
use twistcar_algebra::{Rational, RationalFunction, Ring};
use twistcar_model::GeneralReduction;

/// The body-velocity components, in the order of a column of A.
const BODY: [&str; 3] = ["vx", "vy", "thetadot"];

/// The local connection of a principally kinematic vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    /// The model's name.
    pub model_name: String,
    /// The shapes, in the model's order.
    pub shapes: Vec<String>,
    /// Each shape's (cos, sin) variable names in the expressions (the reduction's own).
    pub angles: Vec<(String, String)>,
    /// `columns[j]` = A_j: minus the body velocity (x, y, θ components) per unit rate of shape j.
    pub columns: Vec<[RationalFunction; 3]>,
    /// Where this vanishes the constraints do not fix the body velocity (singular configurations).
    pub pivots: RationalFunction,
    /// The expressions' variable names as the model writes them (`cos_s1`, …): internal → own.
    pub display: HashMap<String, String>,
}

impl Connection {
    /// The connection of `reduction`, which must be the general reduction with every shape
    /// moving (`twistcar_model::reduce_general_moving`) of a vehicle without momentum.
    pub fn of(reduction: &GeneralReduction) -> Result<Self, GeometryError> {
        let model = reduction.model_name.clone();
        if !reduction.is_kinematic() {
            return Err(GeometryError::NotKinematic { model, free: reduction.free.clone() });
        }
        let shapes = reduction.shape_variables();
        let angles: Vec<Angle> = shapes.iter().map(|(_, [c, s, _, _])| (c.clone(), s.clone())).collect();
        let rates: Vec<&str> = shapes.iter().map(|(_, n)| n[2].as_str()).collect();
        let accelerations: Vec<&str> = shapes.iter().map(|(_, n)| n[3].as_str()).collect();
        let mut columns = vec![std::array::from_fn(|_| RationalFunction::zero()); shapes.len()];
        for (k, body) in reduction.body.iter().enumerate() {
            let f = body.rf();
            if f.variables().iter().any(|v| accelerations.contains(&v.as_str())) {
                return Err(GeometryError::NotLinearInRates { model });
            }
            // Linear in the rates: f = Σ_j ṡ_j ∂f/∂ṡ_j, with no rate left in the partials.
            let mut rest = f.clone();
            for (j, rate) in rates.iter().enumerate() {
                let partial = canonical(&f.derivative(rate), &angles)?;
                if partial.variables().iter().any(|v| rates.contains(&v.as_str())) {
                    return Err(GeometryError::NotLinearInRates { model });
                }
                rest = rest.sub(&partial.mul(&RationalFunction::var(rate)));
                columns[j][k] = partial.neg();
            }
            if !canonical(&rest, &angles)?.is_zero() {
                return Err(GeometryError::NotLinearInRates { model });
            }
        }
        Ok(Self {
            model_name: model,
            shapes: shapes.iter().map(|(s, _)| s.to_string()).collect(),
            angles,
            columns,
            pivots: canonical(reduction.pivots.rf(), &[])?,
            display: twistcar_model::display_names(reduction),
        })
    }

    /// The connection with some parameters given values (the shapes stay free).
    pub fn at_parameters(&self, point: &HashMap<String, Rational>) -> Result<Self, GeometryError> {
        let at = |r: &RationalFunction| -> Result<RationalFunction, GeometryError> {
            Ok(canonical(&r.partial_eval(point)?, &self.angles)?)
        };
        let columns = self
            .columns
            .iter()
            .map(|c| Ok::<_, GeometryError>([at(&c[0])?, at(&c[1])?, at(&c[2])?]))
            .collect::<Result<_, _>>()?;
        Ok(Self { columns, pivots: at(&self.pivots)?, ..self.clone() })
    }

    /// The parameters the connection still depends on (not the shapes' cosines and sines).
    pub fn parameters(&self) -> Vec<String> {
        let trig: Vec<&str> = self.angles.iter().flat_map(|(c, s)| [c.as_str(), s.as_str()]).collect();
        let mut names: Vec<String> = self
            .columns
            .iter()
            .flatten()
            .chain([&self.pivots])
            .flat_map(|f| f.variables())
            .filter(|v| !trig.contains(&v.as_str()))
            .collect();
        names.sort();
        names.dedup();
        names
    }

    /// `r` in the model's own variable names (`cos_s1`, not the reduction's `cos_phi`).
    pub fn shown(&self, r: &RationalFunction) -> RationalFunction {
        RationalFunction::new(r.numer().rename(&self.display), r.denom().rename(&self.display))
            .unwrap_or_else(|_| r.clone())
    }

    /// The names of the body components a column of A lists.
    pub fn components() -> [&'static str; 3] {
        BODY
    }
}
