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
    // (26)'s legible terms and (29)'s four coefficients among them.
    assert_eq!(entries.len(), 21);
    let outcomes = twistcar::papercheck::check_torque(&entries).unwrap();
    // The linearization entries (4 matrix/forcing + eigenvalues) for both configurations.
    assert_eq!(outcomes.len(), 21 + 5);
    let differs: Vec<&str> = outcomes.iter().filter(|o| o.difference.is_some()).map(|o| o.id.as_str()).collect();
    assert_eq!(differs, ["eq23", "eq24", "eq29phi2", "eq31"]);
    for o in outcomes.iter().filter(|o| o.difference.is_some()) {
        assert!(o.evidence.as_deref().is_some_and(|e| e.contains("supports the engine")), "{}: {:?}", o.id, o.evidence);
    }
}
