//! Model files simulated through the generic path: the twistcar's file against the dedicated
//! simulator, and the inertia model's physics (constraint forces do no work).

use std::collections::HashMap;
use twistcar_algebra::{rational, Rational};
use twistcar_model::ModelFile;
use twistcar_numeric::{
    simulate_matrix_vehicle, InputSignal, IntegratorOptions, MatrixRunSpec, MatrixVehicle, ShapeDrive, ShapeInput,
};
use twistcar_paper_vehicle::{simulate_samples, Actuation, SimulationSpec, Vehicle};
use twistcar_verify::FileVehicle;

fn model(name: &str) -> ModelFile {
    let path = format!("{}/../../models/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    ModelFile::parse(name, &std::fs::read_to_string(path).unwrap()).unwrap()
}

fn point(pairs: &[(&str, Rational)]) -> HashMap<String, Rational> {
    pairs.iter().map(|(n, q)| (n.to_string(), q.clone())).collect()
}

#[test]
fn the_twistcar_file_moves_as_the_dedicated_simulator() {
    let vehicle =
        FileVehicle::new(&model("twistcar"), &point(&[("alpha", rational(1, 5)), ("beta", rational(1, 2))])).unwrap();
    let phi = InputSignal::sine(0.0, 0.6, 1.0, 0.0);
    let ts: Vec<f64> = (0..=50).map(|i| 0.4 * i as f64).collect();
    let dedicated = SimulationSpec {
        vehicle: Vehicle::nondimensional(0.2, 0.5),
        actuation: Actuation::Angle { phi: phi.clone() },
        initial_pose: [0.0; 3],
        xdot_initial: 0.0,
        t_end: 20.0,
        options: IntegratorOptions::default(),
    };
    let reference = simulate_samples(&dedicated, &[&ts], &mut |_| {}).unwrap().samples.remove(0);
    let spec = MatrixRunSpec {
        input: ShapeInput::Angles(vec![phi]),
        vx_initial: 0.0,
        velocities_initial: vec![],
        t_end: 20.0,
        options: IntegratorOptions::default(),
    };
    let run = simulate_matrix_vehicle(&vehicle, &spec, &ts, &mut |_| {}).unwrap();
    let worst = reference
        .iter()
        .zip(&run.samples)
        .flat_map(|(r, g)| {
            [(r.x, g.pose[0]), (r.y, g.pose[1]), (r.theta, g.pose[2]), (r.vx, g.velocity[0]), (r.tau, g.torques[0])]
        })
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-10, "largest difference {worst:e}");
}

#[test]
fn without_torque_the_inertia_model_keeps_its_kinetic_energy() {
    let m = model("twistcar-inertia");
    let vehicle = FileVehicle::new(&m, &m.defaults.clone().into_iter().collect()).unwrap();
    let spec = MatrixRunSpec {
        input: ShapeInput::Torques {
            torques: vec![InputSignal::constant(0.0)],
            shapes_initial: vec![0.3],
            rates_initial: vec![0.8],
        },
        vx_initial: 0.5,
        velocities_initial: vec![],
        t_end: 30.0,
        options: IntegratorOptions::default(),
    };
    let ts: Vec<f64> = (0..=60).map(|i| 0.5 * i as f64).collect();
    let run = simulate_matrix_vehicle(&vehicle, &spec, &ts, &mut |_| {}).unwrap();
    let energy = |s: &twistcar_numeric::MatrixSample| {
        let mm = vehicle.matrices(&s.shapes).unwrap().mass;
        let v = nalgebra::DVector::from_vec(s.velocity.clone());
        0.5 * v.dot(&(mm * &v))
    };
    let e0 = energy(&run.samples[0]);
    let drift = run.samples.iter().map(|s| (energy(s) - e0).abs()).fold(0.0, f64::max);
    assert!(e0 > 0.1 && drift < 1e-9 * e0, "E0 = {e0}, drift {drift:e}");
    let swing = run.samples.iter().map(|s| s.shapes[0]).fold(f64::NEG_INFINITY, f64::max)
        - run.samples.iter().map(|s| s.shapes[0]).fold(f64::INFINITY, f64::min);
    assert!(swing > 0.1, "the shape moved ({swing})");
    assert!(run.samples.iter().all(|s| s.constraint_residual < 1e-9));
}

