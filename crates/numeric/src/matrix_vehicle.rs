//! Any vehicle in body-frame form, given by its matrices at a shape: M(s), W(s), D(s) and their
//! shape derivatives — what a model file describes — and its accelerations from the constrained
//! equations M v̇ + B(s, v) + D v = E τ + Wᵀ λ, W v = 0, solved with nalgebra at every call.
//!
//! The velocity v = (v_x, v_y, θ̇, ṡ_1, …, ṡ_k) has n = 3 + k components; E = [0; I_k]. B comes
//! from the kinetic energy ½ vᵀ M v by the Euler–Poincaré equations on SE(2), evaluated here in
//! floating point from M and ∂M/∂s (or is given by the vehicle as written in its model).

use crate::dynamics_error::DynamicsError;
use nalgebra::{DMatrix, DVector};

/// M, W, D and the shape derivatives of M and W at one shape s.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleMatrices {
    /// M(s), n × n, symmetric.
    pub mass: DMatrix<f64>,
    /// ∂M/∂s_i for each shape i.
    pub mass_derivatives: Vec<DMatrix<f64>>,
    /// W(s), m × n.
    pub constraints: DMatrix<f64>,
    /// ∂W/∂s_i for each shape i.
    pub constraint_derivatives: Vec<DMatrix<f64>>,
    /// D(s), n × n.
    pub damping: DMatrix<f64>,
}

impl VehicleMatrices {
    /// The same constraints with each row of W (and of its shape derivatives) scaled by the
    /// power of two that brings the row's largest entry at this shape near 1: W v = 0 is
    /// unchanged, but rank decisions, the solve and the residual no longer depend on how a row
    /// was scaled (a row written as 10⁻¹² × (0, 1, 0, 0) is as good a constraint as (0, 1, 0, 0)).
    /// Powers of two scale exactly; rows whose largest entry lies within 2^±8 of 1 and zero rows
    /// are left as written (rescaling them would change only the rounding of every result).
    pub fn equilibrated(mut self) -> Self {
        for r in 0..self.constraints.nrows() {
            let Some(scale) = row_scale(self.constraints.row(r).amax()) else { continue };
            self.constraints.row_mut(r).scale_mut(scale);
            for d in &mut self.constraint_derivatives {
                d.row_mut(r).scale_mut(scale);
            }
        }
        self
    }
}

/// The power of two a constraint row with largest entry `largest` is multiplied by, if any.
fn row_scale(largest: f64) -> Option<f64> {
    let exponent = largest.log2().round();
    (largest > 0.0 && largest.is_finite() && exponent.abs() > 8.0).then(|| (-exponent).exp2())
}

/// A vehicle the simulator is handed as matrices (as an ODE solver is handed a right-hand side).
pub trait MatrixVehicle {
    /// Number of shape variables k (the velocity has n = 3 + k components).
    fn shape_count(&self) -> usize;
    /// Name of shape i (for output columns).
    fn shape_name(&self, i: usize) -> String;
    /// The matrices at shape s (length k).
    fn matrices(&self, s: &[f64]) -> Result<VehicleMatrices, DynamicsError>;
    /// B(s, v) where the vehicle gives it explicitly; `None` derives it from M.
    fn velocity_terms(&self, _s: &[f64], _v: &[f64]) -> Option<Result<DVector<f64>, DynamicsError>> {
        None
    }
}

/// What is prescribed on the shapes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShapeForcing<'a> {
    /// Shape accelerations s̈ (angle input); the torques are solved for.
    Accelerations(&'a [f64]),
    /// Shape torques τ (torque input).
    Torques(&'a [f64]),
    /// Per shape, its torque or its acceleration (some shapes driven by torques, the others'
    /// motion prescribed, e.g. held).
    Mixed(&'a [ShapeValue]),
}

/// What is prescribed on one shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShapeValue {
    /// Its torque τ_l; its acceleration is solved for.
    Torque(f64),
    /// Its acceleration s̈_l; the torque it needs is solved for.
    Acceleration(f64),
}

impl ShapeForcing<'_> {
    /// Shape l's prescribed value.
    fn value(&self, l: usize) -> ShapeValue {
        match self {
            Self::Accelerations(a) => ShapeValue::Acceleration(a[l]),
            Self::Torques(t) => ShapeValue::Torque(t[l]),
            Self::Mixed(v) => v[l],
        }
    }
}

/// The constrained accelerations at one state.
#[derive(Clone, Debug, PartialEq)]
pub struct Accelerations {
    /// v̇ (n components).
    pub vdot: DVector<f64>,
    /// τ (given, or what the prescribed shape motion needs).
    pub torques: DVector<f64>,
}

/// B(s, v) from M by Euler–Poincaré: with p = M v and ω = θ̇,
/// B = Ṁ v + (−ω p_y, ω p_x, p_y v_x − p_x v_y, −½ vᵀ ∂M/∂s_i v …), Ṁ = Σ ∂M/∂s_i ṡ_i.
pub fn derived_velocity_terms(m: &VehicleMatrices, v: &DVector<f64>) -> DVector<f64> {
    let n = v.len();
    let mut mdot = DMatrix::zeros(n, n);
    for (i, dm) in m.mass_derivatives.iter().enumerate() {
        mdot += dm * v[3 + i];
    }
    let p = &m.mass * v;
    let mut b = mdot * v;
    let omega = v[2];
    b[0] -= omega * p[1];
    b[1] += omega * p[0];
    b[2] += p[1] * v[0] - p[0] * v[1];
    for (i, dm) in m.mass_derivatives.iter().enumerate() {
        b[3 + i] -= 0.5 * v.dot(&(dm * v));
    }
    b
}

