//! The mechanics: the body-frame model agrees with the dimensional one, the reduction is
//! consistent, constraints hold, and the motion has the symmetries it must have.

use std::f64::consts::PI;
use twistcar_numeric::*;
use twistcar_paper_vehicle::*;

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / (1.0 + b.abs())
}

#[test]
fn determinant_of_the_body_system_is_alpha_squared_beta_squared() {
    let mut r = Rng(7);
    for _ in 0..50 {
        let b = BodyModel { alpha: r.range(0.05, 0.95), beta: r.range(0.05, 0.95) };
        let phi = r.range(-PI, PI);
        let det = b.system_matrix(phi).determinant();
        assert!(rel(det, (b.alpha * b.beta).powi(2)) < 1e-12, "det {det} at {b:?}, phi {phi}");
    }
}

#[test]
fn permissible_directions_span_the_null_space_and_are_orthogonal() {
    let mut r = Rng(11);
    for _ in 0..50 {
        let b = BodyModel { alpha: r.range(0.05, 0.95), beta: r.range(0.05, 0.95) };
        let phi = r.range(-PI, PI);
        let w = b.constraint_matrix(phi);
        let [wv, _, wu, _] = b.permissible(phi);
        assert!((w * wv).norm() < 1e-13 && (w * wu).norm() < 1e-13);
        assert!(wv.dot(&wu).abs() < 1e-13);
        // Rank 2: the two are independent wherever phi is not at a degenerate point.
        assert!(wv.norm() * wu.norm() > 1e-6);
    }
}

/// A random admissible dimensional state of `veh`.
fn random_state(r: &mut Rng, veh: &Vehicle) -> (Coords, Coords) {
    let q = Coords::new(r.range(-2.0, 2.0), r.range(-2.0, 2.0), r.range(-1.0, 1.0), r.range(-PI, PI));
    let qd = veh.consistent_velocity(&q, r.range(-1.0, 1.0), r.range(-1.0, 1.0)).unwrap();
    (q, qd)
}

#[test]
fn dimensional_and_body_models_agree_after_scaling() {
    let mut r = Rng(3);
    for _ in 0..40 {
        let veh =
            Vehicle { m: r.range(1.0, 50.0), l1: r.range(0.1, 1.0), l2: r.range(0.1, 1.0), l3: r.range(0.05, 0.8) };
        let body = BodyModel::of(&veh);
        let (l, m, omega) = (veh.length(), veh.m, r.range(0.5, 3.0));
        let (q, qd) = random_state(&mut r, &veh);
        let tau = r.range(-2.0, 2.0);
        let d = veh.dynamics_torque(&q, &qd, tau).unwrap();
        let (vx, vy) = Vehicle::body_velocity(&q, &qd);
        // Body-frame accelerations of the dimensional solution: v̇_x = R(θ)ᵀ a + θ̇ v_y, etc.
        let (s, c) = q[2].sin_cos();
        let (ax, ay) = (c * d.qddot[0] + s * d.qddot[1], -s * d.qddot[0] + c * d.qddot[1]);
        let dim = [ax + qd[2] * vy, ay - qd[2] * vx, d.qddot[2], d.qddot[3]];
        let vb = BodyVelocity::new(vx / (l * omega), vy / (l * omega), qd[2] / omega, qd[3] / omega);
        let nd = body.body_rates_torque(q[3], &vb, tau / (m * l * l * omega * omega)).unwrap();
        let scale = [l * omega * omega, l * omega * omega, omega * omega, omega * omega];
        for i in 0..4 {
            assert!(rel(dim[i] / scale[i], nd[i]) < 1e-10, "component {i}: {} vs {}", dim[i] / scale[i], nd[i]);
        }
        // Angle mode: the torque the body model needs is the dimensional torque, scaled.
        let da = veh.dynamics_angle(&q, &qd, d.qddot[3]).unwrap();
        assert!(rel(da.tau, tau) < 1e-10);
        let (_, tau_nd) = body.body_rates_angle(q[3], &vb, d.qddot[3] / (omega * omega)).unwrap();
        assert!(rel(tau_nd, tau / (m * l * l * omega * omega)) < 1e-10);
    }
}

