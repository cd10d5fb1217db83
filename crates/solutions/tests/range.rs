//! The modules say, once per process and on stderr, when they are evaluated outside their
//! series' range, and `set_range_warnings(false)` silences them. stderr is the process's, so
//! each case runs this test binary again as a child and reads what it printed.

use std::process::Command;
use twistcar_solutions::torque_full_tc;

/// The child's work: evaluate the full torque series (alpha = 0.2, beta = 0.5, v0 = 1) at the
/// points the parent passes, twice, the warnings on or off.
#[test]
#[ignore = "the child process of a_series_out_of_its_range_is_said_once_and_can_be_silenced"]
fn child() {
    let points = std::env::var("TWISTCAR_RANGE_CHILD").expect("run as the child of the test below");
    torque_full_tc::set_range_warnings(std::env::var("TWISTCAR_RANGE_WARNINGS").as_deref() != Ok("0"));
    let k = torque_full_tc::coefficients(0.2, 0.5, 1.0).unwrap();
    let values: Vec<f64> = points.split(';').flat_map(|p| p.split(',').map(|x| x.parse::<f64>().unwrap())).collect();
    for _ in 0..2 {
        for p in values.chunks(2) {
            let (eps, t) = (p[0], p[1]);
            std::hint::black_box([k.vx(eps, t), k.vy(eps, t), k.theta(eps, t), k.phi(eps, t)]);
        }
    }
}

/// The child's stderr for these points.
fn stderr_of(points: &str, warnings: bool) -> String {
    let out = Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "child", "--ignored", "--nocapture", "--test-threads", "1"])
        .env("TWISTCAR_RANGE_CHILD", points)
        .env("TWISTCAR_RANGE_WARNINGS", if warnings { "1" } else { "0" })
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stderr).unwrap()
}

#[test]
fn a_series_out_of_its_range_is_said_once_and_can_be_silenced() {
    let inside = "0.01,0.5;0.05,2";
    assert_eq!(stderr_of(inside, true).matches("outside their range").count(), 0);
    let err = stderr_of(&format!("{inside};0.1,1000000;0.3,5"), true);
    assert_eq!(err.matches("outside their range").count(), 1, "{err}");
    assert!(
        err.contains(
            "warning: torque_full_tc: the series are outside their range at eps = 0.1, t = 1000000: the eps^3 term of"
        ),
        "{err}"
    );
    assert_eq!(stderr_of("0.1,1000000;0.3,5", false).matches("outside their range").count(), 0);
}

#[test]
fn the_fraction_is_the_last_terms_share_of_the_terms() {
    assert_eq!(torque_full_tc::last_term_fraction(&[1.0, -0.5, 0.5], 1.0), 0.25);
    // At eps = 0.1 the terms are 1, 0.1, 0.01.
    let f = torque_full_tc::last_term_fraction(&[1.0, 1.0, 1.0], 0.1);
    assert!((f - 0.01 / 1.11).abs() < 1e-15, "{f}");
    assert_eq!(torque_full_tc::last_term_fraction(&[0.0, 0.0, 0.0], 0.3), 0.0);
    assert_eq!(torque_full_tc::RANGE_TOLERANCE, twistcar_numeric::SERIES_RANGE_TOLERANCE);
}
