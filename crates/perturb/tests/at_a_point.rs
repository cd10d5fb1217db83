//! The angle expansion at a parameter point with the speed given, rebuilt from images modulo
//! word-sized primes (what `expand_angle_from` takes from order 16 on), against the symbolic expansion evaluated at that point:
//! the same number in every coefficient, both configurations, a negative and a zero speed, and
//! points whose numbers need few or many primes.

use std::collections::HashMap;
use twistcar_algebra::{rational, Rational};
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
        assert_eq!(fast.v, chosen.v, "expand_angle_from takes the modular route's result");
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
