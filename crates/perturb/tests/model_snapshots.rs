//! One low-order expansion of every shipped model at its default parameters, snapshot-tested
//! (exact coefficients). A change must be reviewed, never accepted blindly.

use std::collections::HashMap;
use twistcar_algebra::{rational, Rational};
use twistcar_model::{reduce, reduce_general, reduce_general_moving, ModelFile};
use twistcar_perturb::{
    at_point, expand_angle, expand_general_angle_at, expand_general_gaits, series_text, Configuration, Gait,
    OperatingAngle,
};

fn model(name: &str) -> ModelFile {
    let path = format!("{}/../../models/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    ModelFile::parse(name, &std::fs::read_to_string(path).unwrap()).unwrap()
}

fn point(m: &ModelFile, speed: (&str, i64)) -> HashMap<String, Rational> {
    let mut p: HashMap<String, Rational> = m.defaults.clone().into_iter().collect();
    p.insert(speed.0.to_string(), rational(speed.1, 1));
    p
}

#[test]
fn twistcar_inertia_order3_at_its_defaults() {
    let m = model("twistcar-inertia");
    let e =
        expand_angle(&reduce(&m.to_body_frame().unwrap()).unwrap(), Configuration::Zero, 3, &mut |_, _| {}).unwrap();
    let p = point(&m, ("v0", 1));
    let text: String =
        [("vx", &e.vx), ("theta", &e.theta)].iter().map(|(n, s)| series_text(n, &at_point(s, &p).unwrap())).collect();
    insta::assert_snapshot!(text);
}

#[test]
fn general_models_order3_at_their_defaults_from_rest() {
    for name in ["twistcar-dissipative", "sleigh-oscillator"] {
        let m = model(name);
        let p = point(&m, ("vx0", 0));
        let e =
            expand_general_angle_at(&reduce_general(&m).unwrap(), Configuration::Zero, 3, &p, &mut |_, _| {}).unwrap();
        let text: String = e.quantities().iter().map(|(n, s)| series_text(n, &at_point(s, &p).unwrap())).collect();
        insta::assert_snapshot!(name, format!("mu1 = {}, mu2 = {}\n{text}", e.rates[0], e.rates[1]));
    }
}

#[test]
fn the_wheeled_snake_order3_about_a_right_angle() {
    // A principally kinematic vehicle about (s1, s2) = (pi/2, 0) (off its singular s1 + s2 = 0),
    // both joints driven: s1 = pi/2 + eps cos t, s2 = eps sin t; no speed of its own.
    let m = model("wheeled-snake");
    let p: HashMap<String, Rational> = m.defaults.clone().into_iter().collect();
    let gaits = [Gait::parse("s1 = cos(t)", &m.shapes).unwrap(), Gait::parse("s2 = sin(t)", &m.shapes).unwrap()];
    let right = OperatingAngle::atan2(&rational(1, 1), &rational(0, 1)).unwrap();
    let e =
        expand_general_gaits(&reduce_general_moving(&m).unwrap(), right, &gaits, 3, Some(&p), &mut |_, _| {}).unwrap();
    let text: String = e.quantities().iter().map(|(n, s)| series_text(n, &at_point(s, &p).unwrap())).collect();
    insta::assert_snapshot!(text);
}
