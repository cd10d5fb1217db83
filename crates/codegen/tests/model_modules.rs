//! Modules generated from model files: the twistcar's file gives the built-in module's
//! coefficients exactly, and a point fixes values without changing the others.

use std::collections::HashMap;
use twistcar_algebra::{rational, Rational};
use twistcar_codegen::{Input, ModelSource, Source};
use twistcar_model::ModelFile;
use twistcar_perturb::Configuration;

fn model(name: &str) -> ModelFile {
    let path = format!("{}/../../models/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    ModelFile::parse(&path, &std::fs::read_to_string(&path).unwrap()).unwrap()
}

/// The paper form's reduction of a model file (what the built-in modules expand).
fn paper_form(file: &ModelFile) -> twistcar_model::ReducedEquations {
    twistcar_model::reduce(&file.to_body_frame().unwrap()).unwrap()
}

#[test]
fn the_twistcar_file_gives_the_built_in_modules_coefficients() {
    let file = model("twistcar");
    for configuration in [Configuration::Zero, Configuration::Pi] {
        let built_in =
            Source { input: Input::Angle, configuration, order: 4 }.module(&paper_form(&file), "test").unwrap();
        let source = ModelSource {
            model: &file,
            operating_angle: configuration.into(),
            order: 4,
            full: false,
            point: HashMap::new(),
            gaits: Vec::new(),
            torque: false,
            torques: vec![],
        };
        let from_file = source.module("test").unwrap();
        assert_eq!(from_file.parameters, built_in.parameters);
        assert_eq!(from_file.factors, built_in.factors);
        assert_eq!(from_file.coefficients, built_in.coefficients);
        // The same series under the same names; only the descriptions say "driven shape".
        for (a, b) in from_file.quantities.iter().zip(&built_in.quantities) {
            assert_eq!((&a.name, &a.latex, &a.terms), (&b.name, &b.latex, &b.terms));
        }
        assert_eq!(from_file.quantities.len(), built_in.quantities.len());
        assert_eq!(
            from_file.name,
            if configuration == Configuration::Zero { "twistcar_angle" } else { "twistcar_angle_pi" }
        );
    }
}

#[test]
fn the_twistcar_files_torque_modules_are_the_built_in_ones() {
    let file = model("twistcar");
    for (input, full) in [(Input::TorqueSteady, false), (Input::TorqueFull, true)] {
        let built_in =
            Source { input, configuration: Configuration::Zero, order: 3 }.module(&paper_form(&file), "test").unwrap();
        let source = ModelSource {
            model: &file,
            operating_angle: Configuration::Zero.into(),
            order: 3,
            full,
            point: HashMap::new(),
            gaits: Vec::new(),
            torque: true,
            torques: vec![],
        };
        let from_file = source.module("test").unwrap();
        assert_eq!(from_file.parameters, built_in.parameters);
        assert_eq!(from_file.factors, built_in.factors);
        assert_eq!(from_file.coefficients, built_in.coefficients);
        for (a, b) in from_file.quantities.iter().zip(&built_in.quantities) {
            assert_eq!((&a.name, &a.latex, &a.terms), (&b.name, &b.latex, &b.terms));
        }
        assert_eq!(from_file.name, if full { "twistcar_torque_full" } else { "twistcar_torque" });
    }
}

#[test]
fn a_point_fixes_its_values_and_leaves_the_other_arguments_symbolic() {
    let file = model("twistcar-inertia");
    let symbolic = ModelSource {
        model: &file,
        operating_angle: Configuration::Zero.into(),
        order: 2,
        full: false,
        point: HashMap::new(),
        gaits: Vec::new(),
        torque: false,
        torques: vec![],
    };
    let all = symbolic.module("test").unwrap();
    assert_eq!(all.parameters, ["alpha", "beta", "ib", "mu", "jf", "v0"]);
    let point: HashMap<String, Rational> =
        [("ib".to_string(), rational(1, 20)), ("v0".to_string(), rational(1, 1))].into_iter().collect();
    let fixed = ModelSource { point: point.clone(), ..symbolic.clone() }.module("test").unwrap();
    assert_eq!(fixed.parameters, ["alpha", "beta", "mu", "jf"]);
    assert!(fixed.title.contains("at ib = 1/20, v0 = 1"), "{}", fixed.title);
    // Every coefficient is the symbolic one at the point (zero ones dropped).
    let values: HashMap<&str, _> = all.coefficients.iter().map(|c| (c.name.as_str(), &c.value)).collect();
    for c in &fixed.coefficients {
        assert_eq!(values[c.name.as_str()].partial_eval(&point).unwrap(), c.value, "{}", c.name);
    }
    assert!(!fixed.coefficients.is_empty());
    // An unknown name is refused, naming the model's.
    let bad: HashMap<String, Rational> = [("gamma".to_string(), rational(1, 2))].into_iter().collect();
    let e = ModelSource { point: bad, ..symbolic }.module("test").unwrap_err().0;
    assert!(e.contains("no parameter gamma") && e.contains("alpha, beta, ib, mu, jf, and v0"), "{e}");
}
