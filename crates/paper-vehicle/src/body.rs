//! The nondimensional body-frame model (5)–(7) and its reduction (8)–(11), evaluated numerically.
//!
//! Lengths are scaled by l = l1 + l2, mass by m, time by 1/ω; α = l3/l, β = l1/l. The body
//! velocity is v_b = (v_x, v_y, θ̇, φ̇). Nothing here is symbolic: the reduced right-hand sides
//! come from solving (7) with nalgebra and projecting onto the permissible directions w_v, w_u.

use crate::vehicle::{solve6, Vehicle};
use nalgebra::{Matrix2x4, Matrix6, Vector2, Vector4, Vector6};
use twistcar_numeric::DynamicsError;

/// The twistcar in body-frame, nondimensional form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyModel {
    /// α = l3 / l.
    pub alpha: f64,
    /// β = l1 / l.
    pub beta: f64,
}

/// Body velocity (v_x, v_y, θ̇, φ̇).
pub type BodyVelocity = Vector4<f64>;

/// Time derivatives of the reduced state (v, u, φ) and the torque, from (9)–(11).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReducedRates {
    /// v̇.
    pub vdot: f64,
    /// u̇.
    pub udot: f64,
    /// φ̇.
    pub phidot: f64,
    /// τ (given in torque mode, solved for in angle mode).
    pub tau: f64,
}

impl BodyModel {
    /// The nondimensional model of a dimensional vehicle.
    pub fn of(vehicle: &Vehicle) -> Self {
        Self { alpha: vehicle.alpha(), beta: vehicle.beta() }
    }

    /// W_b(φ) of (5).
    pub fn constraint_matrix(&self, phi: f64) -> Matrix2x4<f64> {
        let (s, c) = phi.sin_cos();
        let (a, b) = (self.alpha, self.beta);
        Matrix2x4::new(0.0, -1.0, b, 0.0, s, -c, a - (1.0 - b) * c, a)
    }

    /// Ẇ_b v_b (W_b depends on φ only).
    pub fn constraint_drift(&self, phi: f64, vb: &BodyVelocity) -> Vector2<f64> {
        let (s, c) = phi.sin_cos();
        Vector2::new(0.0, vb[3] * (c * vb[0] + s * vb[1] + (1.0 - self.beta) * s * vb[2]))
    }

    /// The 6×6 matrix of (7) with M_b = diag(1, 1, 0, 0).
    pub fn system_matrix(&self, phi: f64) -> Matrix6<f64> {
        let w = self.constraint_matrix(phi);
        let mut a = Matrix6::zeros();
        a[(0, 0)] = 1.0;
        a[(1, 1)] = 1.0;
        for i in 0..2 {
            for j in 0..4 {
                a[(j, 4 + i)] = w[(i, j)];
                a[(4 + i, j)] = w[(i, j)];
            }
        }
        a
    }

    fn rhs(&self, phi: f64, vb: &BodyVelocity, tau: f64) -> Vector6<f64> {
        // (E, 0) τ − (B_b, Ẇ_b v_b), B_b = (−θ̇ v_y, θ̇ v_x, 0, 0).
        let d = self.constraint_drift(phi, vb);
        Vector6::new(vb[2] * vb[1], -vb[2] * vb[0], 0.0, tau, -d[0], -d[1])
    }

    /// Torque given: v̇_b from (7).
    pub fn body_rates_torque(&self, phi: f64, vb: &BodyVelocity, tau: f64) -> Result<BodyVelocity, DynamicsError> {
        let z = solve6(self.system_matrix(phi), self.rhs(phi, vb, tau))?;
        Ok(BodyVelocity::new(z[0], z[1], z[2], z[3]))
    }