/// Ẇ v with Ẇ = Σ ∂W/∂s_i ṡ_i.
pub fn constraint_drift(m: &VehicleMatrices, v: &DVector<f64>) -> DVector<f64> {
    let mut d = DVector::zeros(m.constraints.nrows());
    for (i, dw) in m.constraint_derivatives.iter().enumerate() {
        d += dw * v * v[3 + i];
    }
    d
}

/// Solves the constrained equations for v̇ (and, with prescribed shape accelerations, τ).
///
/// Unknowns: v̇ (or only its body part, when s̈ is given), λ (m) and τ (k, when s̈ is given).
/// Rows: the n dynamic equations and the m differentiated constraints W v̇ + Ẇ v = 0.
pub fn accelerations(
    vehicle: &dyn MatrixVehicle,
    s: &[f64],
    v: &DVector<f64>,
    forcing: ShapeForcing<'_>,
) -> Result<Accelerations, DynamicsError> {
    let k = vehicle.shape_count();
    let n = 3 + k;
    let m = vehicle.matrices(s)?.equilibrated();
    let rows = m.constraints.nrows();
    let b = match vehicle.velocity_terms(s, v.as_slice()) {
        Some(b) => b?,
        None => derived_velocity_terms(&m, v),
    };
    let drift = constraint_drift(&m, v);
    let size = n + rows;
    let mut a = DMatrix::zeros(size, size);
    let mut rhs = DVector::zeros(size);
    // Columns: 0..3 body accelerations, 3..3+k shape accelerations or torques, then λ.
    for i in 0..n {
        rhs[i] = -b[i] - (m.damping.row(i) * v)[0];
        for j in 0..3 {
            a[(i, j)] = m.mass[(i, j)];
        }
        for r in 0..rows {
            a[(i, n + r)] = -m.constraints[(r, i)];
        }
    }
    for r in 0..rows {
        rhs[n + r] = -drift[r];
        for j in 0..3 {
            a[(n + r, j)] = m.constraints[(r, j)];
        }
    }
    for l in 0..k {
        match forcing.value(l) {
            ShapeValue::Torque(tau) => {
                rhs[3 + l] += tau;
                for i in 0..n {
                    a[(i, 3 + l)] = m.mass[(i, 3 + l)];
                }
                for r in 0..rows {
                    a[(n + r, 3 + l)] = m.constraints[(r, 3 + l)];
                }
            }
            ShapeValue::Acceleration(sdd) => {
                for i in 0..n {
                    rhs[i] -= m.mass[(i, 3 + l)] * sdd;
                }
                for r in 0..rows {
                    rhs[n + r] -= m.constraints[(r, 3 + l)] * sdd;
                }
                a[(3 + l, 3 + l)] = -1.0;
            }
        }
    }
    let z = a.lu().solve(&rhs).ok_or_else(|| DynamicsError::Undetermined { shape: s.to_vec() })?;
    if z.iter().any(|x| !x.is_finite()) {
        return Err(DynamicsError::NotFinite { shape: s.to_vec() });
    }
    let mut vdot = DVector::zeros(n);
    let mut torques = DVector::zeros(k);
    vdot.rows_mut(0, 3).copy_from(&z.rows(0, 3));
    for l in 0..k {
        match forcing.value(l) {
            ShapeValue::Torque(tau) => {
                vdot[3 + l] = z[3 + l];
                torques[l] = tau;
            }
            ShapeValue::Acceleration(sdd) => {
                vdot[3 + l] = sdd;
                torques[l] = z[3 + l];
            }
        }
    }
    Ok(Accelerations { vdot, torques })
}

/// |W(s) v|, the drift off the constraints, with each row of W scaled to largest entry 1
/// ([`VehicleMatrices::equilibrated`]).
pub fn constraint_residual(m: &VehicleMatrices, v: &DVector<f64>) -> f64 {
    let mut worst = 0.0f64;
    for r in 0..m.constraints.nrows() {
        let row = m.constraints.row(r);
        worst = worst.max((row * v)[0].abs() * row_scale(row.amax()).unwrap_or(1.0));
    }
    worst
}

/// Velocities that satisfy W(s) v = 0 with `given` components fixed (index, value): the other
/// components are solved for in order, and those the constraints leave free are 0.
pub fn consistent_velocity(m: &VehicleMatrices, given: &[(usize, f64)]) -> Result<DVector<f64>, DynamicsError> {
    let m = m.clone().equilibrated();
    let w = &m.constraints;
    let n = w.ncols();
    let mut v = DVector::zeros(n);
    for &(i, x) in given {
        v[i] = x;
    }
    let rhs = -(w * &v);
    // Greedy choice of the solved-for components: each that raises the rank, in order.
    let free: Vec<usize> = (0..n).filter(|i| !given.iter().any(|(g, _)| g == i)).collect();
    let mut chosen: Vec<usize> = Vec::new();
    for &j in &free {
        let mut trial = chosen.clone();
        trial.push(j);
        if w.select_columns(&trial).rank(1e-10) == trial.len() {
            chosen = trial;
        }
    }
    // Nothing to solve for (no constraints, or none the free components can meet): the check
    // below decides (nalgebra's SVD refuses an empty matrix).
    if !chosen.is_empty() {
        let sub = w.select_columns(&chosen);
        let z = sub.svd(true, true).solve(&rhs, 1e-12).map_err(DynamicsError::Singular)?;
        for (c, &j) in chosen.iter().enumerate() {
            v[j] = z[c];
        }
    }
    let scale = 1.0 + given.iter().map(|(_, x)| x.abs()).fold(0.0, f64::max);
    if (w * &v).amax() > 1e-10 * scale {
        return Err(DynamicsError::Inconsistent { rank: chosen.len(), constraints: w.nrows() });
    }
    Ok(v)
}
