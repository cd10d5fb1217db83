//! Model files: the shipped twistcar reduces to exactly the paper's equations (written out here), B
//! derived from M is the paper's, and every malformed file is refused by key, row and column.

use twistcar_algebra::rational;
use twistcar_model::{reduce, BodyFrameModel, ModelFile, ParameterDomain, ShapeFunction};

const TWISTCAR: &str = include_str!("../../../models/twistcar.toml");
const INERTIA: &str = include_str!("../../../models/twistcar-inertia.toml");

/// The paper's twistcar written out here, independently of the file: unit point mass at **p**,
/// constraints (5), M_b = diag(1, 1, 0, 0), B_b = (−θ̇ v_y, θ̇ v_x, 0, 0), E = (0, 0, 0, 1)ᵀ (the
/// steering torque acts on φ only).
fn paper_twistcar() -> BodyFrameModel {
    let f = |text: &str| ShapeFunction::parse(text).expect("the twistcar's entries parse");
    let z = || f("0");
    BodyFrameModel {
        name: "twistcar".into(),
        parameters: vec!["alpha".into(), "beta".into()],
        constraints: [
            [z(), f("-1"), f("beta"), z()],
            [f("sin_phi"), f("-cos_phi"), f("alpha - (1 - beta)*cos_phi"), f("alpha")],
        ],
        mass: [[f("1"), z(), z(), z()], [z(), f("1"), z(), z()], [z(), z(), z(), z()], [z(), z(), z(), z()]],
        velocity_terms: [f("-thetadot*vy"), f("thetadot*vx"), z(), z()],
        forcing: [z(), z(), z(), f("1")],
        domains: vec![
            ParameterDomain {
                name: "alpha".into(),
                lower: Some((rational(0, 1), false)),
                upper: Some((rational(1, 1), false)),
                meaning: "alpha = l3/(l1 + l2); alpha = 1 makes the vehicle singular".into(),
            },
            ParameterDomain {
                name: "beta".into(),
                lower: Some((rational(0, 1), false)),
                upper: Some((rational(1, 1), true)),
                meaning: "beta = l1/(l1 + l2)".into(),
            },
        ],
    }
}

fn table(r: &twistcar_model::ReducedEquations) -> Vec<String> {
    r.table().iter().map(|(name, f)| format!("{name} = {f}")).collect()
}

#[test]
fn the_twistcar_file_reduces_to_the_papers_model_bit_for_bit() {
    let file = ModelFile::parse("twistcar.toml", TWISTCAR).unwrap();
    let (b, same) = file.velocity_terms_used();
    assert_eq!(same, None);
    let b: Vec<String> = b.iter().map(ToString::to_string).collect();
    assert_eq!(b, ["-thetadot*vy", "thetadot*vx", "0", "0"], "Euler-Poincare B for M = diag(1, 1, 0, 0)");
    let from_file = reduce(&file.to_body_frame().unwrap()).unwrap();
    let built_in = reduce(&paper_twistcar()).unwrap();
    let shipped = reduce(&twistcar_shipped::twistcar()).unwrap();
    assert_eq!(table(&shipped), table(&built_in), "what the shipped crate hands out");
    assert_eq!(table(&from_file), table(&built_in));
    assert_eq!(from_file.big_f, built_in.big_f);
    assert_eq!(from_file.big_g, built_in.big_g);
    assert_eq!(file.defaults["alpha"].to_string(), "1/5");
}

#[test]
fn the_twistcar_file_states_the_papers_domains() {
    let file = ModelFile::parse("twistcar.toml", TWISTCAR).unwrap();
    assert_eq!(file.domains, paper_twistcar().domains, "intervals and meanings");
    let texts = |d: &[twistcar_model::ParameterDomain]| d.iter().map(ToString::to_string).collect::<Vec<_>>();
    assert_eq!(texts(&reduce(&file.to_body_frame().unwrap()).unwrap().domains), ["0 < alpha < 1", "0 < beta <= 1"]);
}

