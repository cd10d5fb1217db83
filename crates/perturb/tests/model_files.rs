//! Vehicles as model files (issue 10): the physical series do not depend on how a model is
//! written — constraint rows recombined by an invertible T(phi), the mass matrix scaled — and
//! the inertia model tends to the paper's vehicle as its inertias vanish.

use std::collections::HashMap;
use twistcar_algebra::RationalFunction;
use twistcar_algebra::{rational, Rational};
use twistcar_model::{reduce, ModelFile, ReducedEquations};
use twistcar_perturb::{expand_angle, AngleExpansion, Configuration, Series};

const TWISTCAR: &str = include_str!("../../../models/twistcar.toml");
const INERTIA: &str = include_str!("../../../models/twistcar-inertia.toml");

fn reduced(text: &str) -> ReducedEquations {
    reduce(&ModelFile::parse("test", text).unwrap().to_body_frame().unwrap()).unwrap()
}

fn expansion(r: &ReducedEquations, c: Configuration) -> AngleExpansion {
    expand_angle(r, c, 4, &mut |_, _| {}).unwrap()
}

/// The physical series (not v, u: their scale is a choice of the reduction), in terms of the
/// initial forward speed vx0 = vx(0) rather than the reduced speed v0, whose scale is that choice
/// too.
fn physical(e: &AngleExpansion) -> Vec<(&'static str, Series)> {
    let v0 = RationalFunction::var("v0");
    let per_v0 = e.vx.coeff(0).at_zero().checked_div(&v0).unwrap();
    let v0_of_vx0 = RationalFunction::var("vx0").checked_div(&per_v0).unwrap();
    let in_vx0 = |s: &Series| s.map(|ts| ts.map(|c| c.substitute("v0", &v0_of_vx0).unwrap()));
    e.quantities()
        .into_iter()
        .filter(|(n, _)| ["theta", "vx", "vy", "phi", "tau"].contains(n))
        .map(|(n, s)| (n, in_vx0(s)))
        .collect()
}

#[test]
fn recombined_constraint_rows_give_the_same_motion() {
    // (r1, r2) -> (r1 + cos(phi) r2, 2 r2): T(phi) = [[1, cos phi], [0, 2]], det 2.
    let recombined = TWISTCAR.replace(
        "[\"0\", \"-1\", \"beta\", \"0\"],\n  [\"sin(phi)\", \"-cos(phi)\", \"alpha - (1 - beta)*cos(phi)\", \"alpha\"],",
        "[\"cos(phi)*sin(phi)\", \"-1 - cos(phi)^2\", \"beta + cos(phi)*(alpha - (1 - beta)*cos(phi))\", \"alpha*cos(phi)\"],\n  \
         [\"2*sin(phi)\", \"-2*cos(phi)\", \"2*(alpha - (1 - beta)*cos(phi))\", \"2*alpha\"],",
    );
    assert_ne!(recombined, TWISTCAR);
    for c in [Configuration::Zero, Configuration::Pi] {
        assert_eq!(physical(&expansion(&reduced(&recombined), c)), physical(&expansion(&reduced(TWISTCAR), c)));
    }
}

