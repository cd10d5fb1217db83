//! The dimensional twistcar: constraints (2), mass matrix (3), and the 6×6 system (4).
//!
//! Geometry (from the constraints (2)): the point mass **p** sits l1 ahead of the rear axle and
//! l2 behind the steering joint; the front axle trails the joint by l3 along the steering link,
//! whose direction is θ + φ. So φ = 0 folds the link back under the body (twistcar) and φ = π
//! unfolds it forward (roller racer).

use nalgebra::{Matrix2x4, Matrix6, Vector2, Vector4, Vector6};
use serde::Serialize;
use twistcar_numeric::DynamicsError;

/// Physical parameters: mass m (kg) at **p**, lengths l1, l2, l3 (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Vehicle {
    /// Mass at **p**, > 0.
    pub m: f64,
    /// Distance from the rear axle to **p**, > 0 (l1 = 0 makes the system singular).
    pub l1: f64,
    /// Distance from **p** to the steering joint, ≥ 0.
    pub l2: f64,
    /// Length of the steering link, > 0.
    pub l3: f64,
}

/// Generalized coordinates q = (x, y, θ, φ).
pub type Coords = Vector4<f64>;

/// Accelerations and multipliers from one solve of (4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics {
    /// q̈ = (ẍ, ÿ, θ̈, φ̈).
    pub qddot: Coords,
    /// Steering torque τ (given in torque mode, solved for in angle mode).
    pub tau: f64,
    /// Lagrange multipliers Λ (constraint forces).
    pub lambda: Vector2<f64>,
}

impl Vehicle {
    /// The paper's nominal vehicle: m = 30 kg, l1 = l2 = 0.5 m, l3 = 0.2 m.
    pub const NOMINAL: Vehicle = Vehicle { m: 30.0, l1: 0.5, l2: 0.5, l3: 0.2 };

