//! docs/paper-check.md is what `twistcar paper-check` prints now (regenerate and diff).

use std::process::Command;

#[test]
fn committed_paper_check_is_up_to_date() {
    let out = Command::new(env!("CARGO_BIN_EXE_twistcar")).arg("paper-check").output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let now = String::from_utf8(out.stdout).unwrap();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/paper-check.md");
    let committed = std::fs::read_to_string(path).expect("docs/paper-check.md exists");
    assert!(
        now == committed,
        "docs/paper-check.md is out of date: run `cargo run --release -- paper-check > docs/paper-check.md` and review the diff"
    );
}

#[test]
fn every_transcribed_formula_parses_and_is_judged() {
    let entries = twistcar::papercheck::parse_entries(twistcar::papercheck::SECTION_3_1).unwrap();
    assert_eq!(entries.len(), 8);
    let outcomes = twistcar::papercheck::check(&entries).unwrap();
    // Two configurations, the optima only for the roller racer.
    assert_eq!(outcomes.len(), 2 * 8 - 2);
    for o in outcomes.iter().filter(|o| o.difference.is_some()) {
        assert!(o.evidence.as_deref().is_some_and(|e| e.contains("supports")), "{} lacks a verdict", o.id);
    }
}

#[test]
fn sections_3_2_and_3_3_are_judged_and_differences_decided_by_integration() {
    let entries = twistcar::papercheck::parse_entries(twistcar::papercheck::SECTION_3_2).unwrap();
    // (26)'s legible terms, its form's start and (29)'s four coefficients among them.
    assert_eq!(entries.len(), 22);
    let outcomes = twistcar::papercheck::check_torque(&entries).unwrap();
    // The linearization entries (4 matrix/forcing + eigenvalues) for both configurations.
    assert_eq!(outcomes.len(), 22 + 5);
    let differs: Vec<&str> = outcomes.iter().filter(|o| o.difference.is_some()).map(|o| o.id.as_str()).collect();
    // (26)'s printed c_x (cos 2t - 1) makes v_x's eps^2 part vanish at t = 0, which the v(0) = v0
    // it is derived from does not give: two runs from the two starts decide (each form errs like
    // eps^4 from its own start and like eps^2 from the other's).
    assert_eq!(differs, ["eq23", "eq24", "eq26start", "eq29phi2", "eq31"]);
    let start = outcomes.iter().find(|o| o.id == "eq26start").and_then(|o| o.evidence.clone()).unwrap();
    assert!(start.contains("the printed (26) is the run from v_x(0) = (1 - alpha) v0"), "{start}");
    for o in outcomes.iter().filter(|o| o.difference.is_some()) {
        assert!(o.evidence.as_deref().is_some_and(|e| e.contains("supports the engine")), "{}: {:?}", o.id, o.evidence);
    }
}
