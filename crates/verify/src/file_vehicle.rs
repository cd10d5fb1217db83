//! A model file as the numeric crate's [`MatrixVehicle`]: its entries, as written, evaluated in
//! floating point at a parameter point, with shape derivatives by forward-mode dual numbers.
//!
//! Nothing of the symbolic reduction is used: only the parser's expression trees, so the
//! simulation of a model is independent of the expansion it checks.

use nalgebra::{DMatrix, DVector};
use std::collections::HashMap;
use twistcar_algebra::{CallError, Expr, Field, Rational, Ring, ToF64};
use twistcar_model::ModelFile;
use twistcar_numeric::DynamicsError;
use twistcar_numeric::{MatrixVehicle, VehicleMatrices};

/// A value and its derivative along one direction (a shape).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Dual {
    value: f64,
    slope: f64,
}

impl Ring for Dual {
    fn zero() -> Self {
        Dual { value: 0.0, slope: 0.0 }
    }
    fn one() -> Self {
        Dual { value: 1.0, slope: 0.0 }
    }
    fn is_zero(&self) -> bool {
        self.value == 0.0 && self.slope == 0.0
    }
    fn from_rational(q: &Rational) -> Self {
        Dual { value: q.to_f64(), slope: 0.0 }
    }
    fn add(&self, o: &Self) -> Self {
        Dual { value: self.value + o.value, slope: self.slope + o.slope }
    }
    fn sub(&self, o: &Self) -> Self {
        Dual { value: self.value - o.value, slope: self.slope - o.slope }
    }
    fn mul(&self, o: &Self) -> Self {
        Dual { value: self.value * o.value, slope: self.slope * o.value + self.value * o.slope }
    }
    fn neg(&self) -> Self {
        Dual { value: -self.value, slope: -self.slope }
    }
}

impl Field for Dual {
    fn inv(&self) -> Option<Self> {
        (self.value != 0.0).then(|| Dual { value: 1.0 / self.value, slope: -self.slope / (self.value * self.value) })
    }
}

/// A loaded model at a numerical parameter point.
#[derive(Clone, Debug)]
pub struct FileVehicle {
    model: ModelFile,
    values: HashMap<String, f64>,
    /// vx, vy, thetadot, then the shape rates (looked up on every evaluation, so kept).
    velocities: Vec<String>,
}

impl FileVehicle {
    /// The model at `point` (every declared parameter needs a value; others are ignored).
    pub fn new(model: &ModelFile, point: &HashMap<String, Rational>) -> Result<Self, crate::VerifyError> {
        let mut values = HashMap::new();
        for p in &model.parameters {
            let q = point
                .get(p)
                .ok_or_else(|| crate::VerifyError::Model(format!("{}: no value for parameter '{p}'", model.name)))?;
            values.insert(p.clone(), q.to_f64());
        }
        Ok(Self { model: model.clone(), values, velocities: model.velocity_names() })
    }

    /// Evaluates one entry at s, differentiated along shape `along` (none: slope 0).
    fn entry(&self, e: &Expr, s: &[f64], v: &[f64], along: Option<usize>) -> Result<Dual, DynamicsError> {
        let velocities = &self.velocities;
        let name = |n: &str| -> Dual {
            if let Some(i) = self.model.shapes.iter().position(|s_name| s_name == n) {
                return Dual { value: s[i], slope: if along == Some(i) { 1.0 } else { 0.0 } };
            }
            if let Some(i) = velocities.iter().position(|v_name| v_name == n) {
                return Dual { value: v.get(i).copied().unwrap_or(f64::NAN), slope: 0.0 };
            }
            Dual { value: self.values.get(n).copied().unwrap_or(f64::NAN), slope: 0.0 }
        };
        let call = |f: &str, a: &Dual| -> Result<Dual, CallError> {
            let (sn, c) = a.value.sin_cos();
            match f {
                "cos" => Ok(Dual { value: c, slope: -sn * a.slope }),
                "sin" => Ok(Dual { value: sn, slope: c * a.slope }),
                _ => Err(CallError::UnknownFunction),
            }
        };
        let d = e
            .eval(&name, &call)
            .map_err(|err| DynamicsError::Model(format!("{}: {err} at shape {s:?}", self.model.name)))?;
        if !(d.value.is_finite() && d.slope.is_finite()) {
            return Err(DynamicsError::Model(format!("{}: an entry is not finite at shape {s:?}", self.model.name)));
        }
        Ok(d)
    }

    /// The matrix at s and its derivative along each shape: one dual pass per shape, the first
    /// also giving the values.
    fn matrix(&self, rows: &[Vec<Expr>], s: &[f64]) -> Result<(DMatrix<f64>, Vec<DMatrix<f64>>), DynamicsError> {
        let (r, c) = (rows.len(), rows.first().map_or(0, Vec::len));
        let mut value = DMatrix::zeros(r, c);
        let mut slopes = vec![DMatrix::zeros(r, c); s.len()];
        for (along, slope) in slopes.iter_mut().enumerate() {
            for (i, row) in rows.iter().enumerate() {
                for (j, e) in row.iter().enumerate() {
                    let d = self.entry(e, s, &[], Some(along))?;
                    if along == 0 {
                        value[(i, j)] = d.value;
                    }
                    slope[(i, j)] = d.slope;
                }
            }
        }
        Ok((value, slopes))
    }
}

impl MatrixVehicle for FileVehicle {
    fn shape_count(&self) -> usize {
        self.model.shapes.len()
    }

    fn shape_name(&self, i: usize) -> String {
        self.model.shapes[i].clone()
    }

    fn matrices(&self, s: &[f64]) -> Result<VehicleMatrices, DynamicsError> {
        let w = &self.model.written;
        let k = self.shape_count();
        let n = 3 + k;
        let damping = match &w.damping {
            Some(d) => self.matrix(d, s)?.0,
            None => DMatrix::zeros(n, n),
        };
        debug_assert_eq!(s.len(), k);
        let (mass, mass_derivatives) = self.matrix(&w.mass, s)?;
        let (constraints, constraint_derivatives) = self.matrix(&w.constraints, s)?;
        Ok(VehicleMatrices { mass, mass_derivatives, constraints, constraint_derivatives, damping })
    }

    fn velocity_terms(&self, s: &[f64], v: &[f64]) -> Option<Result<DVector<f64>, DynamicsError>> {
        let b = self.model.written.velocity_terms.as_ref()?;
        Some(
            b.iter()
                .map(|e| self.entry(e, s, v, None).map(|d| d.value))
                .collect::<Result<Vec<_>, _>>()
                .map(DVector::from_vec),
        )
    }
}
