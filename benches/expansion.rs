//! The steering-angle expansion with symbolic α, β, v0 at orders 4, 8, 12, 16 (and 24), beside the
//! reduction it starts from (baseline in the same run). `benches/sympy_expansion.py` times the
//! same expansion in SymPy.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use twistcar::model::reduce;
use twistcar::perturb::{expand_angle, expand_angle_from, expand_angle_modular, Configuration};

fn expansion(c: &mut Criterion) {
    let r = reduce(&twistcar::shipped::twistcar()).unwrap();
    let mut g = c.benchmark_group("expansion");
    g.sample_size(10);
    g.bench_function("baseline_reduce_table1", |b| {
        let m = twistcar::shipped::twistcar();
        b.iter(|| black_box(reduce(&m).unwrap()))
    });
    for n in [4usize, 8, 12, 16] {
        for config in [Configuration::Zero, Configuration::Pi] {
            let name = format!("angle_{}_order{n}", if config == Configuration::Zero { "tc" } else { "rr" });
            g.bench_function(&name, |b| b.iter(|| black_box(expand_angle(&r, config, n, &mut |_, _| {}).unwrap())));
        }
    }
    // Order 24 once per configuration is already ~9 s a sample.
    let name = "angle_tc_order24";
    g.bench_function(name, |b| {
        b.iter(|| black_box(expand_angle(&r, Configuration::Zero, 24, &mut |_, _| {}).unwrap()))
    });
    g.finish();
}

/// One vehicle at a parameter point, the usual case (issue 32): the route `expand --at` took for
/// the built-in twistcar until the fourteenth session (the symbolic series, then every
/// coefficient evaluated at the point) against the one every model takes now (the reduction at
/// the parameters, then the expansion in exact constants and v0), in the same run.
fn at_a_point(c: &mut Criterion) {
    use std::collections::HashMap;
    use twistcar::algebra::rational;
    let r = reduce(&twistcar::shipped::twistcar()).unwrap();
    let params: HashMap<String, _> =
        [("alpha", rational(3, 11)), ("beta", rational(5, 13))].into_iter().map(|(n, q)| (n.to_string(), q)).collect();
    let mut point = params.clone();
    point.insert("v0".into(), rational(7, 4));
    let mut g = c.benchmark_group("angle_at_point");
    g.sample_size(10);
    for n in [12usize, 24, 40] {
        // The symbolic route takes over a minute at order 40: measured at 12 and 24 only.
        if n <= 24 {
            g.bench_function(format!("baseline_symbolic_then_evaluated_order{n}"), |b| {
                b.iter(|| {
                    let e = expand_angle(&r, Configuration::Zero, n, &mut |_, _| {}).unwrap();
                    black_box(twistcar::perturb::at_point(&e.vx, &point).unwrap())
                })
            });
        }
        g.bench_function(format!("reduced_at_the_parameters_order{n}"), |b| {
            b.iter(|| {
                let at = r.at_parameters(&params).unwrap();
                let e = expand_angle(&at, Configuration::Zero, n, &mut |_, _| {}).unwrap();
                black_box(twistcar::perturb::at_point(&e.vx, &point).unwrap())
            })
        });
        // The speed substituted too, every coefficient a number, in exact arithmetic (numbers
        // over a base of denominator integers since the twenty-third session: the route `expand
        // --at` takes).
        g.bench_function(format!("with_the_speed_too_order{n}"), |b| {
            b.iter(|| {
                let at = r.at_parameters(&params).unwrap();
                let e = expand_angle_from(&at, Configuration::Zero, n, Some(&point["v0"]), &mut |_, _| {}).unwrap();
                black_box(twistcar::perturb::at_point(&e.vx, &point).unwrap())
            })
        });
        // Images modulo word-sized primes, rebuilt (`expand --at` from order 16 on until the
        // twenty-third session).
        g.bench_function(format!("modular_order{n}"), |b| {
            b.iter(|| {
                let at = r.at_parameters(&params).unwrap();
                let e = expand_angle_modular(&at, Configuration::Zero, n, &point["v0"]).unwrap();
                black_box(twistcar::perturb::at_point(&e.vx, &point).unwrap())
            })
        });
    }
    g.finish();
}