#[test]
fn bad_domains_are_refused_by_key() {
    for (edit, says) in [
        ("gamma = \"0 < gamma\"", "domains.gamma: 'gamma' is not a declared parameter"),
        ("alpha = \"0 < beta < 1\"", "domains.alpha: '0 < beta < 1': write the interval"),
        ("alpha = { intervl = \"0 < alpha\" }", "domains.alpha: unknown key 'intervl'"),
        ("alpha = 3", "domains.alpha: must be a string"),
        ("alpha = \"1 < alpha < 0\"", "domains.alpha: '1 < alpha < 0' holds no value"),
        ("alpha = \"alpha > 1/2\"", "defaults.alpha: alpha = 1/5 is outside the model's domain: need 1/2 < alpha"),
    ] {
        let line = TWISTCAR.lines().find(|l| l.starts_with("alpha = { interval")).unwrap();
        let text = TWISTCAR.replace(line, edit);
        assert_ne!(text, TWISTCAR);
        let e = ModelFile::parse("t.toml", &text).unwrap_err().to_string();
        assert!(e.contains(says), "{edit}: {e}");
    }
}

#[test]
fn a_given_velocity_term_is_compared_with_the_derived_one() {
    let with_b = TWISTCAR
        .replace("[defaults]", "velocity_terms = [\"-thetadot*vy\", \"thetadot*vx\", \"0\", \"0\"]\n[defaults]");
    assert_eq!(ModelFile::parse("b.toml", &with_b).unwrap().velocity_terms_used().1, Some(true));
    let wrong =
        TWISTCAR.replace("[defaults]", "velocity_terms = [\"thetadot*vy\", \"thetadot*vx\", \"0\", \"0\"]\n[defaults]");
    assert_eq!(ModelFile::parse("b.toml", &wrong).unwrap().velocity_terms_used().1, Some(false));
}

#[test]
fn the_inertia_model_loads_and_reduces() {
    let file = ModelFile::parse("twistcar-inertia.toml", INERTIA).unwrap();
    assert_eq!(file.parameters, ["alpha", "beta", "ib", "mu", "jf"]);
    let r = reduce(&file.to_body_frame().unwrap()).unwrap();
    assert!(!r.big_f.is_zero());
    // The phidot row of B: the link's reaction to the body's rotation, nonzero with mu > 0.
    let (b, _) = file.velocity_terms_used();
    assert!(b[3].to_string().contains("mu"), "{}", b[3]);
}

fn refused(text: &str, says: &str) {
    let e = ModelFile::parse("bad.toml", text).expect_err(says).to_string();
    assert!(e.starts_with("bad.toml: ") && e.contains(says), "want '{says}', got: {e}");
}

#[test]
fn malformed_files_are_refused_by_place() {
    refused("name = ", "");
    refused(&TWISTCAR.replace("shapes = [\"phi\"]", "shapes = [\"phi\"]\ncolour = \"red\""), "unknown field `colour`");
    refused(
        &TWISTCAR.replace("[\"0\", \"-1\", \"beta\", \"0\"]", "[\"0\", \"-1\", \"beta\"]"),
        "constraints, row 1: has 3 entries, need n = 3 + 1 = 4",
    );
    refused(
        &TWISTCAR.replace("[\"0\", \"1\", \"0\", \"0\"],", "[\"0\", \"1\", \"2\", \"0\"],"),
        "mass, row 2, column 3: is not symmetric",
    );
    refused(
        &TWISTCAR.replace("\"alpha - (1 - beta)*cos(phi)\"", "\"gamma - (1 - beta)*cos(phi)\""),
        "constraints, row 2, column 3: unknown name 'gamma'",
    );
    refused(
        &TWISTCAR.replace("\"alpha - (1 - beta)*cos(phi)\"", "\"alpha - (1 - beta*cos(phi)\""),
        "constraints, row 2, column 3: unbalanced parentheses",
    );
    refused(
        &TWISTCAR.replace("\"alpha - (1 - beta)*cos(phi)\"", "\"cos(alpha)\""),
        "cos() takes a shape angle, one of: phi",
    );
    refused(&TWISTCAR.replace("\"alpha - (1 - beta)*cos(phi)\"", "\"tan(phi)\""), "unknown function 'tan'");
    refused(
        &TWISTCAR.replace(
            "[\"0\", \"-1\", \"beta\", \"0\"]",
            "[\"sin(phi)\", \"-cos(phi)\", \"alpha - (1 - beta)*cos(phi)\", \"alpha\"]",
        ),
        "rank < 2",
    );
    // No mass at all: the body's free direction has no inertia (refused whatever drives it).
    refused(
        &TWISTCAR
            .replace("[\"1\", \"0\", \"0\", \"0\"]", "[\"0\", \"0\", \"0\", \"0\"]")
            .replace("[\"0\", \"1\", \"0\", \"0\"]", "[\"0\", \"0\", \"0\", \"0\"]"),
        "accelerations are not determined",
    );
    refused(
        &TWISTCAR.replace("parameters = [\"alpha\", \"beta\"]", "parameters = [\"alpha\", \"vx\"]"),
        "'vx' is reserved",
    );
    refused(
        &TWISTCAR.replace("parameters = [\"alpha\", \"beta\"]", "parameters = [\"alpha\", \"alpha\"]"),
        "declared twice",
    );
    refused(&TWISTCAR.replace("shapes = [\"phi\"]", "shapes = []"), "needs at least one shape");
    refused(
        &TWISTCAR.replace("beta = \"1/2\"", "gamma = \"1/2\""),
        "defaults.gamma: 'gamma' is not a declared parameter",
    );
    refused(&TWISTCAR.replace("\"0\", \"-1\", \"beta\"", "0, \"-1\", \"beta\""), "invalid type");
    refused(
        &TWISTCAR.replace("\"alpha\"]", &format!("\"{}alpha{}\"]", "(".repeat(5000), ")".repeat(5000))),
        "nested deeper than",
    );
    refused(&TWISTCAR.replace("\"alpha\"]", "\"(alpha+beta+cos(phi)+sin(phi))^200\"]"), "too large to compute here");
}

