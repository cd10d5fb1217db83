//! End to end: one problem for every command (issue 30): vx0 and `--s0` on every route, the
//! conditions a symbolic result holds under, and the steady series said to be transient-free.

mod common;
use common::{json, ok, refused, scratch};

#[test]
fn vx0_is_the_forward_speed_for_codegen_and_verify_on_the_papers_route_too() {
    let dir = std::env::temp_dir().join(format!("twistcar-problem-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    let module_at = |point: &str| {
        ok(&["codegen", "--model", "twistcar", "--lang", "python", "--order", "2", "--at", point, "--out", out]);
        std::fs::read_to_string(dir.join("twistcar_angle.py")).unwrap()
    };
    let module = module_at("alpha=1/5,beta=1/2,vx0=4/5");
    assert!(module.contains("at alpha = 1/5, beta = 1/2, v0 = 1, vx0 = 4/5"), "{}", &module[..300]);
    let by_v0 = module_at("alpha=1/5,beta=1/2,v0=1");
    // The same coefficients: the modules differ only in their title and command lines.
    let body = |m: &str| {
        m.lines().filter(|l| !l.contains("alpha = 1/5") && !l.contains("--at")).collect::<Vec<_>>().join("\n")
    };
    assert_eq!(body(&module), body(&by_v0));
    std::fs::remove_dir_all(&dir).unwrap();
    let report = ok(&["verify", "--model", "twistcar", "--at", "alpha=1/5,beta=1/2,vx0=4/5", "--orders", "1,2"]);
    assert!(report.contains("alpha=1/5,beta=1/2,v0=1 "), "{report}");
}

#[test]
fn s0_names_the_shape_whose_operating_angle_it_sets() {
    let by_name = ok(&["expand", "--model", "sleigh-oscillator", "--s0", "psi=pi/2", "--order", "1"]);
    assert_eq!(by_name, ok(&["expand", "--model", "sleigh-oscillator", "--phi0", "pi/2", "--order", "1"]));
    assert_eq!(ok(&["expand", "--s0", "phi=pi", "--order", "2"]), ok(&["expand", "--phi0", "pi", "--order", "2"]));
    refused(&["expand", "--model", "sleigh-oscillator", "--s0", "phi=0"], "--s0 phi: the model's shapes are psi");
    refused(
        &["expand", "--model", "snakeboard", "--s0", "phi=pi/2"],
        "--s0 phi: only the first shape, psi, has an operating angle other than 0 here",
    );
    refused(&["expand", "--s0", "phi=0", "--phi0", "0"], "cannot be used with");
    refused(&["expand", "--s0", "pi/2"], "give SHAPE=ANGLE");
    // gait and sweep take it too (their angles are exact: no symbolic one).
    let gait = ["gait", "--model", "wheeled-snake", "--harmonics", "1", "--format", "json"];
    let by_name = ok(&[&gait[..], &["--s0", "s1=pi/2"]].concat());
    assert_eq!(by_name, ok(&[&gait[..], &["--phi0", "pi/2"]].concat()));
    assert!(by_name.contains("\"mean_velocity_eps2\""), "{by_name}");
    refused(
        &["gait", "--model", "wheeled-snake", "--s0", "s2=pi/2"],
        "only the first shape, s1, has an operating angle",
    );
    refused(&["gait", "--s0", "phi=symbolic"], "--s0 phi=symbolic: a symbolic operating angle is expanded by");
    let sweep = ["sweep", "--model", "sleigh-oscillator", "--order", "2", "--eps", "0.1", "--t", "0:1:3"];
    let by_name = ok(&[&sweep[..], &["--s0", "psi=pi/2"]].concat());
    assert_eq!(by_name, ok(&[&sweep[..], &["--phi0", "pi/2"]].concat()));
    assert_ne!(by_name, ok(&sweep), "pi/2 is not the default operating angle 0");
    let builtin = ["sweep", "--eps", "0.1", "--t", "0:1:3"];
    assert_eq!(ok(&[&builtin[..], &["--s0", "phi=pi"]].concat()), ok(&[&builtin[..], &["--phi0", "pi"]].concat()));
    refused(&[&builtin[..], &["--s0", "psi=pi"]].concat(), "--s0 psi: the model's shapes are phi");
}

#[test]
fn symbolic_results_state_their_conditions_and_steady_ones_that_they_drop_transients() {
    let sleigh = json(&["expand", "--model", "sleigh-oscillator", "--order", "1", "--format", "json"]);
    assert_eq!(sleigh["conditions"], serde_json::json!([{"denominator_factor": "vx0", "vanishes": "at vx0 = 0"}]));
    assert_eq!(sleigh["transient_free"], true);
    let paper = json(&["expand", "--order", "4", "--format", "json"]);
    assert_eq!(paper["conditions"], serde_json::json!([]));
    assert!(paper.get("transient_free").is_none(), "the twistcar's angle input has no transients");
    let full = ok(&["expand", "--input", "torque", "--mode", "full", "--order", "2"]);
    assert!(full.contains("# conditions: ") && full.contains("alpha - beta = 0"), "{full}");
    assert!(!full.contains("# steady:"));
    let steady = json(&["expand", "--input", "torque", "--order", "2", "--format", "json"]);
    assert_eq!(steady["transient_free"], true);
    let at_point = json(&[
        "expand",
        "--input",
        "torque",
        "--mode",
        "full",
        "--order",
        "2",
        "--at",
        "alpha=1/5,beta=1/2,v0=1",
        "--format",
        "json",
    ]);
    assert_eq!(at_point["conditions"], serde_json::json!([]));
    let turning = ok(&["expand", "--phi0", "atan2(4, 3)", "--order", "2"]);
    assert!(turning.contains("3 - 5*alpha = 0"), "cos(phi0) = alpha: {turning}");
}

/// Issue 30's determinacy per input: the snakeboard with massless wheel platforms expands and
/// verifies under angle input (its series converge to the simulation at their predicted rates:
/// verify exits 0 only if every fitted slope agrees), and a torque on the massless axle is
/// refused by every command, naming it.
#[test]
fn the_massless_platform_snakeboard_expands_and_verifies_under_angle_input() {
    let dir = scratch("massless");
    let path = dir.join("massless.toml");
    let text = include_str!("../models/snakeboard.toml")
        .replace("\"jb + jr + 2*jw\"", "\"jb + jr\"")
        .replace("[\"0\", \"0\", \"0\", \"0\", \"2*jw\"]", "[\"0\", \"0\", \"0\", \"0\", \"0\"]");
    std::fs::write(&path, text).unwrap();
    let m = path.to_str().unwrap();
    let gaits = ["--gait", "psi = sin(t)", "--gait", "phi = sin(t)"];
    let point = "jb=1/3,jr=1/10,jw=1/100,vx0=1/2";
    let mut expand = vec!["expand", "--model", m, "--order", "2", "--at", point, "--format", "json"];
    expand.extend(gaits);
    let series = json(&expand);
    assert!(series["series"]["vx"].as_array().is_some_and(|t| !t.is_empty()));
    let mut verify = vec!["verify", "--model", m, "--at", point, "--orders", "1,2,3"];
    verify.extend(gaits);
    let report = ok(&verify);
    assert_eq!(report.matches(" yes").count(), 6, "{report}");
    let refusal = "a torque on phi leaves its acceleration undetermined";
    refused(&["expand", "--model", m, "--input", "torque", "--torque", "phi = sin(t)", "--order", "2"], refusal);
    refused(&["simulate", "--model", m, "--input", "torque", "--torque", "phi = sin(t)"], refusal);
    refused(&["gait", "--model", m, "--input", "torque"], refusal);
    // The rotor has inertia: a torque on it, the axles held, is expanded.
    ok(&["expand", "--model", m, "--input", "torque", "--order", "2", "--at", point]);
}

/// Generated modules document where they do not hold (issue 30 item 6): the sleigh's module says
/// that it is not defined at vx0 = 0, the twistcar's (no such factor) says nothing of the kind.
#[test]
fn generated_modules_state_their_conditions() {
    let dir = std::env::temp_dir().join(format!("twistcar-conditions-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    ok(&["codegen", "--model", "sleigh-oscillator", "--lang", "rust", "--order", "2", "--out", out]);
    let sleigh = std::fs::read_to_string(dir.join("sleigh_oscillator_angle.rs")).unwrap();
    let title = sleigh.lines().next().unwrap();
    assert!(title.contains("Not defined where vx0 = 0"), "{title}");
    ok(&["codegen", "--model", "twistcar", "--lang", "rust", "--order", "2", "--out", out]);
    let paper = std::fs::read_to_string(dir.join("twistcar_angle.rs")).unwrap();
    assert!(!paper.contains("Not defined where"), "{}", paper.lines().next().unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The two routes on one physical problem: the twistcar's torque input through the paper's
/// reduction (vx0 converted to its v0) and through the general one (the same torque given as a
/// waveform) have the same mean forward acceleration (the t term of vx at eps^2), exactly; and a
/// point of the parameters alone keeps the general series symbolic in vx0 (it was refused).
#[test]
fn both_routes_give_the_same_mean_acceleration_and_a_point_may_leave_the_speed_out() {
    let at = "alpha=1/5,beta=1/2,vx0=1/2";
    let paper = json(&["expand", "--input", "torque", "--order", "2", "--at", at, "--format", "json"]);
    let general = json(&[
        "expand",
        "--input",
        "torque",
        "--torque",
        "phi = sin(t)",
        "--order",
        "2",
        "--at",
        at,
        "--format",
        "json",
    ]);
    let secular = |doc: &serde_json::Value| -> Vec<String> {
        let terms = doc["series"]["vx"].as_array().unwrap();
        terms.iter().filter(|t| t["t"] == 1).map(|t| format!("{} {}", t["eps"], t["coeff"])).collect()
    };
    // 448/29 = (1 - alpha) a_v(vx0/(1 - alpha)) at vx0 = 1/2 with `average`'s (30)
    // a_v = 7000/((16 v^2 + 1)(64 v^2 + 25)) at alpha = 1/5, beta = 1/2 (worked by hand).
    assert_eq!(secular(&paper), ["2 \"448/29\""]);
    assert_eq!(secular(&paper), secular(&general));
    let symbolic = ok(&[
        "expand",
        "--model",
        "snakeboard",
        "--input",
        "torque",
        "--order",
        "2",
        "--at",
        "jb=1/3,jr=1/10,jw=1/100",
    ]);
    assert!(symbolic.contains("vx[0] = vx0"), "{symbolic}");
}

/// `average --model` (issue 30 item 5): a model of the paper's form takes the paper's averaging
/// in its own names (the twistcar with alpha, beta renamed a, b prints the same (30)-(31) with
/// the names replaced), a model of the general form its mean forward acceleration a(vbar), and a
/// model with two momentum variables is refused in one line.
#[test]
fn average_takes_a_model_in_its_own_names() {
    let dir = scratch("average");
    let path = dir.join("ab.toml");
    let renamed = include_str!("../models/twistcar.toml").replace("alpha", "a").replace("beta", "b");
    std::fs::write(&path, renamed).unwrap();
    let by_model = ok(&["average", "--model", path.to_str().unwrap()]);
    let expected = ok(&["average"]).replace("alpha", "a").replace("beta", "b");
    assert_eq!(by_model, expected);
    // The snakeboard's rotor alone, its axles held straight, turns the board without propelling
    // it: no mean forward acceleration at any speed, at order 2 and 4.
    let board = json(&["average", "--model", "snakeboard", "--at", "jb=1/3,jr=1/10,jw=1/100", "--format", "json"]);
    assert_eq!((board["a_v"].as_str(), board["a_v4"].as_str()), (Some("0"), Some("0")));
    assert_eq!(board["momenta"], serde_json::json!(["vx"]));
    refused(&["average", "--model", "sleigh-oscillator"], "leave 2 momentum variables (vx, thetadot)");
}