/// Exact arithmetic at a parameter point (issue 32), same run: every coefficient a number held
/// as a rational function (`FactoredFraction`, and `RationalFunction` for the torque input: the
/// routes `expand --at` took before the twenty-third session) against numbers over a base of
/// denominator integers (`FactoredNumber`, no GCD per operation), the angle input at orders 12
/// and 24 and the full torque series at order 8, the reductions formed outside the loop.
fn numbers_at_a_point(c: &mut Criterion) {
    use std::collections::HashMap;
    use twistcar::algebra::{rational, FactoredFraction, FactoredNumber, NumberBase, RationalFunction};
    use twistcar::perturb::{canonical, expand_angle_speed_in, expand_torque_in, linearize, TorqueMode};
    let r = reduce(&twistcar::shipped::twistcar()).unwrap();
    let point: HashMap<String, _> = [("alpha", rational(3, 11)), ("beta", rational(5, 13)), ("v0", rational(7, 4))]
        .into_iter()
        .map(|(n, q)| (n.to_string(), q))
        .collect();
    let at = r.at_parameters(&point).unwrap();
    let v0 = &point["v0"];
    let mut g = c.benchmark_group("numbers_at_point");
    g.sample_size(10);
    for n in [12usize, 24] {
        g.bench_function(format!("baseline_factored_fraction_angle_order{n}"), |b| {
            b.iter(|| {
                let w =
                    expand_angle_speed_in::<FactoredFraction>(&at, Configuration::Zero, n, Some(v0), &mut |_, _| {});
                black_box(canonical(&w.unwrap()[4]))
            })
        });
        g.bench_function(format!("factored_number_angle_order{n}"), |b| {
            b.iter(|| {
                let _base = NumberBase::enter();
                let w = expand_angle_speed_in::<FactoredNumber>(&at, Configuration::Zero, n, Some(v0), &mut |_, _| {});
                black_box(canonical(&w.unwrap()[4]))
            })
        });
    }
    let lin = linearize(&r, Configuration::Zero).unwrap().at_point(&point).unwrap();
    g.bench_function("baseline_rational_function_torque_full_order8", |b| {
        b.iter(|| {
            let w = expand_torque_in::<RationalFunction>(&at, &lin, TorqueMode::Full, 8, &mut |_, _| {});
            black_box(canonical(&w.unwrap()[4]))
        })
    });
    g.bench_function("factored_number_torque_full_order8", |b| {
        b.iter(|| {
            let _base = NumberBase::enter();
            let w = expand_torque_in::<FactoredNumber>(&at, &lin, TorqueMode::Full, 8, &mut |_, _| {});
            black_box(canonical(&w.unwrap()[4]))
        })
    });
    g.finish();
}

/// A vehicle with two momentum variables (issue 33 item 3): the sleigh with an oscillator under
/// ψ = ε sin t, its transient-free series as `expand --model sleigh-oscillator` computes them,
/// symbolic in its five parameters and vx0 (orders 3 and 4) and at a point (orders 8 and 12),
/// beside the model's reduction (baseline, same run).
fn two_momenta(c: &mut Criterion) {
    use std::collections::HashMap;
    use twistcar::algebra::rational;
    use twistcar::perturb::{expand_general_steady, Drive, Gait, InitialValues};
    let file = twistcar::shipped::load("sleigh-oscillator").unwrap().unwrap();
    let general = twistcar::model::reduce_general(&file).unwrap();
    let sine = Gait::sine(&general.shape);
    let point: HashMap<String, _> = [
        ("ib", rational(1, 12)),
        ("mp", rational(1, 4)),
        ("b", rational(1, 2)),
        ("r", rational(1, 4)),
        ("vx0", rational(1, 1)),
    ]
    .into_iter()
    .map(|(n, q)| (n.to_string(), q))
    .collect();
    let mut g = c.benchmark_group("two_momenta");
    g.sample_size(10);
    g.bench_function("baseline_reduce_general", |b| {
        b.iter(|| black_box(twistcar::model::reduce_general(&file).unwrap()))
    });
    let none = InitialValues::none();
    for (n, at) in [(3usize, None), (4, None), (8, Some(&point)), (12, Some(&point))] {
        let name = format!("sleigh_{}_order{n}", if at.is_some() { "at_point" } else { "symbolic" });
        g.bench_function(&name, |b| {
            b.iter(|| {
                let e = expand_general_steady(
                    &general,
                    Configuration::Zero,
                    Drive::Gait(&sine),
                    n,
                    at,
                    &none,
                    &mut |_, _| {},
                );
                black_box(e.unwrap())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, expansion, at_a_point, numbers_at_a_point, two_momenta);
criterion_main!(benches);
