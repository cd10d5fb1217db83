//! End to end: `twistcar geometry` (issue 34 item 2) on the shipped wheeled snake. The
//! displacement per cycle it derives from the constraint curvature (−ε² S F(s0)) must equal what
//! the engine's own ε² series integrate to over a period, and what the full simulation moves,
//! with an error that falls faster than ε²; its pictures are written where asked.

mod common;
use common::{csv, json, ok, refused, series_value_through};
use std::f64::consts::{PI, TAU};

/// (operating angle of s1, gait of s1, gait of s2): a circle about (pi/2, 0), and two
/// harmonics about (atan2(4, 3), 0) (cos s1 = 3/5, sin s1 = 4/5).
const CASES: [(&str, &str, &str); 2] = [
    ("pi/2", "s1 = cos(t)", "s2 = sin(t)"),
    ("atan2(4, 3)", "s1 = cos(t) + 1/2*sin(2*t)", "s2 = 1/3*cos(t) + sin(t) - 1/4*cos(2*t)"),
];

fn fraction(q: &serde_json::Value) -> f64 {
    common::fraction(q.as_str().expect("an exact number as text"))
}

/// The displacement per cycle over eps^2 pi (x, y, theta) that `geometry` derives.
fn predicted(s0: &str, g1: &str, g2: &str) -> [f64; 3] {
    let s0 = format!("s1={s0}");
    let doc =
        json(&["geometry", "--model", "wheeled-snake", "--s0", &s0, "--gait", g1, "--gait", g2, "--format", "json"]);
    let d = &doc["displacement_per_cycle_over_eps2_pi"];
    [fraction(&d["x"]), fraction(&d["y"]), fraction(&d["theta"])]
}

#[test]
fn the_displacement_per_cycle_from_the_curvature_is_what_the_series_integrate_to() {
    for (s0, g1, g2) in CASES {
        let d = predicted(s0, g1, g2);
        let at = format!("s1={s0}");
        let doc = json(&[
            "expand",
            "--model",
            "wheeled-snake",
            "--s0",
            &at,
            "--gait",
            g1,
            "--gait",
            g2,
            "--order",
            "2",
            "--format",
            "json",
        ]);
        // The eps^2 coefficient of a quantity at t, and eps^1's.
        let c2 = |q: &str, t: f64| series_value_through(&doc, q, 1.0, t, 2) - series_value_through(&doc, q, 1.0, t, 1);
        let c1 = |q: &str, t: f64| series_value_through(&doc, q, 1.0, t, 1) - series_value_through(&doc, q, 1.0, t, 0);
        // World-frame rates at eps^2 (theta = O(eps), no speed of its own): x' = vx - theta vy,
        // y' = vy + theta vx; their means over a period by the trapezoid rule (exact to rounding
        // for trigonometric polynomials of low degree).
        let n = 256;
        let mean = |f: &dyn Fn(f64) -> f64| (0..n).map(|k| f(TAU * k as f64 / n as f64)).sum::<f64>() / n as f64;
        let x = TAU * mean(&|t| c2("vx", t) - c1("theta", t) * c1("vy", t)) / PI;
        let y = TAU * mean(&|t| c2("vy", t) + c1("theta", t) * c1("vx", t)) / PI;
        let theta = (c2("theta", TAU) - c2("theta", 0.0)) / PI;
        for (name, series, curvature) in [("x", x, d[0]), ("y", y, d[1]), ("theta", theta, d[2])] {
            assert!(
                (series - curvature).abs() < 1e-12,
                "{s0}, {g1}, {g2}: {name} per cycle / (eps^2 pi): {series} from the series, {curvature} from F"
            );
        }
        assert!(d.iter().all(|v| v.abs() > 1e-3), "{s0}: a gait that moves the snake every way: {d:?}");
    }
}