#[test]
fn a_scaled_mass_matrix_gives_the_same_motion_and_a_scaled_torque() {
    let scaled = TWISTCAR.replace(
        "[\"1\", \"0\", \"0\", \"0\"],\n  [\"0\", \"1\", \"0\", \"0\"],",
        "[\"3\", \"0\", \"0\", \"0\"],\n  [\"0\", \"3\", \"0\", \"0\"],",
    );
    assert_ne!(scaled, TWISTCAR);
    let (a, b) =
        (expansion(&reduced(&scaled), Configuration::Zero), expansion(&reduced(TWISTCAR), Configuration::Zero));
    let drop_tau = |v: Vec<(&'static str, Series)>| v.into_iter().filter(|(n, _)| *n != "tau").collect::<Vec<_>>();
    assert_eq!(drop_tau(physical(&a)), drop_tau(physical(&b)));
    let three = RationalFunction::constant(rational(3, 1));
    for k in 0..=4 {
        assert_eq!(a.tau.coeff(k), b.tau.coeff(k).mul_coefficient(&three), "eps^{k}");
    }
}

#[test]
fn with_the_inertias_at_zero_the_inertia_model_is_the_paper_vehicle() {
    let zero: HashMap<String, Rational> = ["ib", "mu", "jf"].iter().map(|n| (n.to_string(), rational(0, 1))).collect();
    let limit = reduced(INERTIA).at_parameters(&zero).unwrap();
    for c in [Configuration::Zero, Configuration::Pi] {
        let (a, b) = (expansion(&limit, c), expansion(&reduced(TWISTCAR), c));
        let all = |e: &AngleExpansion| e.quantities().into_iter().map(|(n, s)| (n, s.clone())).collect::<Vec<_>>();
        assert_eq!(all(&a), all(&b));
    }
}

/// The general reduction (any model: elimination of the constraints, projection of the body
/// equations) gives the paper's path's motion exactly, symbolically in the parameters and vx0.
#[test]
fn the_general_reduction_reproduces_the_twistcar_path_exactly() {
    use twistcar_model::reduce_general;
    use twistcar_perturb::expand_general_angle;
    for text in [TWISTCAR, INERTIA] {
        let file = ModelFile::parse("test", text).unwrap();
        let general = reduce_general(&file).unwrap();
        assert_eq!(general.free, ["vx"], "the forward speed is the momentum variable");
        for c in [Configuration::Zero, Configuration::Pi] {
            let old = physical(&expansion(&reduced(text), c));
            let new = expand_general_angle(&general, c, 4, &mut |_, _| {}).unwrap();
            // The torque too: the general reduction's k^T (M v' + B + D v) is the paper's tau.
            for (name, series) in old.iter() {
                let mine = match *name {
                    "vx" => &new.vx,
                    "vy" => &new.vy,
                    "theta" => &new.theta,
                    "phi" => &new.phi,
                    "tau" => &new.tau,
                    _ => unreachable!(),
                };
                for k in 0..=4 {
                    assert_eq!(mine.coeff(k), series.coeff(k), "{} {c:?} {name} at eps^{k}", file.name);
                }
            }
        }
    }
}

const SLEIGH: &str = include_str!("../../../models/sleigh-oscillator.toml");

fn sleigh_at_rest(text: &str) -> twistcar_perturb::GeneralExpansion {
    let general = twistcar_model::reduce_general(&ModelFile::parse("test", text).unwrap()).unwrap();
    let point: HashMap<String, Rational> =
        [("ib", (1, 12)), ("mp", (1, 4)), ("b", (1, 2)), ("r", (1, 4)), ("vx0", (0, 1))]
            .into_iter()
            .map(|(n, (p, q))| (n.to_string(), rational(p, q)))
            .collect();
    twistcar_perturb::expand_general_angle_at(&general, Configuration::Zero, 4, &point, &mut |_, _| {}).unwrap()
}

#[test]
fn the_sleighs_motion_does_not_depend_on_how_its_file_is_written() {
    let reference = sleigh_at_rest(SLEIGH);
    // The knife-edge row scaled by 2 + cos(psi) (never zero); M scaled by 3.
    let recombined =
        SLEIGH.replace(r#"constraints = [["0", "1", "0", "0"]]"#, r#"constraints = [["0", "2 + cos(psi)", "0", "0"]]"#);
    assert_ne!(recombined, SLEIGH);
    // Every mass entry "X" becomes "3*(X)".
    let (head, rest) = SLEIGH.split_once("mass = [").unwrap();
    let (block, tail) = rest.split_once("constraints").unwrap();
    let scaled_block: String = block
        .split('"')
        .enumerate()
        .map(|(i, part)| if i % 2 == 1 { format!("3*({part})") } else { part.to_string() })
        .collect::<Vec<_>>()
        .join("\"");
    let scaled = format!("{head}mass = [{scaled_block}constraints{tail}");
    assert!(scaled.contains("3*(1 + mp)"));
    for (what, text) in [("recombined", recombined), ("scaled", scaled)] {
        let e = sleigh_at_rest(&text);
        // The torque scales with the mass matrix and ignores how the constraints are written.
        let factor = RationalFunction::constant(rational(if what == "scaled" { 3 } else { 1 }, 1));
        for k in 0..=4 {
            assert_eq!(e.vx.coeff(k), reference.vx.coeff(k), "{what} vx eps^{k}");
            assert_eq!(e.theta.coeff(k), reference.theta.coeff(k), "{what} theta eps^{k}");
            assert_eq!(e.tau.coeff(k), reference.tau.coeff(k).mul_coefficient(&factor), "{what} tau eps^{k}");
        }
    }
    assert!(!reference.tau.coeff(1).is_empty());
    // At rest, driven: it drifts forward at eps^2 and turns at eps^1.
    assert!(!reference.vx.coeff(2).is_empty() && reference.vx.coeff(1).is_empty());
    assert!(!reference.theta.coeff(1).is_empty());
}

#[test]
fn decaying_directions_carry_their_transients_and_non_equilibria_are_refused() {
    use twistcar_model::reduce_general;
    use twistcar_perturb::expand_general_angle;
    // The sleigh moving at vx0: its turning decays at a rate proportional to vx0.
    let sleigh = reduce_general(&ModelFile::parse("s", SLEIGH).unwrap()).unwrap();
    let e = expand_general_angle(&sleigh, Configuration::Zero, 2, &mut |_, _| {}).unwrap();
    assert!(e.has_transients() && e.rates[0].variables().contains(&"vx0".to_string()), "{:?}", e.rates);
    assert!(e.rates[1].is_zero());
    // Damping with vx0 free: the base motion decelerates, so it is no equilibrium (at rest it is).
    let damped =
        reduce_general(&ModelFile::parse("d", include_str!("../../../models/twistcar-dissipative.toml")).unwrap())
            .unwrap();
    let err = expand_general_angle(&damped, Configuration::Zero, 2, &mut |_, _| {}).unwrap_err().to_string();
    assert!(err.contains("not a relative equilibrium") && err.contains("vx0=0"), "{err}");
}
