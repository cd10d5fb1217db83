//! Issue 33 item 2, end to end: the motor-driven twistcar with link inertia at a point whose
//! transient rates are real and irrational. Its full torque series come out exact in Q(√D) — the
//! coefficients and rates written with sqrtD, D named in every output — and the two rates'
//! terms are conjugate (sqrtD → −sqrtD), as a real solution's must be.

mod common;

use common::{json, ok, refused};
use twistcar::algebra::{RationalFunction, Ring};

const POINT: &str = "alpha=1/4,beta=2/3,ib=1/2,mu=1/2,jf=1/3,v0=2";

fn full(order: &str, format: &str) -> Vec<String> {
    ["expand", "--model", "twistcar-inertia", "--input", "torque", "--mode", "full", "--order", order, "--at", POINT]
        .iter()
        .map(|s| s.to_string())
        .chain(["--format".to_string(), format.to_string()])
        .collect()
}

fn args(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// x with sqrtD replaced by −sqrtD.
fn conjugate(x: &str) -> RationalFunction {
    let r: RationalFunction = x.parse().unwrap();
    r.substitute("sqrtD", &RationalFunction::var("sqrtD").neg()).unwrap()
}

#[test]
fn the_full_series_at_irrational_rates_is_exact_in_q_sqrt_d_with_conjugate_pairs() {
    let doc = json(&args(&full("3", "json")));
    let root = &doc["sqrt_discriminant"];
    assert_eq!((root["symbol"].as_str(), root["square"].as_str()), (Some("sqrtD"), Some("1164681/850084")));
    assert!((root["value"].as_f64().unwrap() - (1164681f64 / 850084f64).sqrt()).abs() < 1e-15);
    let mut paired = 0;
    for (name, terms) in doc["series"].as_object().unwrap() {
        let terms = terms.as_array().unwrap();
        let key = |t: &serde_json::Value| (t["eps"].clone(), t["t"].clone(), t["harmonic"].clone(), t["trig"].clone());
        for t in terms {
            let Some(rate) = t["exp_rate"].as_str() else {
                assert!(!t["coeff"].as_str().unwrap().contains("sqrtD"), "{name}: a term without a rate is rational");
                continue;
            };
            // Every rate is a1*mu1 + a2*mu2 with mu1,2 = -2355/1844 +- sqrtD/2: its conjugate
            // is a rate of a term of the same kind whose coefficient is this one's conjugate.
            let (rate_bar, coeff_bar) = (conjugate(rate), conjugate(t["coeff"].as_str().unwrap()));
            let partner = terms.iter().find(|u| {
                key(u) == key(t)
                    && u["exp_rate"].as_str().is_some_and(|r| r.parse::<RationalFunction>().unwrap() == rate_bar)
            });
            let partner = partner.unwrap_or_else(|| panic!("{name}: no conjugate of the term with rate {rate}"));
            assert_eq!(partner["coeff"].as_str().unwrap().parse::<RationalFunction>().unwrap(), coeff_bar, "{name}");
            paired += 1;
        }
    }
    assert!(paired > 20, "{paired} terms with transients");
    let text = ok(&args(&full("1", "text")));
    assert!(text.contains("mu1 = 1/2*sqrtD - 2355/1844, mu2 = -1/2*sqrtD - 2355/1844"), "{text}");
    assert!(text.contains("# sqrtD = sqrt(1164681/850084): "), "{text}");
    let latex = ok(&args(&full("1", "latex")));
    assert!(latex.contains("D &= \\frac{1164681}{850084}") && latex.contains("\\sqrt{D}"), "{latex}");
}

#[test]
fn the_transient_free_part_of_the_first_order_is_the_steady_series() {
    // Two solvers: the full one through the eigenvalues in Q(sqrt(D)), the steady one without any.
    let doc = json(&args(&full("1", "json")));
    let steady = json(&[
        "expand",
        "--model",
        "twistcar-inertia",
        "--input",
        "torque",
        "--mode",
        "steady",
        "--order",
        "1",
        "--at",
        POINT,
        "--format",
        "json",
    ]);
    for q in ["phi", "vy"] {
        let oscillating = |d: &serde_json::Value| -> Vec<serde_json::Value> {
            let mut terms: Vec<_> = d["series"][q]
                .as_array()
                .unwrap()
                .iter()
                .filter(|t| t["exp_rate"].is_null() && t["harmonic"] != 0)
                .cloned()
                .collect();
            terms.sort_by_key(|t| t.to_string());
            terms
        };
        assert_eq!(oscillating(&doc), oscillating(&steady), "{q}");
        assert_eq!(oscillating(&doc).len(), 2, "{q}: cos t and sin t");
    }
}

#[test]
fn what_does_not_take_sqrt_d_yet_says_so() {
    refused(
        &[
            "codegen",
            "--model",
            "twistcar-inertia",
            "--input",
            "torque",
            "--mode",
            "full",
            "--order",
            "2",
            "--at",
            POINT,
            "--lang",
            "python",
            "--out",
            "/tmp/twistcar-never-written",
        ],
        "generated modules do not evaluate it yet",
    );
    refused(
        &[
            "expand",
            "--model",
            "twistcar-inertia",
            "--input",
            "torque",
            "--mode",
            "full",
            "--order",
            "2",
            "--at",
            "alpha=1/3,beta=1/2,ib=1/10,mu=1/10,jf=1/10,v0=1",
        ],
        "complex",
    );
    assert!(!std::path::Path::new("/tmp/twistcar-never-written").exists());
}