#[test]
fn whole_trajectories_agree_after_scaling_time_length_and_mass() {
    let veh = Vehicle::NOMINAL;
    let omega = 2.0;
    let (l, m) = (veh.length(), veh.m);
    let unit = Vehicle::nondimensional(veh.alpha(), veh.beta());
    for torque in [false, true] {
        let make = |v: Vehicle, w: f64, amp: f64| SimulationSpec {
            vehicle: v,
            actuation: if torque {
                Actuation::Torque { tau: InputSignal::sine(0.0, amp, w, 0.3), phi_initial: 0.1, phidot_initial: 0.0 }
            } else {
                Actuation::Angle { phi: InputSignal::sine(0.0, amp, w, 0.3) }
            },
            initial_pose: [0.0; 3],
            xdot_initial: 0.0,
            t_end: if w == 1.0 { 12.0 } else { 6.0 },
            options: IntegratorOptions::default(),
        };
        let (amp_dim, amp_nd) = if torque { (0.5 * m * l * l * omega * omega, 0.5) } else { (0.6, 0.6) };
        let dim = simulate(&make(veh, omega, amp_dim), &mut |_| {}).unwrap();
        let nd = simulate(&make(unit, 1.0, amp_nd), &mut |_| {}).unwrap();
        for k in 1..=6 {
            let t = k as f64;
            let (a, b) = (dim.sample(t).unwrap(), nd.sample(omega * t).unwrap());
            assert!(rel(a.vx / (l * omega), b.vx) < 1e-8, "torque={torque} t={t}: {} vs {}", a.vx / (l * omega), b.vx);
            assert!(rel(a.theta, b.theta) < 1e-8 && rel(a.phi, b.phi) < 1e-8);
            assert!(rel(a.x / l, b.x) < 1e-8 && rel(a.y / l, b.y) < 1e-8);
            assert!(rel(a.tau / (m * l * l * omega * omega), b.tau) < 1e-8);
        }
    }
}

/// The reduced equations (9)–(11) as an ODE in (v, u, φ, θ), evaluated by the body model.
struct Reduced {
    body: BodyModel,
}
impl OdeSystem for Reduced {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), DynamicsError> {
        let r = self.body.reduced_torque(y[0], y[1], y[2], 0.4 * t.sin())?;
        let vb = self.body.body_velocity(y[0], y[1], y[2]);
        dy.copy_from_slice(&[r.vdot, r.udot, r.phidot, vb[2]]);
        Ok(())
    }
}

#[test]
fn reduced_equations_reproduce_the_full_model() {
    let unit = Vehicle { m: 1.0, l1: 0.5, l2: 0.5, l3: 0.2 };
    let body = BodyModel::of(&unit);
    let spec = SimulationSpec {
        vehicle: unit,
        actuation: Actuation::Torque {
            tau: InputSignal::sine(0.0, 0.4, 1.0, 0.0),
            phi_initial: 0.2,
            phidot_initial: 0.0,
        },
        initial_pose: [0.0; 3],
        xdot_initial: 0.7,
        t_end: 15.0,
        options: IntegratorOptions::default(),
    };
    let full = simulate(&spec, &mut |_| {}).unwrap();
    let s0 = full.sample(0.0).unwrap();
    let vb0 = BodyVelocity::new(s0.vx, s0.vy, s0.thetadot, s0.phidot);
    let (v0, u0) = body.reduced_coordinates(s0.phi, &vb0);
    let red =
        integrate(&mut Reduced { body }, 0.0, &[v0, u0, s0.phi, 0.0], 15.0, &IntegratorOptions::default(), &mut |_| {})
            .unwrap();
    for k in 0..=15 {
        let t = k as f64;
        let s = full.sample(t).unwrap();
        let y = red.eval(t).unwrap();
        let vb = body.body_velocity(y[0], y[1], y[2]);
        assert!((vb[0] - s.vx).abs() < 1e-8 && (y[2] - s.phi).abs() < 1e-8 && (y[3] - s.theta).abs() < 1e-8, "t={t}");
    }
}