#[test]
fn models_the_reduction_cannot_take_yet_say_so() {
    let two_shapes = "name = \"x\"\nparameters = []\nshapes = [\"a\", \"b\"]\n\
        mass = [[\"1\",\"0\",\"0\",\"0\",\"0\"],[\"0\",\"1\",\"0\",\"0\",\"0\"],[\"0\",\"0\",\"1\",\"0\",\"0\"],[\"0\",\"0\",\"0\",\"1\",\"0\"],[\"0\",\"0\",\"0\",\"0\",\"1\"]]\n\
        constraints = [[\"0\",\"1\",\"0\",\"0\",\"0\"]]\n";
    let m = ModelFile::parse("two.toml", two_shapes).unwrap();
    assert_eq!(m.velocity_names(), ["vx", "vy", "thetadot", "adot", "bdot"]);
    let e = m.to_body_frame().unwrap_err().to_string();
    assert!(e.contains("2 shape(s) and 1 constraint(s)"), "{e}");
}

mod fuzz {
    use proptest::prelude::*;
    use twistcar_model::ModelFile;

    const TWISTCAR: &str = include_str!("../../../models/twistcar.toml");
    const FRAGMENTS: [&str; 21] = [
        "\"",
        "[",
        "]",
        ",",
        "=",
        "\n",
        "#",
        "cos(phi)",
        "sin(",
        "alpha",
        "1/0",
        "^",
        "(",
        ")",
        "-",
        "0",
        "1e400",
        "é",
        "shapes",
        "\"\"",
        "/(2 + cos(phi))",
    ];

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: std::env::var("FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(500),
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// Corrupted model files load or are refused with a message naming the file; never a panic.
        #[test]
        fn corrupted_model_files_never_crash(
            edits in prop::collection::vec((any::<prop::sample::Index>(), 0usize..4, prop::sample::select(FRAGMENTS.to_vec())), 1..6)
        ) {
            let mut text: Vec<char> = TWISTCAR.chars().collect();
            for (at, cut, insert) in edits {
                let i = at.index(text.len() + 1);
                let end = (i + cut).min(text.len());
                text.splice(i..end, insert.chars());
            }
            let text: String = text.into_iter().collect();
            exercise("fuzz.toml", &text)?;
        }
    }

    /// A model (then reduced both ways within 20 s) or an error naming the file; never a panic.
    fn exercise(name: &str, text: &str) -> Result<(), TestCaseError> {
        match ModelFile::parse(name, text) {
            Ok(m) => {
                // Reduce only what differs from the original (an edit in a comment changes
                // nothing, and a reduction costs a second in a debug build).
                let original = ModelFile::parse("original", TWISTCAR).unwrap();
                let key = |m: &ModelFile| format!("{:?}{:?}{:?}{:?}", m.parameters, m.mass, m.constraints, m.damping);
                if key(&m) != key(&original) {
                    let start = std::time::Instant::now();
                    let _ = m.to_body_frame().map(|b| twistcar_model::reduce(&b));
                    let _ = twistcar_model::reduce_general(&m);
                    // Never a hang: a reduction takes milliseconds (a second unoptimized).
                    let took = start.elapsed().as_secs_f64();
                    prop_assert!(took < 20.0, "reducing took {took:.1} s: {name}");
                }
            }
            Err(e) => prop_assert!(e.to_string().starts_with(&format!("{name}: ")), "{e}"),
        }
        Ok(())
    }

