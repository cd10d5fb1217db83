//! Torque input for any model (issue 10): the general path's series are the paper's where both
//! apply, and their form (transients, drift) is what the linearization says.

use std::collections::HashMap;
use twistcar_algebra::{rational, Rational, Ring, ToF64};
use twistcar_model::{reduce, reduce_general, ModelFile};
use twistcar_perturb::{
    expand_general, expand_general_torque_at, expand_torque_at, Configuration, Drive, Gait, GeneralExpansion,
    InitialValues, TorqueMode,
};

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
    for (c, cos0) in [(Configuration::Zero, 1), (Configuration::Pi, -1)] {
        let (alpha, beta, v0) = (rational(1, 5), rational(1, 2), rational(1, 1));
        let p = point(&[("alpha", alpha.clone()), ("beta", beta.clone()), ("v0", v0.clone())]);
        let vx0 = (rational(cos0, 1) - alpha.clone()) * v0;
        let g = point(&[("alpha", alpha), ("beta", beta), ("vx0", vx0)]);
        let t = expand_torque_at(&paper, c, TorqueMode::Full, 3, &p, &mut |_, _| {}).unwrap();
        let e = general(TWISTCAR, c, 3, &g);
        let mu_paper = t.linearization.eigenvalues.each_ref().map(|l| l.to_f64());
        let mu_general: Vec<f64> = e.rates.iter().map(|l| l.to_f64()).collect();
        for (name, a, b) in
            [("vx", &t.vx, &e.vx), ("vy", &t.vy, &e.vy), ("theta", &t.theta, &e.theta), ("phi", &t.phi, &e.phi)]
        {
            for k in 0..=3 {
                for time in [0.0, 0.7, 2.5, 6.0] {
                    let va = a.coeff(k).eval_f64_with_rates(time, &mu_paper);
                    let vb = b.coeff(k).eval_f64_with_rates(time, &mu_general);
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
    expand_general_torque_at(&reduce_general(&file).unwrap(), Configuration::Zero, order, &at, &mut |_, _| {}).unwrap()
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

const SNAKEBOARD: &str = include_str!("../../../models/snakeboard.toml");

/// The snakeboard under torques on the shapes `torques` names (the rest held), at its defaults
/// moving at vx0 = 1/2, through the reduction with every shape moving.
fn snakeboard_under(text: &str, torques: &[&str], order: usize) -> GeneralExpansion {
    let file = ModelFile::parse("snakeboard", text).unwrap();
    let moving = twistcar_model::reduce_general_moving(&file).unwrap();
    let gaits: Vec<Gait> = torques.iter().map(|t| Gait::parse(t, &file.shapes).unwrap()).collect();
    let mut at: HashMap<String, Rational> = file.defaults.clone().into_iter().collect();
    at.insert("vx0".into(), rational(1, 2));
    let drive = Drive::Torques(&gaits);
    expand_general(&moving, Configuration::Zero, drive, order, Some(&at), &InitialValues::none(), &mut |_, _| {})
        .unwrap()
}

#[test]
fn a_torque_on_the_first_shape_with_the_others_held_is_the_holding_reductions_expansion() {
    // Holding the axles in the solver (the moving reduction) and in the reduction (`holding`)
    // are two routes to the same vehicle.
    let e = snakeboard_under(SNAKEBOARD, &["psi = sin(t) + 1/2*cos(2*t)"], 3);
    let file = ModelFile::parse("snakeboard", SNAKEBOARD).unwrap();
    let g = Gait::parse("psi = sin(t) + 1/2*cos(2*t)", &file.shapes).unwrap();
    let mut at: HashMap<String, Rational> = file.defaults.clone().into_iter().collect();
    at.insert("vx0".into(), rational(1, 2));
    let held = reduce_general(&file).unwrap();
    let h = expand_general(
        &held,
        Configuration::Zero,
        Drive::Torque(Some(&g)),
        3,
        Some(&at),
        &InitialValues::none(),
        &mut |_, _| {},
    )
    .unwrap();
    for (name, a, b) in [
        ("vx", &e.vx, &h.vx),
        ("vy", &e.vy, &h.vy),
        ("theta", &e.theta, &h.theta),
        ("psi", &e.phi, &h.phi),
        ("tau", &e.tau, &h.tau),
    ] {
        assert_eq!(a, b, "{name}");
    }
    // The held axles stay at 0, and the series name the torque holding them.
    assert_eq!(e.other_shapes.len(), 1);
    assert!(e.other_shapes[0].1.coefficients().iter().all(|c| c.is_zero()));
    assert_eq!(e.other_torques[0].0, "phi");
    assert_eq!(
        e.quantities().iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(),
        ["vx", "vy", "theta", "psi", "phi", "tau", "tau_phi"]
    );
}

#[test]
fn under_torques_on_two_shapes_a_scaled_mass_is_a_scaled_input() {
    // M -> 3 M under tau_j = eps g_j is M under (eps/3) g_j: order k scales by 3^-k.
    let torques = ["psi = sin(t)", "phi = cos(t)"];
    let base = snakeboard_under(SNAKEBOARD, &torques, 3);
    let tripled = SNAKEBOARD
        .replace("[\"1\", \"0\", \"0\", \"0\", \"0\"]", "[\"3\", \"0\", \"0\", \"0\", \"0\"]")
        .replace("[\"0\", \"1\", \"0\", \"0\", \"0\"]", "[\"0\", \"3\", \"0\", \"0\", \"0\"]")
        .replace("\"jb + jr + 2*jw\", \"jr\"", "\"3*(jb + jr + 2*jw)\", \"3*jr\"")
        .replace("[\"0\", \"0\", \"jr\", \"jr\", \"0\"]", "[\"0\", \"0\", \"3*jr\", \"3*jr\", \"0\"]")
        .replace("\"2*jw\"]", "\"6*jw\"]");
    let mass = |text: &str| text.split("mass = [").nth(1).unwrap().split("constraints").next().unwrap().to_string();
    assert_eq!(
        mass(&tripled).split_whitespace().collect::<String>(),
        "[\"3\",\"0\",\"0\",\"0\",\"0\"],[\"0\",\"3\",\"0\",\"0\",\"0\"],[\"0\",\"0\",\"3*(jb+jr+2*jw)\",\"3*jr\",\"0\"],\
         [\"0\",\"0\",\"3*jr\",\"3*jr\",\"0\"],[\"0\",\"0\",\"0\",\"0\",\"6*jw\"],]",
        "every entry of M tripled"
    );
    let t = snakeboard_under(&tripled, &torques, 3);
    let pairs = [("vx", &base.vx, &t.vx), ("theta", &base.theta, &t.theta), ("psi", &base.phi, &t.phi)];
    for (name, a, b) in pairs.into_iter().chain([("phi", &base.other_shapes[0].1, &t.other_shapes[0].1)]) {
        for k in 0..=3 {
            let scale = rational(1, 3i64.pow(k as u32));
            assert_eq!(b.coeff(k), a.coeff(k).map(|c| c.scale(&scale)), "{name} at eps^{k}");
        }
    }
    // Not a test that cannot fail: the two torques move both shapes.
    assert!(!base.phi.coeff(1).is_zero() && !base.other_shapes[0].1.coeff(1).is_zero());
}