#[test]
fn constraints_hold_along_every_kind_of_trajectory() {
    let runs = [
        SimulationSpec::paper_fig2(30.0),
        SimulationSpec {
            actuation: Actuation::Angle { phi: InputSignal::triangle(0.0, 53f64.to_radians(), 1.0, 0.0) },
            ..SimulationSpec::paper_fig2(30.0)
        },
        SimulationSpec {
            actuation: Actuation::Torque {
                tau: InputSignal::sine(0.0, 1.0, 1.0, 0.0),
                phi_initial: PI,
                phidot_initial: 0.0,
            },
            ..SimulationSpec::paper_fig2(30.0)
        },
    ];
    for spec in runs {
        let sim = simulate(&spec, &mut |_| {}).unwrap();
        let worst = sim.summary(3001).max_constraint_residual;
        assert!(worst < 1e-9, "{:?}: residual {worst:e}", spec.actuation);
    }
}

#[test]
fn triangle_corners_are_velocity_jumps_that_respect_the_constraints() {
    let spec = SimulationSpec {
        actuation: Actuation::Angle { phi: InputSignal::triangle(0.0, 53f64.to_radians(), 1.0, 0.0) },
        ..SimulationSpec::paper_fig2(10.0)
    };
    let sim = simulate(&spec, &mut |_| {}).unwrap();
    let corner = PI / 2.0;
    let (before, after) = (sim.sample(corner - 1e-6).unwrap(), sim.sample(corner + 1e-6).unwrap());
    assert!(before.phidot > 0.0 && after.phidot < 0.0, "phidot {} -> {}", before.phidot, after.phidot);
    assert!((before.thetadot - after.thetadot).abs() > 1e-3, "theta-dot must jump with phi-dot");
    assert!(after.constraint_residual < 1e-9);
    assert!((before.theta - after.theta).abs() < 1e-5, "positions are continuous");
}

#[test]
fn motion_is_invariant_under_a_rigid_shift_and_rotation() {
    let base = SimulationSpec::paper_fig2(15.0);
    let psi: f64 = 0.7;
    let (dx, dy) = (3.0, -1.5);
    let s0 = simulate(&base, &mut |_| {}).unwrap();
    let ydot0 = s0.sample(0.0).unwrap().ydot;
    let moved = SimulationSpec { initial_pose: [dx, dy, psi], xdot_initial: -psi.sin() * ydot0, ..base.clone() };
    let s1 = simulate(&moved, &mut |_| {}).unwrap();
    for k in 0..=15 {
        let t = k as f64;
        let (a, b) = (s0.sample(t).unwrap(), s1.sample(t).unwrap());
        let (c, s) = (psi.cos(), psi.sin());
        let (xr, yr) = (dx + c * a.x - s * a.y, dy + s * a.x + c * a.y);
        assert!((xr - b.x).abs() < 1e-8 && (yr - b.y).abs() < 1e-8, "t={t}");
        assert!((a.theta + psi - b.theta).abs() < 1e-8);
        assert!((a.vx - b.vx).abs() < 1e-8 && (a.vy - b.vy).abs() < 1e-8 && (a.tau - b.tau).abs() < 1e-8);
    }
}

#[test]
fn bad_parameters_are_named_errors() {
    let bad = |f: fn(&mut SimulationSpec)| {
        let mut s = SimulationSpec::paper_fig2(1.0);
        f(&mut s);
        match simulate(&s, &mut |_| {}) {
            Err(SimulationError::InvalidParameter(m)) => m,
            Err(SimulationError::Dynamics(e)) => e.to_string(),
            other => panic!("expected an error, got {:?}", other.map(|_| ())),
        }
    };
    assert!(bad(|s| s.vehicle.m = 0.0).starts_with("m = 0"));
    assert!(bad(|s| s.vehicle.l1 = 0.0).contains("singular"));
    assert!(bad(|s| s.vehicle.l3 = -1.0).starts_with("l3"));
    assert!(bad(|s| s.vehicle.l2 = f64::NAN).starts_with("l2"));
    assert!(bad(|s| s.t_end = -1.0).starts_with("t_end"));
    assert!(bad(|s| s.actuation = Actuation::Angle { phi: InputSignal::sine(0.0, f64::INFINITY, 1.0, 0.0) })
        .contains("finite"));
    assert!(bad(|s| s.actuation = Actuation::Angle { phi: InputSignal::sine(0.0, 1.0, 0.0, 0.0) }).contains("omega"));
}