#[test]
fn a_point_missing_a_parameter_is_an_error() {
    let err = FileVehicle::new(&model("twistcar-inertia"), &point(&[("alpha", rational(1, 5))])).unwrap_err();
    assert!(
        matches!(&err, twistcar_verify::VerifyError::Model(m) if m.contains("no value for parameter 'beta'")),
        "{err}"
    );
}

/// ½ vᵀ M v of a sample.
fn kinetic_energy(vehicle: &FileVehicle, s: &twistcar_numeric::MatrixSample) -> f64 {
    let m = vehicle.matrices(&s.shapes).unwrap().mass;
    let v = nalgebra::DVector::from_vec(s.velocity.clone());
    0.5 * v.dot(&(m * &v))
}

#[test]
fn rolling_resistance_dissipates_exactly_the_power_of_the_damping() {
    // Power balance with no torque: dE/dt = -vᵀ D v, integrated by the trapezoid rule on a fine grid.
    let m = model("twistcar-dissipative");
    let vehicle = FileVehicle::new(&m, &m.defaults.clone().into_iter().collect()).unwrap();
    let spec = MatrixRunSpec {
        input: ShapeInput::Torques {
            torques: vec![InputSignal::constant(0.0)],
            shapes_initial: vec![0.4],
            rates_initial: vec![0.5],
        },
        vx_initial: 1.0,
        velocities_initial: vec![],
        t_end: 10.0,
        options: IntegratorOptions::default(),
    };
    let ts: Vec<f64> = (0..=4000).map(|i| 10.0 * i as f64 / 4000.0).collect();
    let run = simulate_matrix_vehicle(&vehicle, &spec, &ts, &mut |_| {}).unwrap();
    let power = |s: &twistcar_numeric::MatrixSample| {
        let d = vehicle.matrices(&s.shapes).unwrap().damping;
        let v = nalgebra::DVector::from_vec(s.velocity.clone());
        v.dot(&(d * &v))
    };
    let mut dissipated = 0.0;
    let mut worst = 0.0f64;
    let e0 = kinetic_energy(&vehicle, &run.samples[0]);
    for w in run.samples.windows(2) {
        dissipated += 0.5 * (w[1].t - w[0].t) * (power(&w[0]) + power(&w[1]));
        let e = kinetic_energy(&vehicle, &w[1]);
        worst = worst.max((e0 - e - dissipated).abs());
        assert!(e <= kinetic_energy(&vehicle, &w[0]) + 1e-12, "energy never grows without input");
    }
    let e_end = kinetic_energy(&vehicle, run.samples.last().unwrap());
    assert!(e_end < 0.8 * e0, "a real loss: E0 = {e0}, E(10) = {e_end}");
    assert!(worst < 1e-6 * e0, "power balance off by {worst:e} (E0 = {e0})");
}

#[test]
fn the_sleigh_keeps_its_energy_and_its_knife_edge_constraint() {
    let m = model("sleigh-oscillator");
    let vehicle = FileVehicle::new(&m, &m.defaults.clone().into_iter().collect()).unwrap();
    let spec = MatrixRunSpec {
        input: ShapeInput::Torques {
            torques: vec![InputSignal::constant(0.0)],
            shapes_initial: vec![0.2],
            rates_initial: vec![1.0],
        },
        vx_initial: 0.3,
        velocities_initial: vec![(2, 0.1)],
        t_end: 20.0,
        options: IntegratorOptions::default(),
    };
    let ts: Vec<f64> = (0..=40).map(|i| 0.5 * i as f64).collect();
    let run = simulate_matrix_vehicle(&vehicle, &spec, &ts, &mut |_| {}).unwrap();
    let e0 = kinetic_energy(&vehicle, &run.samples[0]);
    assert_eq!(run.samples[0].velocity[2], 0.1, "the free turning rate as given");
    for s in &run.samples {
        assert!((kinetic_energy(&vehicle, s) - e0).abs() < 1e-9 * e0, "t = {}", s.t);
        assert!(s.velocity[1].abs() < 1e-9, "no sideways slip at the knife edge");
    }
    // Driven by the arm, the sleigh moves off: psi = 0.5 sin t from rest.
    let driven = MatrixRunSpec {
        input: ShapeInput::Angles(vec![InputSignal::sine(0.0, 0.5, 1.0, 0.0)]),
        vx_initial: 0.0,
        velocities_initial: vec![],
        t_end: 60.0,
        options: IntegratorOptions::default(),
    };
    let end = simulate_matrix_vehicle(&vehicle, &driven, &[60.0], &mut |_| {}).unwrap();
    let [x, y, _] = end.samples[0].pose;
    assert!(x.hypot(y) > 0.05, "moved {x}, {y}");
}

