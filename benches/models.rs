//! Model files (issue 10): what the generic path costs beside the dedicated twistcar code, in the
//! same run. The simulator: one right-hand side of the twistcar's file through `FileVehicle`
//! (entries evaluated as written, dual-number derivatives, (n + m)-sized solve) beside the
//! dedicated 6×6 `dynamics_angle`, and one Fig. 2-sized run. The symbolic side: loading and
//! reducing a file beside the built-in reduction, and the general reduction's expansion of the
//! twistcar beside the paper's path (same series, tested equal).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use twistcar::algebra::rational;
use twistcar::model::{reduce, reduce_general, ModelFile};
use twistcar::numeric::{
    matrix_vehicle::{accelerations, ShapeForcing},
    simulate_matrix_vehicle, InputSignal, IntegratorOptions, MatrixRunSpec, ShapeInput,
};
use twistcar::paper_vehicle::{simulate_samples, Actuation, Coords, SimulationSpec, Vehicle};
use twistcar::perturb::{expand_angle, expand_general_angle, Configuration};
use twistcar::verify::FileVehicle;

const TWISTCAR: &str = include_str!("../models/twistcar.toml");
const INERTIA: &str = include_str!("../models/twistcar-inertia.toml");

fn twistcar_file_vehicle() -> FileVehicle {
    let m = ModelFile::parse("twistcar", TWISTCAR).unwrap();
    let point = [("alpha".to_string(), rational(1, 5)), ("beta".to_string(), rational(1, 2))].into();
    FileVehicle::new(&m, &point).unwrap()
}

fn simulator(c: &mut Criterion) {
    let mut g = c.benchmark_group("model_rhs");
    let v = Vehicle::nondimensional(0.2, 0.5);
    let q = Coords::new(0.1, 0.2, 0.3, 0.4);
    let qd = v.consistent_velocity(&q, 0.5, 0.3).unwrap();
    g.bench_function("baseline_dedicated_dynamics_angle", |b| {
        b.iter(|| black_box(v.dynamics_angle(black_box(&q), black_box(&qd), 0.2)))
    });
    let fv = twistcar_file_vehicle();
    let vb = nalgebra::DVector::from_vec(vec![0.5, 0.1, 0.2, 0.3]);
    g.bench_function("file_vehicle_accelerations_angle", |b| {
        b.iter(|| black_box(accelerations(&fv, black_box(&[0.4]), black_box(&vb), ShapeForcing::Accelerations(&[0.2]))))
    });
    g.finish();
    let mut g = c.benchmark_group("model_run");
    g.sample_size(20);
    let phi = InputSignal::sine(0.0, 0.6, 1.0, 0.0);
    let times: Vec<f64> = (0..=200).map(|i| 0.1 * i as f64).collect();
    let options = IntegratorOptions { rtol: 1e-10, atol: 1e-10, ..Default::default() };
    let dedicated = SimulationSpec {
        vehicle: v,
        actuation: Actuation::Angle { phi: phi.clone() },
        initial_pose: [0.0; 3],
        xdot_initial: 0.0,
        t_end: 20.0,
        options: options.clone(),
    };
    g.bench_function("baseline_dedicated_fig2_run", |b| {
        b.iter(|| black_box(simulate_samples(&dedicated, &[&times], &mut |_| {}).unwrap()))
    });
    let spec = MatrixRunSpec {
        input: ShapeInput::Angles(vec![phi]),
        vx_initial: 0.0,
        velocities_initial: vec![],
        t_end: 20.0,
        options,
    };
    g.bench_function("file_vehicle_fig2_run", |b| {
        b.iter(|| black_box(simulate_matrix_vehicle(&fv, &spec, &times, &mut |_| {}).unwrap()))
    });
    g.finish();
}

fn symbolic(c: &mut Criterion) {
    let mut g = c.benchmark_group("model_symbolic");
    g.sample_size(10);
    g.bench_function("baseline_builtin_reduce", |b| {
        let m = twistcar::shipped::twistcar();
        b.iter(|| black_box(reduce(&m).unwrap()))
    });
    g.bench_function("file_parse_and_reduce", |b| {
        b.iter(|| black_box(reduce(&ModelFile::parse("t", TWISTCAR).unwrap().to_body_frame().unwrap()).unwrap()))
    });
    g.bench_function("file_general_reduce", |b| {
        b.iter(|| black_box(reduce_general(&ModelFile::parse("t", TWISTCAR).unwrap()).unwrap()))
    });
    let paper = reduce(&twistcar::shipped::twistcar()).unwrap();
    let general = reduce_general(&ModelFile::parse("t", TWISTCAR).unwrap()).unwrap();
    g.bench_function("baseline_paper_expand_order6", |b| {
        b.iter(|| black_box(expand_angle(&paper, Configuration::Zero, 6, &mut |_, _| {}).unwrap()))
    });
    g.bench_function("general_expand_order6", |b| {
        b.iter(|| black_box(expand_general_angle(&general, Configuration::Zero, 6, &mut |_, _| {}).unwrap()))
    });
    let inertia = ModelFile::parse("i", INERTIA).unwrap();
    g.bench_function("inertia_reduce", |b| b.iter(|| black_box(reduce(&inertia.to_body_frame().unwrap()).unwrap())));
    g.finish();
}

/// Issue 33: steady torque series at a point without eigenvalues (`SteadyFlow`, the inertia
/// twistcar where its rates are complex) beside the paper's eigen-decomposed torque path on the
/// twistcar, order 8, in the same run.
fn steady_torque(c: &mut Criterion) {
    use twistcar::perturb::{expand, Input, Problem};
    let mut g = c.benchmark_group("steady_torque_at_point");
    g.sample_size(10);
    let at = |pairs: &[(&str, i64, i64)]| -> std::collections::HashMap<String, twistcar::algebra::Rational> {
        pairs.iter().map(|(n, p, q)| (n.to_string(), rational(*p, *q))).collect()
    };
    let mut paper = Problem::new(ModelFile::parse("twistcar", TWISTCAR).unwrap(), Input::Torque, 8);
    paper.point = Some(at(&[("alpha", 1, 3), ("beta", 1, 2), ("v0", 1, 1)]));
    g.bench_function("baseline_paper_twistcar_order8", |b| {
        b.iter(|| black_box(expand(&paper, &mut |_, _| {}).unwrap()))
    });
    let mut inertia = Problem::new(ModelFile::parse("twistcar-inertia", INERTIA).unwrap(), Input::Torque, 8);
    inertia.point =
        Some(at(&[("alpha", 1, 3), ("beta", 1, 2), ("ib", 1, 10), ("mu", 1, 10), ("jf", 1, 10), ("v0", 1, 1)]));
    g.bench_function("inertia_without_eigenvalues_order8", |b| {
        b.iter(|| black_box(expand(&inertia, &mut |_, _| {}).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, simulator, symbolic, steady_torque);
criterion_main!(benches);
