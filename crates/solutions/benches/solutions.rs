//! Evaluating the generated series against integrating the full model to the same t.
//! `cargo bench -p twistcar-solutions --bench solutions`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use twistcar_numeric::{InputSignal, IntegratorOptions};
use twistcar_paper_vehicle::{simulate, Actuation, SimulationSpec, Vehicle};
use twistcar_solutions::{angle_tc, torque_full_tc, torque_tc};

fn bench(c: &mut Criterion) {
    let (alpha, beta, v0, eps, t) = (0.2, 0.5, 1.0, 0.1, 10.0);
    let k = angle_tc::coefficients(alpha, beta, v0).unwrap();
    c.bench_function("angle_tc order 8: vx(eps, t)", |b| b.iter(|| black_box(&k).vx(black_box(eps), black_box(t))));
    c.bench_function("angle_tc order 8: coefficients()", |b| {
        b.iter(|| angle_tc::coefficients(black_box(alpha), black_box(beta), black_box(v0)).unwrap())
    });
    c.bench_function("torque_tc order 4: coefficients()", |b| {
        b.iter(|| torque_tc::coefficients(black_box(alpha), black_box(beta), black_box(3.0)).unwrap())
    });
    let f = torque_full_tc::coefficients(alpha, beta, v0).unwrap();
    c.bench_function("torque_full_tc order 3: vx(eps, t) (with e^(mu t) terms)", |b| {
        b.iter(|| black_box(&f).vx(black_box(eps), black_box(t)))
    });
    c.bench_function("torque_full_tc order 3: coefficients()", |b| {
        b.iter(|| torque_full_tc::coefficients(black_box(alpha), black_box(beta), black_box(v0)).unwrap())
    });
    // The baseline: the full model integrated to the same t with the verification tolerances.
    let spec = SimulationSpec {
        vehicle: Vehicle::nondimensional(alpha, beta),
        actuation: Actuation::Angle { phi: InputSignal::sine(0.0, eps, 1.0, 0.0) },
        initial_pose: [0.0; 3],
        xdot_initial: (1.0 - alpha) * v0,
        t_end: t,
        options: IntegratorOptions { rtol: 1e-10, atol: 1e-12, ..Default::default() },
    };
    c.bench_function("integrate the full model to t = 10 (rtol 1e-10)", |b| {
        b.iter(|| simulate(black_box(&spec), &mut |_| {}).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
