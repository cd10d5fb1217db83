//! Gaits s = s0 + ε g(t): exact laws the expansion must obey whatever g is, checked on the
//! twistcar's and the sleigh's general reductions.

use std::collections::HashMap;
use twistcar_algebra::{rational, Rational, Ring};
use twistcar_model::{reduce_general, ModelFile};
use twistcar_perturb::{expand_general_angle, expand_general_gait, expand_general_gait_at, Configuration, Gait};

fn model(name: &str) -> ModelFile {
    let path = format!("{}/../../models/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    ModelFile::parse(&path, &std::fs::read_to_string(&path).unwrap()).unwrap()
}

#[test]
fn the_sine_gait_is_todays_expansion_exactly() {
    let r = reduce_general(&model("twistcar")).unwrap();
    for c in [Configuration::Zero, Configuration::Pi] {
        let today = expand_general_angle(&r, c, 4, &mut |_, _| {}).unwrap();
        let gait =
            expand_general_gait(&r, c, &Gait::parse("phi = sin(t)", &r_shapes()).unwrap(), 4, &mut |_, _| {}).unwrap();
        assert_eq!((&gait.vx, &gait.vy, &gait.theta, &gait.phi), (&today.vx, &today.vy, &today.theta, &today.phi));
    }
}

fn r_shapes() -> Vec<String> {
    vec!["phi".into()]
}

#[test]
fn a_gait_scaled_by_two_scales_the_eps_k_term_by_two_to_the_k() {
    // s0 + ε (2g) is s0 + (2ε) g: every ε^k coefficient doubles k times, exactly.
    let r = reduce_general(&model("twistcar")).unwrap();
    let g = Gait::parse("phi = sin(t) + 1/3*sin(3*t)", &r_shapes()).unwrap();
    let g2 = Gait::parse("phi = 2*sin(t) + 2/3*sin(3*t)", &r_shapes()).unwrap();
    let one = expand_general_gait(&r, Configuration::Zero, &g, 4, &mut |_, _| {}).unwrap();
    let two = expand_general_gait(&r, Configuration::Zero, &g2, 4, &mut |_, _| {}).unwrap();
    for (a, b) in [(&one.vx, &two.vx), (&one.theta, &two.theta), (&one.vy, &two.vy)] {
        for k in 0..=4 {
            let scale = twistcar_algebra::RationalFunction::constant(rational(1 << k, 1));
            let scaled = a.coeff(k).map(|c| c.mul(&scale));
            assert_eq!(scaled, b.coeff(k), "eps^{k}");
        }
    }
}

#[test]
fn first_order_is_linear_in_the_gait() {
    // At order ε the motion is the linear response: the sum of the responses to each harmonic.
    let r = reduce_general(&model("sleigh-oscillator")).unwrap();
    let shapes = vec!["psi".to_string()];
    let point: HashMap<String, Rational> =
        [("ib", (1, 12)), ("mp", (1, 4)), ("b", (1, 2)), ("r", (1, 4)), ("vx0", (0, 1))]
            .into_iter()
            .map(|(n, (p, q))| (n.to_string(), rational(p, q)))
            .collect();
    let run = |text: &str| {
        expand_general_gait_at(&r, Configuration::Zero, &Gait::parse(text, &shapes).unwrap(), 2, &point, &mut |_, _| {})
            .unwrap()
    };
    let (a, b, ab) = (run("psi = sin(t)"), run("psi = cos(2*t)/2"), run("psi = sin(t) + cos(2*t)/2"));
    for (x, y, z) in [(&a.theta, &b.theta, &ab.theta), (&a.vy, &b.vy, &ab.vy), (&a.vx, &b.vx, &ab.vx)] {
        assert_eq!(x.coeff(1).add(&y.coeff(1)), z.coeff(1));
    }
    // and not at order ε² (the motion is nonlinear): the cross term is there.
    assert_ne!(a.vx.coeff(2).add(&b.vx.coeff(2)), ab.vx.coeff(2));
}

#[test]
fn a_gait_for_another_shape_is_refused() {
    let r = reduce_general(&model("twistcar")).unwrap();
    let g = Gait {
        shape: "psi".into(),
        waveform: twistcar_algebra::PoissonSeries::sin(1),
        triangles: vec![],
        squares: vec![],
    };
    let e = expand_general_gait(&r, Configuration::Zero, &g, 2, &mut |_, _| {}).unwrap_err().to_string();
    assert!(e.contains("drives psi") && e.contains("first shape, phi"), "{e}");
}

#[test]
fn the_eps2_quadratic_form_gives_every_gaits_mean_motion() {
    // Q is built from basis gaits and their pairwise sums; any other gait's mean motion, expanded
    // directly, must be x^T Q x exactly (the ε² response is quadratic in the gait).
    for (name, shape, point) in [
        ("twistcar", "phi", vec![("alpha", (1, 5)), ("beta", (1, 2)), ("vx0", (1, 1))]),
        ("twistcar", "phi", vec![("alpha", (3, 10)), ("beta", (3, 4)), ("vx0", (0, 1))]),
        (
            "sleigh-oscillator",
            "psi",
            vec![("ib", (1, 12)), ("mp", (1, 4)), ("b", (1, 2)), ("r", (1, 4)), ("vx0", (0, 1))],
        ),
        (
            "twistcar-dissipative",
            "phi",
            vec![("alpha", (1, 5)), ("beta", (1, 2)), ("cr", (1, 10)), ("cf", (1, 10)), ("vx0", (0, 1))],
        ),
    ] {
        let r = reduce_general(&model(name)).unwrap();
        let point: HashMap<String, Rational> =
            point.into_iter().map(|(n, (p, q))| (n.to_string(), rational(p, q))).collect();
        let form = twistcar_perturb::gait_quadratic_form(&r, Configuration::Zero, 2, Some(&point)).unwrap();
        let gait =
            Gait::parse(&format!("{shape} = 2/3*sin(t) - 1/5*cos(t) + 3/7*sin(2*t) + 1/2*cos(2*t)"), &[shape.into()])
                .unwrap();
        let x = form.coordinates(&gait).unwrap();
        let direct =
            expand_general_gait_at(&r, Configuration::Zero, &gait, 2, &point, &mut |_, _| {}).unwrap().steady();
        let secular = twistcar_algebra::PoissonKey::new(1, 0, twistcar_algebra::Trig::Cos);
        let forward = match form.measure {
            twistcar_perturb::MeanMeasure::Acceleration => direct.vx.coeff(2).coefficient(&secular),
            twistcar_perturb::MeanMeasure::Speed => {
                direct.vx.coeff(2).coefficient(&twistcar_algebra::PoissonKey::new(0, 0, twistcar_algebra::Trig::Cos))
            }
            twistcar_perturb::MeanMeasure::Velocity => panic!("{name} has a momentum: it is not kinematic"),
        };
        assert_eq!(form.value(&x, false), forward, "{name}: forward");
        assert_eq!(form.value(&x, true), direct.theta.coeff(2).coefficient(&secular), "{name}: turning");
        assert!(!forward.is_zero(), "{name}: the gait propels");
        let dissipative = name == "twistcar-dissipative";
        assert_eq!(form.measure == twistcar_perturb::MeanMeasure::Speed, dissipative, "{name}");
    }
}

#[test]
fn the_twistcars_eps2_form_snapshot() {
    // Symbolic in alpha, beta and vx0, gaits of two harmonics (reviewed: see docs/gaits.md).
    let r = reduce_general(&model("twistcar")).unwrap();
    let form = twistcar_perturb::gait_quadratic_form(&r, Configuration::Zero, 2, None).unwrap();
    insta::assert_snapshot!(form_text(&form));
}

/// The nonzero entries of a form's upper triangle, one per line.
fn form_text(form: &twistcar_perturb::GaitQuadraticForm) -> String {
    let names = form.basis_names();
    let mut text = format!("{} ({} of x^T Q x per eps^2)\n", form.shape, form.measure.name());
    for (label, q) in [("forward", &form.forward), ("turning", &form.turning)] {
        for (i, row) in q.iter().enumerate() {
            for (j, entry) in row.iter().enumerate().skip(i) {
                if !entry.is_zero() {
                    text.push_str(&format!("{label} [{}, {}] = {entry}\n", names[i], names[j]));
                }
            }
        }
    }
    text
}

#[test]
fn the_snakeboards_eps2_form_snapshot_and_its_drive_gait() {
    // Both shapes, symbolic in jb, jr, jw and vx0, two harmonics each (reviewed: docs/gaits.md).
    let file = model("snakeboard");
    let moving = twistcar_model::reduce_general_moving(&file).unwrap();
    let form =
        twistcar_perturb::gait_quadratic_form_shapes(&moving, Configuration::Zero, &file.shapes, 2, None).unwrap();
    insta::assert_snapshot!(form_text(&form));
    // psi = sin t, phi = sin(t + delta) = cos(delta) sin t + sin(delta) cos t: the mean forward
    // acceleration x^T Q x is (jr/2) cos(delta) (in phase drives it, a quarter period does not,
    // opposite phase backs it up), whatever jb, jw and vx0.
    let at = |c: i64, s: i64| {
        let x = [1, 0, 0, 0, c, s, 0, 0].map(|v| twistcar_algebra::rational(v, 1));
        form.value(&x, false)
    };
    let jr = twistcar_algebra::RationalFunction::var("jr");
    let half = twistcar_algebra::RationalFunction::constant(twistcar_algebra::rational(1, 2));
    assert_eq!(at(1, 0), jr.mul(&half));
    assert!(at(0, 1).is_zero());
    assert_eq!(at(-1, 0), jr.mul(&half).neg());
    // One shape alone does not propel it.
    let alone = |i: usize| {
        let mut x = [0; 8].map(|v| twistcar_algebra::rational(v, 1));
        x[i] = twistcar_algebra::rational(1, 1);
        form.value(&x, false)
    };
    assert!(alone(0).is_zero() && alone(4).is_zero());
}

mod fuzz {
    use proptest::prelude::*;
    use twistcar_perturb::Gait;

    const TOKENS: [&str; 22] = [
        "sin(",
        "cos(",
        "triangle(",
        "t",
        "2*t",
        "*",
        "/",
        "+",
        "-",
        "(",
        ")",
        "^",
        "3",
        "16",
        "17",
        "1000",
        "0.5",
        "99999999999999999999999",
        "é",
        " ",
        "0",
        ".",
    ];

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: std::env::var("FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(2000),
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// Token soup after "phi = ": a gait that prints back to itself, or a one-line error; never
        /// a panic, and never slow.
        #[test]
        fn gait_token_soup_never_crashes(tokens in prop::collection::vec(prop::sample::select(TOKENS.to_vec()), 0..24)) {
            exercise(&format!("phi = {}", tokens.concat()))?;
        }
    }

    /// A gait that prints back to itself, or a one-line error; never a panic, and never slow.
    fn exercise(text: &str) -> Result<(), TestCaseError> {
        let shapes = vec!["phi".to_string()];
        let start = std::time::Instant::now();
        match Gait::parse(text, &shapes) {
            Ok(g) => {
                let again = Gait::parse(&g.to_string(), &shapes).expect("printed gaits parse");
                prop_assert_eq!(again.waveform, g.waveform);
            }
            Err(e) => prop_assert!(!e.0.is_empty() && !e.0.contains('\n'), "{}", e.0),
        }
        prop_assert!(start.elapsed().as_secs_f64() < 2.0, "{} took {:?}", text, start.elapsed());
        Ok(())
    }

    /// The checked-in corpus (`tests/corpus/gaits.txt`: gaits that broke the parser or ran away
    /// before) through the same check, on every run.
    #[test]
    fn the_checked_in_corpus_replays() {
        let gaits: Vec<&str> = include_str!("corpus/gaits.txt").lines().filter(|l| !l.starts_with('#')).collect();
        assert!(gaits.len() >= 12, "the corpus lost its gaits: {}", gaits.len());
        for text in gaits {
            exercise(text).unwrap_or_else(|e| panic!("{text:?}: {e}"));
        }
    }
}

#[test]
fn the_torque_form_is_the_shape_form_seen_through_the_shapes_response() {
    // About phi0 = 0 the eps^2 mean motion under a torque is that of the shape motion it causes at
    // order eps (vx is even in phi, so phi's eps^2 part does not move it on average): with G the
    // torque-to-phi[1] map on the harmonics, Q_torque = G^T Q_shape G. Two expansions (the torque
    // input's and the shape input's), one law.
    let r = reduce_general(&model("twistcar")).unwrap();
    let point: HashMap<String, Rational> =
        [("alpha".to_string(), rational(1, 5)), ("beta".into(), rational(1, 2)), ("vx0".into(), rational(1, 1))].into();
    let shape = twistcar_perturb::gait_quadratic_form(&r, Configuration::Zero, 2, Some(&point)).unwrap();
    let torque = twistcar_perturb::torque_quadratic_form(&r, Configuration::Zero, 2, Some(&point)).unwrap();
    assert_eq!(torque.basis, shape.basis);
    let d = shape.basis.len();
    // Column j of G: the coordinates of the steady phi[1] under the torque basis_j.
    let mut columns: Vec<Vec<Rational>> = Vec::new();
    for j in 0..d {
        let tau =
            Gait { shape: "phi".into(), waveform: shape.basis_waveform(j), triangles: Vec::new(), squares: Vec::new() };
        let e = twistcar_perturb::expand_general_torque_gait(
            &r,
            Configuration::Zero,
            &tau,
            1,
            Some(&point),
            &mut |_, _| {},
        )
        .unwrap()
        .steady();
        let response = Gait {
            shape: "phi".into(),
            waveform: e.phi.coeff(1).map(|c| c.as_constant().unwrap()),
            triangles: Vec::new(),
            squares: Vec::new(),
        };
        columns.push(shape.coordinates(&response).expect("the response has the torque's harmonics"));
    }
    for i in 0..d {
        for j in 0..d {
            let mut seen = twistcar_algebra::RationalFunction::zero();
            for k in 0..d {
                for l in 0..d {
                    let w = twistcar_algebra::RationalFunction::constant(&columns[i][k] * &columns[j][l]);
                    seen = seen.add(&shape.forward[k][l].mul(&w));
                }
            }
            assert_eq!(torque.forward[i][j], seen, "forward [{i}][{j}]");
        }
    }
}