    /// Angle given: (7) with the fourth column swapped for (E, 0); returns (v̇_b, τ).
    pub fn body_rates_angle(
        &self,
        phi: f64,
        vb: &BodyVelocity,
        phi_ddot: f64,
    ) -> Result<(BodyVelocity, f64), DynamicsError> {
        let mut a = self.system_matrix(phi);
        let mut b = self.rhs(phi, vb, 0.0);
        for r in 0..6 {
            b[r] -= a[(r, 3)] * phi_ddot;
            a[(r, 3)] = 0.0;
        }
        a[(3, 3)] = -1.0;
        let z = solve6(a, b)?;
        Ok((BodyVelocity::new(z[0], z[1], z[2], phi_ddot), z[3]))
    }

    /// The permissible directions w_v(φ), w_u(φ) of (8) and their φ-derivatives.
    pub fn permissible(&self, phi: f64) -> [BodyVelocity; 4] {
        let (s, c) = phi.sin_cos();
        let (a, b) = (self.alpha, self.beta);
        let b2 = 1.0 + b * b;
        let wv = BodyVelocity::new(c - a, b * s, s, 0.0);
        let dwv = BodyVelocity::new(-s, b * c, c, 0.0);
        let wu = BodyVelocity::new(a * b2 * s, a * b * (a - c), a * (a - c), -(a - c).powi(2) - b2 * s * s);
        let dwu = BodyVelocity::new(a * b2 * c, a * b * s, a * s, -2.0 * (a - c) * s - 2.0 * b2 * s * c);
        [wv, dwv, wu, dwu]
    }

    /// v_b = w_v v + w_u u.
    pub fn body_velocity(&self, v: f64, u: f64, phi: f64) -> BodyVelocity {
        let [wv, _, wu, _] = self.permissible(phi);
        wv * v + wu * u
    }

    /// (v, u) of an admissible body velocity (w_v ⟂ w_u, so plain projections).
    pub fn reduced_coordinates(&self, phi: f64, vb: &BodyVelocity) -> (f64, f64) {
        let [wv, _, wu, _] = self.permissible(phi);
        (wv.dot(vb) / wv.norm_squared(), wu.dot(vb) / wu.norm_squared())
    }

    /// Projects v̇_b onto (v̇, u̇): v̇_b − φ̇ (w_v' v + w_u' u) = w_v v̇ + w_u u̇.
    fn project(&self, v: f64, u: f64, phi: f64, vb_dot: &BodyVelocity) -> (f64, f64) {
        let [wv, dwv, wu, dwu] = self.permissible(phi);
        let phidot = wu[3] * u;
        let r = vb_dot - (dwv * v + dwu * u) * phidot;
        (wv.dot(&r) / wv.norm_squared(), wu.dot(&r) / wu.norm_squared())
    }

    /// Reduced equations (9)–(11) with torque given.
    pub fn reduced_torque(&self, v: f64, u: f64, phi: f64, tau: f64) -> Result<ReducedRates, DynamicsError> {
        let vb = self.body_velocity(v, u, phi);
        let vb_dot = self.body_rates_torque(phi, &vb, tau)?;
        let (vdot, udot) = self.project(v, u, phi, &vb_dot);
        Ok(ReducedRates { vdot, udot, phidot: vb[3], tau })
    }

    /// Reduced equations with the angle given: u = φ̇ / h_u(φ) from (11), τ from (10), v̇ from (12).
    pub fn reduced_angle(
        &self,
        v: f64,
        phi: f64,
        phidot: f64,
        phi_ddot: f64,
    ) -> Result<(f64, ReducedRates), DynamicsError> {
        let hu = self.permissible(phi)[2][3];
        if hu == 0.0 {
            return Err(DynamicsError::Singular("h_u(phi) vanishes: phi cannot be prescribed here"));
        }
        let u = phidot / hu;
        let vb = self.body_velocity(v, u, phi);
        let (vb_dot, tau) = self.body_rates_angle(phi, &vb, phi_ddot)?;
        let (vdot, udot) = self.project(v, u, phi, &vb_dot);
        Ok((u, ReducedRates { vdot, udot, phidot, tau }))
    }
}
