//! A model file as the numeric crate's [`MatrixVehicle`]: its entries, as written, evaluated in
//! floating point at a parameter point, with shape derivatives by forward-mode dual numbers.
//!
//! Nothing of the symbolic reduction is used: only the parser's expression trees, so the
//! simulation of a model is independent of the expansion it checks.

use crate::compiled_entry::{Compiled, Leaf};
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
    /// vx, vy, thetadot, then the shape rates.
    velocities: Vec<String>,
    /// Every entry with its names resolved ([`Compiled`]): mass, constraints, damping, B.
    compiled: CompiledEntries,
}

/// The written entries, resolved; `None` for an entry whose evaluation could fail (it is
/// evaluated from its tree, which names the error).
#[derive(Clone, Debug)]
struct CompiledEntries {
    mass: Vec<Vec<Option<Compiled>>>,
    constraints: Vec<Vec<Option<Compiled>>>,
    damping: Option<Vec<Vec<Option<Compiled>>>>,
    velocity_terms: Option<Vec<Option<Compiled>>>,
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
        let velocities = model.velocity_names();
        // The precedence of the tree's evaluation ([`FileVehicle::entry`]): shapes, velocities,
        // parameters.
        let leaf = |n: &str| -> Leaf {
            if let Some(i) = model.shapes.iter().position(|s| s == n) {
                Leaf::Shape(i)
            } else if let Some(i) = velocities.iter().position(|v| v == n) {
                Leaf::Velocity(i)
            } else {
                Leaf::Value(values.get(n).copied().unwrap_or(f64::NAN))
            }
        };
        let w = &model.written;
        let rows = |rows: &[Vec<Expr>]| -> Vec<Vec<Option<Compiled>>> {
            rows.iter().map(|row| row.iter().map(|e| Compiled::of(e, &leaf)).collect()).collect()
        };
        let compiled = CompiledEntries {
            mass: rows(&w.mass),
            constraints: rows(&w.constraints),
            damping: w.damping.as_deref().map(rows),
            velocity_terms: w.velocity_terms.as_ref().map(|b| b.iter().map(|e| Compiled::of(e, &leaf)).collect()),
        };
        Ok(Self { model: model.clone(), values, velocities, compiled })
    }

    /// Evaluates one entry at s, differentiated along shape `along` (none: slope 0): from its
    /// resolved tree where it has one and the evaluation succeeds, else from the written tree
    /// (the same value, or the error named).
    fn entry(
        &self,
        e: &Expr,
        compiled: Option<&Compiled>,
        s: &[f64],
        v: &[f64],
        along: Option<usize>,
    ) -> Result<Dual, DynamicsError> {
        if let Some(c) = compiled {
            let leaf = |l: Leaf| match l {
                Leaf::Shape(i) => Dual { value: s[i], slope: if along == Some(i) { 1.0 } else { 0.0 } },
                Leaf::Velocity(i) => Dual { value: v.get(i).copied().unwrap_or(f64::NAN), slope: 0.0 },
                Leaf::Value(x) => Dual { value: x, slope: 0.0 },
            };
            let trig = |sine: bool, a: &Dual| {
                let (sn, c) = a.value.sin_cos();
                if sine {
                    Dual { value: sn, slope: c * a.slope }
                } else {
                    Dual { value: c, slope: -sn * a.slope }
                }
            };
            if let Some(d) = c.eval(&leaf, &|x| Dual { value: x, slope: 0.0 }, &trig) {
                if !(d.value.is_finite() && d.slope.is_finite()) {
                    return Err(DynamicsError::Model(format!(
                        "{}: an entry is not finite at shape {s:?}",
                        self.model.name
                    )));
                }
                return Ok(d);
            }
        }
        self.written_entry(e, s, v, along)
    }

    /// [`FileVehicle::entry`] from the written tree.
    fn written_entry(&self, e: &Expr, s: &[f64], v: &[f64], along: Option<usize>) -> Result<Dual, DynamicsError> {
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
    fn matrix(
        &self,
        rows: &[Vec<Expr>],
        compiled: &[Vec<Option<Compiled>>],
        s: &[f64],
    ) -> Result<(DMatrix<f64>, Vec<DMatrix<f64>>), DynamicsError> {
        let (r, c) = (rows.len(), rows.first().map_or(0, Vec::len));
        let mut value = DMatrix::zeros(r, c);
        let mut slopes = vec![DMatrix::zeros(r, c); s.len()];
        for (along, slope) in slopes.iter_mut().enumerate() {
            for (i, row) in rows.iter().enumerate() {
                for (j, e) in row.iter().enumerate() {
                    let d = self.entry(e, compiled[i][j].as_ref(), s, &[], Some(along))?;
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
        let c = &self.compiled;
        let damping = match (&w.damping, &c.damping) {
            (Some(d), Some(cd)) => self.matrix(d, cd, s)?.0,
            _ => DMatrix::zeros(n, n),
        };
        debug_assert_eq!(s.len(), k);
        let (mass, mass_derivatives) = self.matrix(&w.mass, &c.mass, s)?;
        let (constraints, constraint_derivatives) = self.matrix(&w.constraints, &c.constraints, s)?;
        Ok(VehicleMatrices { mass, mass_derivatives, constraints, constraint_derivatives, damping })
    }

    fn velocity_terms(&self, s: &[f64], v: &[f64]) -> Option<Result<DVector<f64>, DynamicsError>> {
        let b = self.model.written.velocity_terms.as_ref()?;
        Some(
            b.iter()
                .enumerate()
                .map(|(i, e)| {
                    let compiled = self.compiled.velocity_terms.as_ref().and_then(|c| c[i].as_ref());
                    self.entry(e, compiled, s, v, None).map(|d| d.value)
                })
                .collect::<Result<Vec<_>, _>>()
                .map(DVector::from_vec),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every entry of every shipped model: its resolved tree gives the written tree's value and
    /// slope to the bit, at shapes and velocities away from any special value.
    #[test]
    fn resolved_entries_are_the_written_ones_to_the_bit() {
        for (name, _) in twistcar_shipped::SHIPPED {
            let model = twistcar_shipped::load(name).unwrap().unwrap();
            let point: HashMap<String, Rational> = model.defaults.clone().into_iter().collect();
            let vehicle = FileVehicle::new(&model, &point).unwrap();
            let k = model.shapes.len();
            let w = &model.written;
            let c = &vehicle.compiled;
            let mut pairs: Vec<(&Expr, Option<&Compiled>)> = Vec::new();
            for (rows, compiled) in [(&w.mass, &c.mass), (&w.constraints, &c.constraints)] {
                for (row, crow) in rows.iter().zip(compiled) {
                    pairs.extend(row.iter().zip(crow.iter().map(Option::as_ref)));
                }
            }
            if let (Some(b), Some(cb)) = (&w.velocity_terms, &c.velocity_terms) {
                pairs.extend(b.iter().zip(cb.iter().map(Option::as_ref)));
            }
            assert!(pairs.iter().all(|(_, c)| c.is_some()), "{name}: an entry was left unresolved");
            for shift in [0.3, 1.1, -2.7] {
                let s: Vec<f64> = (0..k).map(|i| shift + 0.41 * i as f64).collect();
                let v: Vec<f64> = (0..3 + k).map(|i| 0.7 - 0.3 * i as f64).collect();
                for (e, compiled) in &pairs {
                    for along in [None, Some(0)] {
                        let a = vehicle.entry(e, *compiled, &s, &v, along).unwrap();
                        let b = vehicle.written_entry(e, &s, &v, along).unwrap();
                        assert_eq!((a.value.to_bits(), a.slope.to_bits()), (b.value.to_bits(), b.slope.to_bits()));
                    }
                }
            }
        }
    }

    /// A division by zero at a shape: the same error both ways (the resolved tree hands it back).
    #[test]
    fn a_vanishing_denominator_is_named_as_the_written_tree_names_it() {
        let model = twistcar_shipped::load("twistcar").unwrap().unwrap();
        let point: HashMap<String, Rational> = model.defaults.clone().into_iter().collect();
        let vehicle = FileVehicle::new(&model, &point).unwrap();
        let e: Expr = twistcar_algebra::parse_expr("1/(1 - cos(phi))").unwrap();
        let compiled = Compiled::of(&e, &|n| if n == "phi" { Leaf::Shape(0) } else { Leaf::Value(f64::NAN) });
        assert!(compiled.is_some());
        let a = vehicle.entry(&e, compiled.as_ref(), &[0.0], &[], None).unwrap_err().to_string();
        let b = vehicle.written_entry(&e, &[0.0], &[], None).unwrap_err().to_string();
        assert_eq!(a, b);
        assert!(a.contains("division by zero"), "{a}");
    }
}
