//! The angle expansion at a parameter point with the speed given, rebuilt from images modulo
//! word-sized primes and in exact numbers over a base of denominator integers (what
//! `expand_angle_from` computes in), against the symbolic expansion evaluated at that point:
//! the same number in every coefficient, both configurations, a negative and a zero speed, and
//! points whose numbers need few or many primes.

use std::collections::HashMap;
use twistcar_algebra::{rational, Rational, Ring};
use twistcar_model::{reduce, ModelFile};
use twistcar_perturb::{at_point, expand_angle, expand_angle_from, expand_angle_modular, Configuration, V0};

const TWISTCAR: &str = include_str!("../../../models/twistcar.toml");

#[test]
fn the_expansion_at_a_point_is_the_symbolic_one_evaluated_there() {
    let reduced = reduce(&ModelFile::parse("twistcar", TWISTCAR).unwrap().to_body_frame().unwrap()).unwrap();
    let cases: [(Rational, Rational, Rational, Configuration, usize); 4] = [
        (rational(3, 11), rational(5, 13), rational(7, 4), Configuration::Zero, 18),
        (rational(1, 5), rational(1, 2), rational(-3, 1), Configuration::Pi, 17),
        (rational(1, 2), rational(1, 4), rational(0, 1), Configuration::Zero, 16),
        (rational(97, 101), rational(89, 1009), rational(1013, 7), Configuration::Zero, 20),
    ];
    // A reduction still in its parameters has no numbers to map: the route declines.
    assert!(expand_angle_modular(&reduced, Configuration::Zero, 16, &rational(1, 1)).is_none());
    for (alpha, beta, v0, config, order) in cases {
        let parameters: HashMap<String, Rational> =
            [("alpha".to_string(), alpha.clone()), ("beta".to_string(), beta.clone())].into();
        let mut point = parameters.clone();
        point.insert(V0.to_string(), v0.clone());
        let at = reduced.at_parameters(&parameters).unwrap();
        let fast = expand_angle_modular(&at, config, order, &v0).expect("the modular route serves a point");
        let chosen = expand_angle_from(&at, config, order, Some(&v0), &mut |_, _| {}).unwrap();
        assert_eq!(fast.v, chosen.v, "the modular route and the numbers' run agree");
        // Symbolic in v0 at the parameters, then evaluated: the exact arithmetic throughout.
        let exact = expand_angle(&at, config, order, &mut |_, _| {}).unwrap();
        for ((name, f), (_, e)) in fast.quantities().into_iter().zip(exact.quantities()) {
            let (f, e) = (at_point(f, &point).unwrap(), at_point(e, &point).unwrap());
            assert_eq!(f, e, "{name} at alpha = {alpha}, beta = {beta}, v0 = {v0}, order {order}");
            if name == "v" {
                assert!(f.coefficients().len() > order / 2, "v: the series is not trivially short");
            }
        }
    }
}

/// A parameter's name and value p/q.
type Value<'a> = (&'a str, (i64, i64));

const SLEIGH: &str = include_str!("../../../models/sleigh-oscillator.toml");
const INERTIA: &str = include_str!("../../../models/twistcar-inertia.toml");

/// A model at a point that gives every parameter and vx0 computes in exact numbers over a base
/// of denominator integers; with vx0 left symbolic it computes in rational functions (of vx0).
/// Evaluated at vx0, the second is the first, number for number: the sleigh's angle input (two
/// momenta) and the inertia twistcar's transient-free torque series.
#[test]
fn a_models_expansion_in_numbers_is_its_rational_one_evaluated_there() {
    use twistcar_perturb::{expand_general_angle_at, expand_general_steady, Drive, GeneralExpansion, InitialValues};
    let point = |pairs: &[Value]| -> HashMap<String, Rational> {
        pairs.iter().map(|(n, (p, q))| (n.to_string(), rational(*p, *q))).collect()
    };
    let sleigh = [("ib", (1, 12)), ("mp", (1, 4)), ("b", (1, 2)), ("r", (1, 4))];
    let inertia = [("alpha", (1, 3)), ("beta", (1, 2)), ("ib", (1, 10)), ("mu", (1, 10)), ("jf", (1, 10))];
    let cases: [(&str, &[Value], bool, usize); 2] = [(SLEIGH, &sleigh, false, 5), (INERTIA, &inertia, true, 3)];
    for (text, parameters, torque, order) in cases {
        let general = twistcar_model::reduce_general(&ModelFile::parse("test", text).unwrap()).unwrap();
        let expand = |at: &HashMap<String, Rational>| -> GeneralExpansion {
            if torque {
                let (drive, none) = (Drive::Torque(None), InitialValues::none());
                expand_general_steady(&general, Configuration::Zero, drive, order, Some(at), &none, &mut |_, _| {})
                    .unwrap()
            } else {
                expand_general_angle_at(&general, Configuration::Zero, order, at, &mut |_, _| {}).unwrap()
            }
        };
        let rational_functions = expand(&point(parameters));
        let mut everything = point(parameters);
        everything.insert("vx0".into(), rational(3, 2));
        let numbers = expand(&everything);
        let quantities =
            |e: &GeneralExpansion| [e.vx.clone(), e.vy.clone(), e.thetadot.clone(), e.theta.clone(), e.tau.clone()];
        for (k, (n, r)) in quantities(&numbers).iter().zip(quantities(&rational_functions)).enumerate() {
            let (n, r) = (at_point(n, &everything).unwrap(), at_point(&r, &everything).unwrap());
            assert_eq!(n, r, "quantity {k} of {}", general.model_name);
            if k == 0 {
                let orders = n.coefficients().iter().filter(|ts| !ts.is_zero()).count();
                assert!(
                    orders >= 2,
                    "vx of {}: {orders} nonzero orders, the series is trivially short",
                    general.model_name
                );
            }
        }
    }
}
