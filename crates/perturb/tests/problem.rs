//! One expansion problem (issue 30): the route is chosen in one place, the paper's route takes
//! the forward speed vx0 as its users give it, and a symbolic result names the factors of its
//! denominators that vanish where it is asked for — factors that really make it fail there.

use std::collections::HashMap;
use twistcar_algebra::{rational, AlgebraError, Rational};
use twistcar_model::ModelFile;
use twistcar_perturb::{
    at_point, conditions, expand, ExpansionAngle, ExpansionKind, Gait, Input, OperatingAngle, Problem, Route, Solution,
    TorqueMode,
};

const TWISTCAR: &str = include_str!("../../../models/twistcar.toml");
const SLEIGH: &str = include_str!("../../../models/sleigh-oscillator.toml");

fn model(text: &str) -> ModelFile {
    ModelFile::parse("test", text).unwrap()
}

fn point(values: &[(&str, Rational)]) -> HashMap<String, Rational> {
    values.iter().map(|(n, q)| (n.to_string(), q.clone())).collect()
}

#[test]
fn the_route_is_the_papers_only_for_the_sine_about_0_or_pi_on_a_model_of_its_form() {
    let mut p = Problem::new(model(TWISTCAR), Input::Angle, 2);
    assert_eq!(p.route(), Route::Paper);
    assert_eq!(p.speed_name(), "v0");
    p.operating_angle = ExpansionAngle::Exact(OperatingAngle::PI);
    assert_eq!(p.route(), Route::Paper);
    p.operating_angle = ExpansionAngle::Exact(OperatingAngle::parse("pi/2").unwrap());
    assert_eq!(p.route(), Route::General);
    p.operating_angle = ExpansionAngle::Exact(OperatingAngle::ZERO);
    p.waveforms = vec![Gait::sine("phi")];
    assert_eq!((p.route(), p.speed_name()), (Route::General, "vx0"));
    assert_eq!(Problem::new(model(SLEIGH), Input::Torque, 2).route(), Route::General);
}

#[test]
fn a_forward_speed_on_the_papers_route_is_converted_once_to_its_reduced_speed() {
    // At phi0 = 0 the twistcar's forward speed is vx = (1 - alpha) v: vx0 = 4/5 at alpha = 1/5 is v0 = 1.
    let mut p = Problem::new(model(TWISTCAR), Input::Angle, 3);
    p.point = Some(point(&[("alpha", rational(1, 5)), ("beta", rational(1, 2)), ("vx0", rational(4, 5))]));
    let plan = p.plan().unwrap();
    assert_eq!(plan.kind(), ExpansionKind::AngleAtParameters);
    assert_eq!(plan.point().unwrap()["v0"], rational(1, 1));
    let by_vx0 = plan.expand(&mut |_, _| {}).unwrap();
    p.point = Some(point(&[("alpha", rational(1, 5)), ("beta", rational(1, 2)), ("v0", rational(1, 1))]));
    let by_v0 = expand(&p, &mut |_, _| {}).unwrap();
    for ((n, a), (_, b)) in by_vx0.quantities().iter().zip(by_v0.quantities()) {
        assert_eq!(at_point(a, by_vx0.point.as_ref().unwrap()), at_point(b, by_v0.point.as_ref().unwrap()), "{n}");
    }
    p.point = Some(point(&[("alpha", rational(1, 5)), ("vx0", rational(4, 5))]));
    assert!(p.plan().unwrap_err().to_string().contains("give beta too"));
}

/// Every listed factor is one the series cannot be evaluated at: at a point on its zero set the
/// symbolic series divides by zero, while off it (and for the factors not listed) it evaluates.
#[test]
fn the_listed_conditions_are_where_the_symbolic_series_divide_by_zero() {
    let mut p = Problem::new(model(TWISTCAR), Input::Torque, 2);
    p.mode = TorqueMode::Full;
    let e = expand(&p, &mut |_, _| {}).unwrap();
    let coefficients = e
        .quantities()
        .into_iter()
        .flat_map(|(_, s)| s.coefficients().iter().flat_map(|c| c.terms().map(|(_, q)| q.clone())).collect::<Vec<_>>());
    let coefficients: Vec<_> = coefficients.collect();
    let listed = conditions(&coefficients, &p.model.domains, &["v0", "vx0"]);
    let factors: Vec<&str> = listed.iter().map(|c| c.factor.as_str()).collect();
    assert!(factors.contains(&"alpha - beta") && factors.contains(&"v0"), "{factors:?}");
    // The factor a point on its zero set is refused by, as evaluation names it.
    let vanishing_at = |values: &[(&str, Rational)]| {
        let at = point(values);
        e.quantities().iter().find_map(|(_, s)| match at_point(s, &at) {
            Err(AlgebraError::VanishingDenominator { factor }) => Some(factor),
            _ => None,
        })
    };
    let half = rational(1, 2);
    let on_alpha_beta = vanishing_at(&[("alpha", half.clone()), ("beta", half.clone()), ("v0", rational(1, 1))]);
    assert_eq!(on_alpha_beta.as_deref(), Some("alpha - beta"));
    let from_rest = vanishing_at(&[("alpha", rational(1, 5)), ("beta", half.clone()), ("v0", rational(0, 1))]);
    assert_eq!(from_rest.as_deref(), Some("v0"));
    assert_eq!(vanishing_at(&[("alpha", rational(1, 5)), ("beta", half), ("v0", rational(1, 1))]), None);
    // The angle input's denominators are powers of 1 - alpha: zero only on the domain's boundary.
    let angle = expand(&Problem::new(model(TWISTCAR), Input::Angle, 4), &mut |_, _| {}).unwrap();
    let coefficients: Vec<_> = angle
        .quantities()
        .into_iter()
        .flat_map(|(_, s)| s.coefficients().iter().flat_map(|c| c.terms().map(|(_, q)| q.clone())).collect::<Vec<_>>())
        .collect();
    assert!(conditions(&coefficients, &p.model.domains, &["v0"]).is_empty());
    assert!(matches!(angle.solution, Solution::Angle(_)));
}