#[test]
fn the_simulation_moves_as_the_curvature_predicts_with_an_error_of_higher_order() {
    for (s0, g1, g2) in CASES {
        let d = predicted(s0, g1, g2);
        let period = TAU.to_string();
        // The error of each component against eps^2 pi d at two amplitudes: it falls faster than
        // eps^2 (measured: slopes 2.7-3.3, the eps^3 term's; a wrong eps^2 term would give 2).
        let errors = |eps: f64| -> [f64; 3] {
            let amplitude = eps.to_string();
            let run = ok(&[
                "simulate",
                "--model",
                "wheeled-snake",
                "--gait",
                g1,
                "--gait",
                g2,
                "--amplitude",
                &amplitude,
                "--offset",
                s0,
                "--t-end",
                &period,
                "--dt",
                &period,
                "--rtol",
                "1e-12",
                "--atol",
                "1e-14",
            ]);
            let (header, rows) = csv(&run);
            let col = |name: &str| header.iter().position(|h| h == name).unwrap();
            let last = rows.last().unwrap();
            let moved = [last[col("x")], last[col("y")], last[col("theta")]];
            std::array::from_fn(|k| (moved[k] - eps * eps * PI * d[k]).abs())
        };
        let (big, small) = (errors(0.04), errors(0.02));
        for k in 0..3 {
            let slope = (big[k] / small[k]).log2();
            assert!(
                slope > 2.5,
                "{s0}, component {k}: errors {:e} at eps = 0.04, {:e} at 0.02: slope {slope}",
                big[k],
                small[k]
            );
        }
        let small = small[0];
        assert!(small < 0.02 * 0.02 * 0.02 * PI * d[0].abs(), "{s0}: {small:e}: more than 2 % of the eps^2 motion");
    }
}

#[test]
fn the_connection_and_curvature_are_printed_and_the_pictures_written() {
    let text = ok(&["geometry", "--model", "wheeled-snake"]);
    assert!(text.contains("F_x = -(1 - cos_s1*cos_s2 - sin_s1*sin_s2)/(cos_s1 - cos_s2)^2"), "{text}");
    assert!(text.contains("A_y,s1 = 0") && text.contains("# singular where pivots ="), "{text}");
    let dir = std::env::temp_dir().join(format!("twistcar-geometry-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.to_string_lossy().to_string();
    let doc = json(&[
        "geometry",
        "--model",
        "wheeled-snake",
        "--s0",
        "s1=pi/2",
        "--gait",
        "s1 = cos(t)",
        "--gait",
        "s2 = sin(t)",
        "--out",
        &out,
        "--resolution",
        "21",
        "--format",
        "json",
    ]);
    assert_eq!(doc["mean_velocity_eps2"]["x"], "1/2", "the gait command's 0.5 per unit time");
    assert_eq!(doc["files"].as_array().map(Vec::len), Some(8));
    for name in ["connection_x.svg", "curvature_theta.svg"] {
        let svg = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(svg.contains("s1 [rad]") && svg.contains("s2 [rad]") && svg.contains("gait, ε = 0.5"), "{name}");
    }
    let (header, rows) = csv(&std::fs::read_to_string(dir.join("curvature.csv")).unwrap());
    assert_eq!(header, ["s1", "s2", "F_x", "F_y", "F_theta", "pivots"]);
    assert_eq!(rows.len(), 21 * 21);
    // On the straight snake's line s1 + s2 = 0 nothing is defined; off it every value is.
    for r in &rows {
        assert_eq!(r[2].is_nan(), (r[0] + r[1]).abs() < 1e-9, "{r:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    // What has no connection of this kind is refused in one line.
    refused(&["geometry", "--model", "sleigh-oscillator"], "is not principally kinematic");
    refused(
        &["geometry", "--model", "wheeled-snake", "--gait", "s1 = cos(t)", "--gait", "s2 = sin(t)"],
        "do not determine the body velocity at s1 = 0, s2 = 0",
    );
}
