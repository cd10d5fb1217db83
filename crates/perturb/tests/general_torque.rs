//! Torque input for any model (issue 10): the general path's series are the paper's where both
//! apply, and their form (transients, drift) is what the linearization says.

use std::collections::HashMap;
use twistcar_algebra::{rational, Rational, Ring, ToF64};
use twistcar_model::{reduce, reduce_general, ModelFile};
use twistcar_perturb::{expand_general_torque_at, expand_torque_at, Configuration, GeneralExpansion, TorqueMode};

const TWISTCAR: &str = include_str!("../../../models/twistcar.toml");
const SLEIGH: &str = include_str!("../../../models/sleigh-oscillator.toml");

fn point(pairs: &[(&str, Rational)]) -> HashMap<String, Rational> {
    pairs.iter().map(|(n, q)| (n.to_string(), q.clone())).collect()
}

fn general(text: &str, c: Configuration, order: usize, at: &HashMap<String, Rational>) -> GeneralExpansion {
    let file = ModelFile::parse("test", text).unwrap();
    expand_general_torque_at(&reduce_general(&file).unwrap(), c, order, at, &mut |_, _| {}).unwrap()
}

#[test]
fn the_twistcar_through_the_general_path_is_the_papers_torque_solution() {
    // Same initial value problem (phi(0) = phi0, at rest, vx(0) = (cos phi0 - alpha) v0), so the
    // full series must agree exactly, transients included.
    let file = ModelFile::parse("twistcar", TWISTCAR).unwrap();
    let paper = reduce(&file.to_body_frame().unwrap()).unwrap();
    for (c, cos0) in [(Configuration::Twistcar, 1), (Configuration::RollerRacer, -1)] {
        let (alpha, beta, v0) = (rational(1, 5), rational(1, 2), rational(1, 1));
        let p = point(&[("alpha", alpha.clone()), ("beta", beta.clone()), ("v0", v0.clone())]);
        let vx0 = (rational(cos0, 1) - alpha.clone()) * v0;
        let g = point(&[("alpha", alpha), ("beta", beta), ("vx0", vx0)]);
        let t = expand_torque_at(&paper, c, TorqueMode::Full, 3, &p, &mut |_, _| {}).unwrap();
        let e = general(TWISTCAR, c, 3, &g);
        let mu_paper = t.linearization.eigenvalues.each_ref().map(|l| l.to_f64());
        let mu_general = e.rates.each_ref().map(|l| l.to_f64());
        for (name, a, b) in
            [("vx", &t.vx, &e.vx), ("vy", &t.vy, &e.vy), ("theta", &t.theta, &e.theta), ("phi", &t.phi, &e.phi)]
        {
            for k in 0..=3 {
                for time in [0.0, 0.7, 2.5, 6.0] {
                    let va = a.coeff(k).eval_f64_with_rates(time, mu_paper);
                    let vb = b.coeff(k).eval_f64_with_rates(time, mu_general);
                    assert!((va - vb).abs() <= 1e-12 * (1.0 + va.abs()), "{name} eps^{k} {c:?} t={time}: {va} vs {vb}");
                }
            }
        }
    }
}

fn sleigh_at_rest(text: &str, order: usize) -> GeneralExpansion {
    let file = ModelFile::parse("test", text).unwrap();
    let mut at: HashMap<String, Rational> = file.defaults.clone().into_iter().collect();
    at.insert("vx0".into(), rational(0, 1));
    expand_general_torque_at(&reduce_general(&file).unwrap(), Configuration::Twistcar, order, &at, &mut |_, _| {})
        .unwrap()
}

#[test]
fn under_torque_a_recombined_constraint_is_the_same_vehicle_and_a_scaled_mass_a_scaled_input() {
    let base = sleigh_at_rest(SLEIGH, 3);
    // The knife edge's row times 2 + cos(psi): the same constraint.
    let rescaled = SLEIGH.replace(
        "constraints = [[\"0\", \"1\", \"0\", \"0\"]]",
        "constraints = [[\"0\", \"2 + cos(psi)\", \"0\", \"0\"]]",
    );
    assert_ne!(rescaled, SLEIGH);
    let r = sleigh_at_rest(&rescaled, 3);
    for (a, b) in [(&base.vx, &r.vx), (&base.vy, &r.vy), (&base.theta, &r.theta), (&base.phi, &r.phi)] {
        assert_eq!(a, b);
    }
    // M -> 3 M under tau = eps sin t is M under tau = (eps/3) sin t: order k scales by 3^-k.
    let mut tripled = String::new();
    let mut in_mass = false;
    for line in SLEIGH.lines() {
        in_mass = (in_mass || line.starts_with("mass")) && !line.starts_with(']');
        if in_mass && line.trim_start().starts_with("[\"") {
            let entries: Vec<String> = line
                .trim()
                .trim_end_matches(',')
                .trim_start_matches('[')
                .trim_end_matches(']')
                .split("\", \"")
                .map(|e| format!("\"3*({})\"", e.trim_matches('"')))
                .collect();
            tripled.push_str(&format!("  [{}],\n", entries.join(", ")));
        } else {
            tripled.push_str(line);
            tripled.push('\n');
        }
    }
    assert_eq!(tripled.matches("3*(").count(), 16, "{tripled}");
    let t = sleigh_at_rest(&tripled, 3);
    for (name, a, b) in [("vx", &base.vx, &t.vx), ("theta", &base.theta, &t.theta), ("psi", &base.phi, &t.phi)] {
        for k in 0..=3 {
            let scale = rational(1, 3i64.pow(k as u32));
            assert_eq!(b.coeff(k), a.coeff(k).map(|c| c.scale(&scale)), "{name} at eps^{k}");
        }
    }
}

#[test]
fn scratch_snakeboard() {
    let file = ModelFile::parse("snakeboard", include_str!("../../../models/snakeboard.toml")).unwrap();
    let moving = twistcar_model::reduce_general_moving(&file).unwrap();
    eprintln!(
        "others {:?}\nbody {:?}\nrates {}",
        moving.others,
        moving.body.iter().map(|b| b.to_string()).collect::<Vec<_>>(),
        moving.rates[0]
    );
    let mut at: HashMap<String, Rational> = file.defaults.clone().into_iter().collect();
    at.insert("vx0".into(), rational(0, 1));
    for phase in ["sin(t)", "cos(t)", "-sin(t)"] {
        let gaits = vec![
            twistcar_perturb::Gait::parse("psi = sin(t)", &file.shapes).unwrap(),
            twistcar_perturb::Gait::parse(&format!("phi = {phase}"), &file.shapes).unwrap(),
        ];
        let e = twistcar_perturb::expand_general_gaits(
            &moving,
            Configuration::Twistcar,
            &gaits,
            2,
            Some(&at),
            &mut |_, _| {},
        )
        .unwrap();
        eprintln!(
            "phi = {phase}: vx2 = {}\n theta1 = {} theta2 = {}",
            e.vx.coeff(2),
            e.theta.coeff(1),
            e.theta.coeff(2)
        );
    }
}