    /// Checks the parameters, naming the one out of range.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let check = |name: &'static str, value: f64, ok: bool, range: &'static str| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(DynamicsError::Parameter { name, value, range })
            }
        };
        // Beyond 1e6 (and below 1e-6 against the others) double precision cannot keep the 6x6
        // system's rank: its entries mix lengths, their products and 1.
        let scale = |v: f64| v <= 1e6;
        check("m", self.m, self.m > 0.0 && scale(self.m), "0 < m <= 1e6 (kg)")?;
        check(
            "l1",
            self.l1,
            self.l1 >= 1e-6 && scale(self.l1),
            "1e-6 <= l1 <= 1e6 (m); l1 = 0 makes the constraint system singular",
        )?;
        check("l2", self.l2, self.l2 >= 0.0 && scale(self.l2), "0 <= l2 <= 1e6 (m)")?;
        check("l3", self.l3, self.l3 >= 1e-6 && scale(self.l3), "1e-6 <= l3 <= 1e6 (m)")
    }

    /// The nondimensional vehicle of the reduced equations: unit mass and body length l = 1,
    /// so l1 = β, l2 = 1 − β, l3 = α (the one place this conversion is written).
    pub fn nondimensional(alpha: f64, beta: f64) -> Vehicle {
        Vehicle { m: 1.0, l1: beta, l2: 1.0 - beta, l3: alpha }
    }

    /// Body length l = l1 + l2.
    pub fn length(&self) -> f64 {
        self.l1 + self.l2
    }
    /// α = l3 / l.
    pub fn alpha(&self) -> f64 {
        self.l3 / self.length()
    }
    /// β = l1 / l.
    pub fn beta(&self) -> f64 {
        self.l1 / self.length()
    }

    /// W(q) of (2).
    pub fn constraint_matrix(&self, q: &Coords) -> Matrix2x4<f64> {
        let (th, ph) = (q[2], q[3]);
        let (s, c) = th.sin_cos();
        let (sp, cp) = (th + ph).sin_cos();
        Matrix2x4::new(s, -c, self.l1, 0.0, sp, -cp, self.l3 - self.l2 * ph.cos(), self.l3)
    }

    /// Ẇ(q, q̇) q̇.
    pub fn constraint_drift(&self, q: &Coords, qd: &Coords) -> Vector2<f64> {
        let (th, ph) = (q[2], q[3]);
        let (s, c) = th.sin_cos();
        let (sp, cp) = (th + ph).sin_cos();
        let (xd, yd, thd, phd) = (qd[0], qd[1], qd[2], qd[3]);
        Vector2::new(thd * (c * xd + s * yd), (thd + phd) * (cp * xd + sp * yd) + self.l2 * ph.sin() * phd * thd)
    }

    /// |W(q) q̇|, zero on admissible velocities.
    pub fn constraint_residual(&self, q: &Coords, qd: &Coords) -> f64 {
        (self.constraint_matrix(q) * qd).norm()
    }

    /// The 6×6 matrix of (4) and its right-hand side (E τ, −Ẇ q̇).
    fn system(&self, q: &Coords, qd: &Coords, tau: f64) -> (Matrix6<f64>, Vector6<f64>) {
        let w = self.constraint_matrix(q);
        let mut a = Matrix6::zeros();
        a[(0, 0)] = self.m;
        a[(1, 1)] = self.m;
        for i in 0..2 {
            for j in 0..4 {
                a[(j, 4 + i)] = -w[(i, j)];
                a[(4 + i, j)] = w[(i, j)];
            }
        }
        let drift = self.constraint_drift(q, qd);
        let b = Vector6::new(0.0, 0.0, 0.0, tau, -drift[0], -drift[1]);
        (a, b)
    }

    /// Torque given: solves (4) for q̈ and Λ.
    pub fn dynamics_torque(&self, q: &Coords, qd: &Coords, tau: f64) -> Result<Dynamics, DynamicsError> {
        let (a, b) = self.system(q, qd, tau);
        let z = solve6(a, b)?;
        Ok(Dynamics { qddot: Coords::new(z[0], z[1], z[2], z[3]), tau, lambda: Vector2::new(z[4], z[5]) })
    }

    /// Steering angle given: φ̈ is known and τ unknown, so the fourth column of (4) is swapped
    /// with the forcing column (E, 0).
    pub fn dynamics_angle(&self, q: &Coords, qd: &Coords, phi_ddot: f64) -> Result<Dynamics, DynamicsError> {
        let (mut a, mut b) = self.system(q, qd, 0.0);
        swap_steering_column(&mut a, &mut b, phi_ddot);
        let z = solve6(a, b)?;
        Ok(Dynamics { qddot: Coords::new(z[0], z[1], z[2], phi_ddot), tau: z[3], lambda: Vector2::new(z[4], z[5]) })
    }

    /// Velocity just after a jump of φ̇ to `phidot_after` (a corner of a triangle wave): the
    /// impulsive form of (4), M Δq̇ = E τ̂ + Wᵀ Λ̂ with W q̇⁺ = 0. Returns (q̇⁺, τ̂).
    pub fn velocity_jump(
        &self,
        q: &Coords,
        qd_before: &Coords,
        phidot_after: f64,
    ) -> Result<(Coords, f64), DynamicsError> {
        let (mut a, mut b) = self.system(q, qd_before, 0.0);
        // Unknowns Δẋ, Δẏ, Δθ̇, τ̂, Λ̂; constraint rows: W Δq̇ = −W q̇⁻.
        let resid = self.constraint_matrix(q) * qd_before;
        b[4] = -resid[0];
        b[5] = -resid[1];
        swap_steering_column(&mut a, &mut b, phidot_after - qd_before[3]);
        let z = solve6(a, b)?;
        let after = Coords::new(qd_before[0] + z[0], qd_before[1] + z[1], qd_before[2] + z[2], phidot_after);
        Ok((after, z[3]))
    }

    /// Admissible initial velocity from ẋ(0) and φ̇(0): ẏ(0), θ̇(0) solve the constraints (2).
    pub fn consistent_velocity(&self, q: &Coords, xdot: f64, phidot: f64) -> Result<Coords, DynamicsError> {
        let w = self.constraint_matrix(q);
        // Columns of ẏ and θ̇; the rest moves to the right.
        let a = nalgebra::Matrix2::new(w[(0, 1)], w[(0, 2)], w[(1, 1)], w[(1, 2)]);
        let r = -Vector2::new(w[(0, 0)] * xdot + w[(0, 3)] * phidot, w[(1, 0)] * xdot + w[(1, 3)] * phidot);
        let det = a.determinant();
        let scale = a.abs().max().max(1e-300);
        if (q[3].cos() - self.alpha()).abs() <= 1e-12 {
            // The body-frame constraints in (v_y, θ̇) have determinant cos φ − α.
            return Err(DynamicsError::Model(format!(
                "cos(phi(0)) = alpha = l3/(l1 + l2) = {}: the two wheel constraints coincide here and do not \
                 determine the motion (the vehicle is singular at this steering angle; alpha = 1 at phi = 0)",
                self.alpha()
            )));
        }
        if det.abs() <= 1e-12 * scale * scale {
            return Err(DynamicsError::Singular(
                "the constraints do not determine ydot(0), thetadot(0) from xdot(0) at this pose (heading along the \
                 y axis?)",
            ));
        }
        let s = a.try_inverse().ok_or(DynamicsError::Singular("singular initial-velocity system"))? * r;
        Ok(Coords::new(xdot, s[0], s[1], phidot))
    }

    /// Body-frame velocity of **p**: (v_x, v_y) = R(θ)ᵀ (ẋ, ẏ).
    ///
    /// (Equation (1) of the paper prints R(θ) instead of its transpose; only Rᵀ turns the first
    /// row of (2) into the first row of (5).)
    pub fn body_velocity(q: &Coords, qd: &Coords) -> (f64, f64) {
        let (s, c) = q[2].sin_cos();
        (c * qd[0] + s * qd[1], -s * qd[0] + c * qd[1])
    }

    /// Points to draw the vehicle: (rear axle, **p**, steering joint, front axle).
    pub fn outline(&self, q: &Coords) -> [(f64, f64); 4] {
        let (s, c) = q[2].sin_cos();
        let (sp, cp) = (q[2] + q[3]).sin_cos();
        let p = (q[0], q[1]);
        let rear = (p.0 - self.l1 * c, p.1 - self.l1 * s);
        let joint = (p.0 + self.l2 * c, p.1 + self.l2 * s);
        let front = (joint.0 - self.l3 * cp, joint.1 - self.l3 * sp);
        [rear, p, joint, front]
    }
}

/// Moves φ̈'s column to the right-hand side (times the known value) and puts −(E, 0) in its place.
fn swap_steering_column(a: &mut Matrix6<f64>, b: &mut Vector6<f64>, known: f64) {
    for r in 0..6 {
        b[r] -= a[(r, 3)] * known;
        a[(r, 3)] = 0.0;
    }
    a[(3, 3)] = -1.0;
}

/// LU solve with a clear error when the matrix is (numerically) singular.
pub(crate) fn solve6(a: Matrix6<f64>, b: Vector6<f64>) -> Result<Vector6<f64>, DynamicsError> {
    let lu = a.lu();
    let z =
        lu.solve(&b).ok_or(DynamicsError::Singular("the 6x6 constraint system is singular (is l1 > 0 and l3 > 0?)"))?;
    if z.iter().all(|v| v.is_finite()) {
        Ok(z)
    } else {
        Err(DynamicsError::Singular("the 6x6 constraint system is singular (non-finite solution)"))
    }
}
