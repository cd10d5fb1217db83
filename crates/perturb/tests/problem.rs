//! One expansion problem (issue 30): the route is chosen in one place, the paper's route takes
//! the forward speed vx0 as its users give it, and a symbolic result names the factors of its
//! denominators that vanish where it is asked for — factors that really make it fail there.

use std::collections::HashMap;
use twistcar_algebra::{rational, AlgebraError, Rational, Ring};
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

const INERTIA: &str = include_str!("../../../models/twistcar-inertia.toml");
const SLEIGH_DRAG: &str = include_str!("../../../models/sleigh-drag.toml");

fn steady_torque(text: &str, order: usize, at: Option<HashMap<String, Rational>>) -> twistcar_perturb::Expansion {
    let mut p = Problem::new(model(text), Input::Torque, order);
    p.point = at;
    expand(&p, &mut |_, _| {}).unwrap()
}

/// Issue 33: the steady torque series need no eigenvalue. The inertia twistcar's (u, phi) rates
/// are irrational, so the general reduction serves it (the paper's route has no closed form),
/// and it keeps the paper's speed v0 and steady convention: with its inertias at 0 it is the
/// paper's twistcar term for term, through two different reductions and solvers.
#[test]
fn the_inertia_twistcar_steady_torque_series_tend_to_the_papers_as_the_inertias_vanish() {
    let p = Problem::new(model(INERTIA), Input::Torque, 3);
    assert_eq!(p.route(), Route::Paper, "a model of the paper's form");
    assert_eq!(p.plan().unwrap().route(), Route::General, "its (u, phi) rates are irrational");
    let limit = point(&[
        ("alpha", rational(1, 5)),
        ("beta", rational(1, 2)),
        ("ib", rational(0, 1)),
        ("mu", rational(0, 1)),
        ("jf", rational(0, 1)),
        ("v0", rational(1, 1)),
    ]);
    let inertia = steady_torque(INERTIA, 3, Some(limit));
    assert_eq!(inertia.steady_convention(), Some(twistcar_perturb::SteadyConvention::NeutralStart));
    let paper_point = point(&[("alpha", rational(1, 5)), ("beta", rational(1, 2)), ("v0", rational(1, 1))]);
    let paper = steady_torque(TWISTCAR, 3, Some(paper_point));
    assert!(matches!(paper.solution, Solution::Torque(_)));
    let series = |e: &twistcar_perturb::Expansion| -> HashMap<String, String> {
        e.quantities().into_iter().map(|(n, s)| (n, format!("{s:?}"))).collect()
    };
    let (a, b) = (series(&inertia), series(&paper));
    for name in ["vx", "vy", "theta", "phi", "tau"] {
        assert_eq!(a[name], b[name], "{name}");
    }
    // Symbolically (order 2, five parameters and v0) too, in the paper's speed v0.
    let symbolic = steady_torque(INERTIA, 2, None);
    let vars: std::collections::BTreeSet<String> = symbolic
        .quantities()
        .iter()
        .flat_map(|(_, s)| {
            s.coefficients().iter().flat_map(|p| p.terms().flat_map(|(_, c)| c.variables())).collect::<Vec<_>>()
        })
        .collect();
    assert!(vars.contains("v0") && !vars.contains("vx0") && vars.contains("jf"), "{vars:?}");
}

/// A model of the general form whose rates are irrational symbolically (the sleigh with drag)
/// gets the transient-free solution at every point, even where its rates happen to be rational
/// (its defaults): one convention per model. There the full series exists too, and through ε²
/// the steady series differ from its settled part only in the constants of the neutral
/// directions (ψ, which no spring restores, and θ: the offsets the transients leave there).
#[test]
fn one_steady_convention_per_model_whatever_the_point() {
    let mut at: HashMap<String, Rational> = model(SLEIGH_DRAG).defaults.into_iter().collect();
    at.insert("vx0".into(), rational(0, 1));
    let steady = steady_torque(SLEIGH_DRAG, 3, Some(at.clone()));
    assert_eq!(steady.steady_convention(), Some(twistcar_perturb::SteadyConvention::NeutralStart));
    let mut p = Problem::new(model(SLEIGH_DRAG), Input::Torque, 3);
    p.point = Some(at);
    p.mode = TorqueMode::Full;
    let full = expand(&p, &mut |_, _| {}).unwrap();
    let settled = |s: &twistcar_perturb::Series, k: usize| s.coeff(k).without_exponentials();
    let mut offsets = 0;
    for ((name, a), (_, b)) in steady.quantities().into_iter().zip(full.quantities()) {
        // Through eps^2 (from eps^3 on a neutral offset also shifts the oscillation it drives).
        for k in 0..=2 {
            let difference = a.coeff(k).sub(&settled(b, k));
            assert!(
                difference.terms().all(|(key, _)| key.t_power == 0 && key.harmonic == 0),
                "{name}[{k}] differs by more than a constant: {difference}"
            );
            offsets += usize::from(!difference.is_zero());
        }
    }
    assert!(offsets > 0, "the two conventions differ in some neutral constant");
    // The sleigh itself (rational rates): the settled part of the full series, as before.
    let sleigh = steady_torque(SLEIGH, 2, None);
    assert_eq!(sleigh.steady_convention(), Some(twistcar_perturb::SteadyConvention::Settled));
}
