//! The generic matrix-vehicle simulator against the dedicated twistcar simulator: the twistcar
//! written as matrices (M = diag(1, 1, 0, 0) and W(φ) of (5)) moves as the 6×6 system (4) does.

use nalgebra::DMatrix;
use twistcar_numeric::{
    simulate_matrix_vehicle, DynamicsError, InputSignal, IntegratorOptions, MatrixRunSpec, MatrixVehicle, ShapeInput,
    VehicleMatrices,
};
use twistcar_paper_vehicle::{simulate_samples, Actuation, SimulationSpec, Vehicle};

struct MatrixTwistcar {
    alpha: f64,
    beta: f64,
}

impl MatrixVehicle for MatrixTwistcar {
    fn shape_count(&self) -> usize {
        1
    }
    fn shape_name(&self, _: usize) -> String {
        "phi".into()
    }
    fn matrices(&self, s: &[f64]) -> Result<VehicleMatrices, DynamicsError> {
        let (sn, c) = s[0].sin_cos();
        let (a, b) = (self.alpha, self.beta);
        Ok(VehicleMatrices {
            mass: DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&[1.0, 1.0, 0.0, 0.0])),
            mass_derivatives: vec![DMatrix::zeros(4, 4)],
            constraints: DMatrix::from_row_slice(2, 4, &[0.0, -1.0, b, 0.0, sn, -c, a - (1.0 - b) * c, a]),
            constraint_derivatives: vec![DMatrix::from_row_slice(
                2,
                4,
                &[0.0, 0.0, 0.0, 0.0, c, sn, (1.0 - b) * sn, 0.0],
            )],
            damping: DMatrix::zeros(4, 4),
        })
    }
}

fn times(t_end: f64) -> Vec<f64> {
    (0..=40).map(|i| t_end * i as f64 / 40.0).collect()
}

#[test]
fn angle_input_matches_the_dedicated_simulator() {
    let (alpha, beta) = (0.2, 0.5);
    let phi = InputSignal::sine(0.0, 0.6, 1.0, 0.0);
    let t_end = 20.0;
    let ts = times(t_end);
    let dedicated = SimulationSpec {
        vehicle: Vehicle::nondimensional(alpha, beta),
        actuation: Actuation::Angle { phi: phi.clone() },
        initial_pose: [0.0; 3],
        xdot_initial: 0.3,
        t_end,
        options: IntegratorOptions::default(),
    };
    let reference = simulate_samples(&dedicated, &[&ts], &mut |_| {}).unwrap().samples.remove(0);
    let spec = MatrixRunSpec {
        input: ShapeInput::Angles(vec![phi]),
        vx_initial: 0.3,
        velocities_initial: vec![],
        t_end,
        options: IntegratorOptions::default(),
    };
    let run = simulate_matrix_vehicle(&MatrixTwistcar { alpha, beta }, &spec, &ts, &mut |_| {}).unwrap();
    let mut worst = 0.0f64;
    for (r, g) in reference.iter().zip(&run.samples) {
        for (a, b) in [
            (r.x, g.pose[0]),
            (r.y, g.pose[1]),
            (r.theta, g.pose[2]),
            (r.vx, g.velocity[0]),
            (r.vy, g.velocity[1]),
            (r.tau, g.torques[0]),
        ] {
            worst = worst.max((a - b).abs());
        }
        assert!(g.constraint_residual < 1e-9, "t = {}: residual {}", g.t, g.constraint_residual);
    }
    assert!(worst < 1e-10, "largest difference {worst:e}");
    assert!(reference.last().unwrap().x > 1.0, "the vehicle moved");
}

#[test]
fn torque_input_matches_the_dedicated_simulator() {
    let (alpha, beta) = (0.3, 0.7);
    let tau = InputSignal::sine(0.0, 0.05, 1.0, 0.0);
    let t_end = 15.0;
    let ts = times(t_end);
    let dedicated = SimulationSpec {
        vehicle: Vehicle::nondimensional(alpha, beta),
        actuation: Actuation::Torque { tau: tau.clone(), phi_initial: 0.0, phidot_initial: 0.0 },
        initial_pose: [0.0; 3],
        xdot_initial: 0.5,
        t_end,
        options: IntegratorOptions::default(),
    };
    let reference = simulate_samples(&dedicated, &[&ts], &mut |_| {}).unwrap().samples.remove(0);
    let spec = MatrixRunSpec {
        input: ShapeInput::Torques { torques: vec![tau], shapes_initial: vec![0.0], rates_initial: vec![0.0] },
        vx_initial: 0.5,
        velocities_initial: vec![],
        t_end,
        options: IntegratorOptions::default(),
    };
    let run = simulate_matrix_vehicle(&MatrixTwistcar { alpha, beta }, &spec, &ts, &mut |_| {}).unwrap();
    let mut worst = 0.0f64;
    for (r, g) in reference.iter().zip(&run.samples) {
        for (a, b) in
            [(r.x, g.pose[0]), (r.y, g.pose[1]), (r.theta, g.pose[2]), (r.phi, g.shapes[0]), (r.phidot, g.velocity[3])]
        {
            worst = worst.max((a - b).abs());
        }
    }
    assert!(worst < 1e-10, "largest difference {worst:e}");
    assert!(reference.last().unwrap().phi.abs() > 1e-3, "the steering moved");
}

#[test]
fn bad_runs_are_errors_not_panics() {
    let v = MatrixTwistcar { alpha: 0.2, beta: 0.5 };
    let good = MatrixRunSpec {
        input: ShapeInput::Angles(vec![InputSignal::sine(0.0, 0.6, 1.0, 0.0)]),
        vx_initial: 0.0,
        velocities_initial: vec![],
        t_end: 1.0,
        options: IntegratorOptions::default(),
    };
    let run = |spec: &MatrixRunSpec, ts: &[f64]| simulate_matrix_vehicle(&v, spec, ts, &mut |_| {});
    assert!(run(&good, &[0.5]).is_ok());
    assert!(run(&good, &[2.0]).unwrap_err().to_string().contains("outside"));
    let two = MatrixRunSpec { input: ShapeInput::Angles(vec![]), ..good.clone() };
    assert!(run(&two, &[0.5]).unwrap_err().to_string().contains("0 inputs given for 1 shapes"));
    let tri = MatrixRunSpec {
        input: ShapeInput::Angles(vec![InputSignal::triangle(0.0, 0.6, 1.0, 0.0)]),
        t_end: 3.0,
        ..good.clone()
    };
    assert!(run(&tri, &[0.5]).unwrap_err().to_string().contains("corners"));
    let nan = MatrixRunSpec { vx_initial: f64::NAN, ..good.clone() };
    assert!(run(&nan, &[0.5]).is_err());
    // cos(phi0) = alpha: the wheel constraints coincide, nothing determines theta_dot.
    let singular = MatrixTwistcar { alpha: 1.0, beta: 0.5 };
    let err = simulate_matrix_vehicle(&singular, &good, &[0.5], &mut |_| {});
    assert!(err.is_err());
}