#[test]
fn torques_on_some_shapes_and_prescribed_angles_on_others_balance_their_power() {
    // The snakeboard, its rotor driven by a torque and its axles by a prescribed angle: the kinetic
    // energy changes by the work of both shapes' torques (the axles' as the solver finds it).
    let m = model("snakeboard");
    let vehicle = FileVehicle::new(&m, &m.defaults.clone().into_iter().collect()).unwrap();
    let drives = vec![
        ShapeDrive::Torque(InputSignal::sine(0.0, 0.05, 1.0, 0.0)),
        ShapeDrive::Angle(InputSignal::sine(0.0, 0.2, 1.0, 0.0)),
    ];
    let spec = |input: ShapeInput| MatrixRunSpec {
        input,
        vx_initial: 0.5,
        velocities_initial: vec![],
        t_end: 10.0,
        options: IntegratorOptions::default(),
    };
    let mixed = ShapeInput::Mixed { drives, shapes_initial: vec![0.0, 0.0], rates_initial: vec![0.0, 0.0] };
    let ts: Vec<f64> = (0..=4000).map(|i| 10.0 * i as f64 / 4000.0).collect();
    let run = simulate_matrix_vehicle(&vehicle, &spec(mixed), &ts, &mut |_| {}).unwrap();
    let power = |s: &twistcar_numeric::MatrixSample| s.torques[0] * s.velocity[3] + s.torques[1] * s.velocity[4];
    let e0 = kinetic_energy(&vehicle, &run.samples[0]);
    let (mut work, mut worst, mut largest) = (0.0, 0.0f64, 0.0f64);
    for w in run.samples.windows(2) {
        work += 0.5 * (w[1].t - w[0].t) * (power(&w[0]) + power(&w[1]));
        worst = worst.max((kinetic_energy(&vehicle, &w[1]) - e0 - work).abs());
        largest = largest.max(work.abs());
        // The prescribed angle is followed exactly, the torque is the one given.
        assert!(
            (w[1].shapes[1] - 0.2 * w[1].t.sin()).abs() < 1e-14
                && (w[1].torques[0] - 0.05 * w[1].t.sin()).abs() < 1e-14
        );
    }
    eprintln!("snakeboard, rotor torque and axle angle: power balance off by {worst:e}, largest work {largest:e}");
    assert!(largest > 1e-3, "the shapes do work: {largest:e}");
    // The trapezoid rule's own error on this grid is ~3e-8.
    assert!(worst < 1e-5 * largest, "power balance off by {worst:e} (largest work {largest:e})");
    // Every shape under torque, Mixed is the Torques input exactly.
    let torques = vec![InputSignal::sine(0.0, 0.05, 1.0, 0.0), InputSignal::sine(0.0, 0.001, 1.0, 0.3)];
    let all =
        ShapeInput::Torques { torques: torques.clone(), shapes_initial: vec![0.1, 0.0], rates_initial: vec![0.0, 0.2] };
    let as_mixed = ShapeInput::Mixed {
        drives: torques.into_iter().map(ShapeDrive::Torque).collect(),
        shapes_initial: vec![0.1, 0.0],
        rates_initial: vec![0.0, 0.2],
    };
    let ts: Vec<f64> = (0..=20).map(|i| 0.5 * i as f64).collect();
    let a = simulate_matrix_vehicle(&vehicle, &spec(all), &ts, &mut |_| {}).unwrap();
    let b = simulate_matrix_vehicle(&vehicle, &spec(as_mixed), &ts, &mut |_| {}).unwrap();
    assert_eq!(a.samples, b.samples);
}