    /// The checked-in corpus (`tests/corpus/*.toml`: model files that panicked, ran away or were
    /// accepted wrongly before) through the same check, on every run.
    #[test]
    fn the_checked_in_corpus_replays() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus");
        let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
        files.sort();
        assert!(files.len() >= 7, "the corpus lost its files: {}", files.len());
        for path in files {
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            let text = std::fs::read_to_string(&path).unwrap();
            exercise(&name, &text).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}

#[test]
fn entries_too_large_for_a_model_are_refused_by_place() {
    // Found by the fuzz harness: a 4,001-digit mass entry made the reduction take 30 s.
    let huge = TWISTCAR.replacen(r#"["0", "0", "0", "0"],"#, r#"["0", "0", "1e4000", "0"],"#, 1);
    assert_ne!(huge, TWISTCAR);
    let err = ModelFile::parse("huge.toml", &huge).unwrap_err().to_string();
    assert!(err.contains("mass, row 3, column 3") && err.contains("4001-digit number"), "{err}");
    let steep = TWISTCAR.replacen(r#""alpha - (1 - beta)*cos(phi)""#, r#""cos(phi)^40""#, 1);
    let err = ModelFile::parse("steep.toml", &steep).unwrap_err().to_string();
    assert!(err.contains("degree 40 in cos_phi"), "{err}");
}

#[test]
fn every_shipped_model_file_loads() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models");
    let mut names = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let m = ModelFile::parse(&path.display().to_string(), &text).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(path.file_stem().unwrap().to_str().unwrap(), m.name, "file named after its model");
        assert!(m.parameters.iter().all(|p| m.defaults.contains_key(p)), "{}: defaults for every parameter", m.name);
        names.push(m.name);
    }
    names.sort();
    assert_eq!(
        names,
        [
            "sleigh-drag",
            "sleigh-oscillator",
            "snakeboard",
            "twistcar",
            "twistcar-dissipative",
            "twistcar-inertia",
            "wheeled-snake"
        ]
    );
    let mut shipped: Vec<&str> = twistcar_shipped::names().collect();
    shipped.sort();
    assert_eq!(names, shipped, "every file under models/ is shipped, and only those");
}

/// The snakeboard with massless wheel platforms (no inertia in the axle direction phi, a standard
/// simplification): its accelerations are determined when phi is prescribed, so it loads; only a
/// torque on phi is refused, naming it, while a torque on the rotor psi (phi held) is not.
#[test]
fn a_shape_without_inertia_loads_and_only_a_torque_on_it_is_refused() {
    let massless = include_str!("../../../models/snakeboard.toml")
        .replace("\"jb + jr + 2*jw\"", "\"jb + jr\"")
        .replace("[\"0\", \"0\", \"0\", \"0\", \"2*jw\"]", "[\"0\", \"0\", \"0\", \"0\", \"0\"]");
    assert_ne!(massless, include_str!("../../../models/snakeboard.toml"), "the replacements applied");
    let model = ModelFile::parse("massless", &massless).unwrap();
    let refusal = model.check_torque_determined(&["phi".into()]).unwrap_err();
    assert_eq!(refusal, twistcar_model::UndeterminedTorque::Shape("phi".into()));
    assert!(refusal.to_string().starts_with("a torque on phi leaves its acceleration undetermined"), "{refusal}");
    let both = model.check_torque_determined(&["psi".into(), "phi".into()]).unwrap_err();
    assert_eq!(both, twistcar_model::UndeterminedTorque::Shape("phi".into()), "the shape without inertia is named");
    assert_eq!(model.check_torque_determined(&["psi".into()]), Ok(()));
    let shipped = ModelFile::parse("snakeboard", include_str!("../../../models/snakeboard.toml")).unwrap();
    assert_eq!(shipped.check_torque_determined(&["psi".into(), "phi".into()]), Ok(()));
}
