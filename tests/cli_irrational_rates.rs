//! Issue 33 item 2, end to end: the motor-driven twistcar with link inertia at a point whose
//! transient rates are real and irrational. Its full torque series come out exact in Q(√D) — the
//! coefficients and rates written with sqrtD, D named in every output — and the two rates'
//! terms are conjugate (sqrtD → −sqrtD), as a real solution's must be. At a point whose rates
//! are complex (D < 0) the same series are written in real forms e^{σt} cos(ωt), e^{σt} sin(ωt),
//! equal to the conjugate terms' sum in complex arithmetic.

mod common;

use common::{json, ok};
use twistcar::algebra::{RationalFunction, Ring};

const POINT: &str = "alpha=1/4,beta=2/3,ib=1/2,mu=1/2,jf=1/3,v0=2";

/// `COMMAND --model twistcar-inertia --input torque --mode full --order ORDER --at AT REST...`.
fn inertia_full(command: &str, order: &str, at: &str, rest: &[&str]) -> Vec<String> {
    [command, "--model", "twistcar-inertia", "--input", "torque", "--mode", "full", "--order", order, "--at", at]
        .iter()
        .chain(rest)
        .map(|s| s.to_string())
        .collect()
}

fn full(order: &str, format: &str) -> Vec<String> {
    inertia_full("expand", order, POINT, &["--format", format])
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

/// The complex point: D < 0, the rates -35/51 +- sqrtD/2 a conjugate pair.
const COMPLEX: &str = "alpha=1/3,beta=1/2,ib=1/10,mu=1/10,jf=1/10,v0=1";

/// p and q of an exact number p + q*sqrtD as the JSON writes it.
fn parts(x: &str) -> (f64, f64) {
    let r: RationalFunction = x.parse().unwrap();
    let at = |v: i64| {
        let point = std::collections::HashMap::from([("sqrtD".to_string(), twistcar::algebra::rational(v, 1))]);
        twistcar::algebra::rational_to_f64(&r.eval_rational(&point).unwrap())
    };
    (at(0), at(1) - at(0))
}

/// z1 z2 for complex numbers as (re, im).
fn times((a, b): (f64, f64), (c, d): (f64, f64)) -> (f64, f64) {
    (a * c - b * d, a * d + b * c)
}

/// A term's factor t^j trig(n t).
fn plain(term: &serde_json::Value, t: f64) -> f64 {
    let n = term["harmonic"].as_f64().unwrap() * t;
    let trig = if term["trig"] == "sin" { n.sin() } else { n.cos() };
    t.powi(term["t"].as_i64().unwrap() as i32) * trig
}

/// Σ c exp(rate t) t^j trig(n t) over exact terms in complex arithmetic, sqrtD = i*w.
fn complex_sum(terms: &[serde_json::Value], w: f64, t: f64) -> (f64, f64) {
    let mut sum = (0.0, 0.0);
    for u in terms {
        let (p, q) = parts(u["coeff"].as_str().unwrap());
        let (rp, rq) = u["exp_rate"].as_str().map_or((0.0, 0.0), parts);
        let grow = (rp * t).exp();
        let e = (grow * (rq * w * t).cos(), grow * (rq * w * t).sin());
        let z = times((p, q * w), e);
        sum = (sum.0 + z.0 * plain(u, t), sum.1 + z.1 * plain(u, t));
    }
    sum
}

/// A quantity's exact series at the complex point through the document's order at (eps, t):
/// the real part of its terms summed in complex arithmetic, sqrtD = i*sqrt(1084/2601).
fn complex_point_value(doc: &serde_json::Value, name: &str, eps: f64, t: f64) -> f64 {
    let w = (1084f64 / 2601f64).sqrt();
    let terms = doc["series"][name].as_array().unwrap();
    (0..=doc["order"].as_u64().unwrap())
        .map(|k| {
            let of_order: Vec<serde_json::Value> = terms.iter().filter(|u| u["eps"] == k).cloned().collect();
            complex_sum(&of_order, w, t).0 * eps.powi(k as i32)
        })
        .sum()
}

#[test]
fn complex_rates_come_in_real_forms_equal_to_the_sum_of_the_conjugate_terms() {
    let doc = json(&args(&inertia_full("expand", "3", COMPLEX, &["--format", "json"])));
    let root = &doc["sqrt_discriminant"];
    assert_eq!(root["square"].as_str(), Some("-1084/2601"));
    let w = (1084f64 / 2601f64).sqrt();
    assert!((root["imaginary"].as_f64().unwrap() - w).abs() < 1e-15);
    let rates = &doc["complex_rates"];
    assert_eq!((rates["sigma"].as_str(), rates["omega"].as_str()), (Some("-35/51"), Some("1/2*sqrt(1084/2601)")));
    let omega = rates["omega_value"].as_f64().unwrap();
    assert!((omega - w / 2.0).abs() < 1e-15);
    let mut checked = 0;
    for (name, exact_terms) in doc["series"].as_object().unwrap() {
        let real_terms = doc["real_forms"][name].as_array().unwrap();
        for t in [0.0, 0.4, 1.3, 3.7, 9.0] {
            for k in 0..=3 {
                let of_order = |terms: &Vec<serde_json::Value>| -> Vec<serde_json::Value> {
                    terms.iter().filter(|u| u["eps"] == k).cloned().collect()
                };
                // The exact terms in complex arithmetic, sqrtD = i*sqrt(-D).
                let sum = complex_sum(&of_order(exact_terms.as_array().unwrap()), w, t);
                // The real forms: c [omega] t^j trig(n t) exp(r t) osc(k omega t).
                let real: f64 = of_order(real_terms)
                    .iter()
                    .map(|u| {
                        let c = parts(u["coeff"].as_str().unwrap()).0;
                        let r = u["exp_rate"].as_str().map_or(0.0, |x| parts(x).0);
                        let phase = u["oscillation"].as_f64().unwrap() * omega * t;
                        let osc = if u["oscillation_trig"] == "sin" { phase.sin() } else { phase.cos() };
                        let scale = if u["times_omega"] == true { omega } else { 1.0 };
                        c * scale * plain(u, t) * (r * t).exp() * osc
                    })
                    .sum();
                let size = 1.0 + sum.0.abs();
                assert!(sum.1.abs() < 1e-12 * size, "{name}[{k}] at t = {t}: imaginary part {}", sum.1);
                assert!((real - sum.0).abs() < 1e-12 * size, "{name}[{k}] at t = {t}: {real} vs {}", sum.0);
                checked += 1;
            }
        }
    }
    assert!(checked >= 5 * 4 * 5, "{checked}");
    // Text and LaTeX write the real forms and say what sigma, omega and D are.
    let text = ok(&args(&inertia_full("expand", "1", COMPLEX, &[])));
    assert!(text.contains("# sqrtD = sqrt(-1084/2601) (imaginary): "), "{text}");
    assert!(text.contains("mu1 = sigma + i*omega, mu2 = sigma - i*omega with sigma = -35/51"), "{text}");
    assert!(text.contains("phi[1] = 4032/1933*exp(sigma*t)*cos(omega*t) + "), "{text}");
    assert!(!text.lines().filter(|l| !l.starts_with('#')).any(|l| l.contains("sqrtD") || l.contains("mu1")), "{text}");
    let latex = ok(&args(&inertia_full("expand", "1", COMPLEX, &["--format", "latex"])));
    assert!(
        latex.contains("\\mu_1 &= \\sigma + i \\omega") && latex.contains("e^{\\sigma t} \\cos(\\omega t)"),
        "{latex}"
    );
}

#[test]
fn generated_rust_c_and_python_modules_evaluate_sqrt_d_once_and_agree() {
    let constant = "sqrtD = 1.170503116304215  # sqrt(1164681/850084), correctly rounded";
    generated_modules_agree(POINT, "irrational", constant, &common::series_value);
}

#[test]
fn generated_modules_of_real_forms_agree_with_the_conjugate_terms_sum() {
    // omega = sqrt(1084/2601)/2 = sqrt(271)/51 (to an ulp: f64's quotient rounds twice).
    assert!((0.3227858359442025f64 - 271f64.sqrt() / 51.0).abs() < 1e-16);
    let constant = "omega = 0.3227858359442025  # 1/2*sqrt(1084/2601), correctly rounded";
    generated_modules_agree(COMPLEX, "complex", constant, &complex_point_value);
}

/// The Rust, C and Python modules of the full series at `at` (order 3) give v_x and phi within
/// 1e-13 of `exact` (the series from `expand`'s JSON) and of each other; the Python module
/// defines its constant as `constant` says.
fn generated_modules_agree(
    at: &str,
    tag: &str,
    constant: &str,
    exact: &dyn Fn(&serde_json::Value, &str, f64, f64) -> f64,
) {
    let dir = std::env::temp_dir().join(format!("twistcar-{tag}-modules-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let d = dir.to_str().unwrap();
    for lang in ["rust", "c", "python"] {
        ok(&args(&inertia_full("codegen", "3", at, &["--lang", lang, "--out", d])));
    }
    let python_source = std::fs::read_to_string(dir.join("twistcar_inertia_torque_full.py")).unwrap();
    assert!(python_source.contains(constant), "{constant}");
    let (times, amplitudes) = ([0.0, 0.7, 2.5, 6.0], [0.05, 0.2]);
    let script = format!(
        "import sys; sys.path.insert(0, {d:?})\nimport twistcar_inertia_torque_full as m\nk = m.coefficients()\n\
         for eps in {amplitudes:?}:\n    for t in {times:?}:\n        print(repr(k.vx(eps, t)), repr(k.phi(eps, t)))\n"
    );
    let python = common::tool("python3", &["-c", &script], &dir).stdout;
    let p = "twistcar_twistcar_inertia_torque_full";
    let c_main = format!(
        "#include <stdio.h>\n#include \"twistcar_inertia_torque_full.h\"\nint main(void) {{\n    {p}_coefficients k;\n    \
         const char *error = 0;\n    if ({p}_compute(&k, &error)) {{ fprintf(stderr, \"%s\\n\", error); return 1; }}\n    \
         const double eps[2] = {{{}, {}}};\n    const double t[4] = {{{}, {}, {}, {}}};\n    \
         for (int i = 0; i < 2; i++) for (int j = 0; j < 4; j++) printf(\"%.17g %.17g\\n\", {p}_vx(&k, eps[i], t[j]), \
         {p}_phi(&k, eps[i], t[j]));\n    return 0;\n}}\n",
        amplitudes[0], amplitudes[1], times[0], times[1], times[2], times[3]
    );
    std::fs::write(dir.join("main.c"), c_main).unwrap();
    common::tool("cc", &["-std=c99", "-Wall", "-Werror", "-O1", "main.c", "-o", "main_c", "-lm"], &dir);
    let c = common::tool(dir.join("main_c").to_str().unwrap(), &[], &dir).stdout;
    let rust_main = format!(
        "#[allow(dead_code)]\nmod twistcar_inertia_torque_full;\nuse twistcar_inertia_torque_full as m;\nfn main() {{\n    \
         let k = m::coefficients().unwrap();\n    for eps in {amplitudes:?} {{\n        for t in {times:?} {{\n            \
         println!(\"{{:?}} {{:?}}\", k.vx(eps, t), k.phi(eps, t));\n        }}\n    }}\n}}\n"
    );
    std::fs::write(dir.join("main.rs"), rust_main).unwrap();
    common::tool("rustc", &["--edition", "2021", "-O", "main.rs", "-o", "main_rs"], &dir);
    let rust = common::tool(dir.join("main_rs").to_str().unwrap(), &[], &dir).stdout;
    let rows = |out: Vec<u8>| -> Vec<Vec<f64>> {
        String::from_utf8(out).unwrap().lines().map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect()).collect()
    };
    let (rust, c, python) = (rows(rust), rows(c), rows(python));
    assert_eq!((rust.len(), c.len(), python.len()), (8, 8, 8));
    let doc = json(&args(&inertia_full("expand", "3", at, &["--format", "json"])));
    let mut row = 0;
    for eps in amplitudes {
        for t in times {
            for (q, name) in ["vx", "phi"].iter().enumerate() {
                let exact = exact(&doc, name, eps, t);
                let r = rust[row][q];
                assert!(
                    (r - exact).abs() <= 1e-13 * (1.0 + exact.abs()),
                    "rust {name} eps {eps} t {t}: {r} vs {exact}"
                );
                for (lang, got) in [("c", c[row][q]), ("python", python[row][q])] {
                    assert!(
                        (got - r).abs() <= 1e-13 * (1.0 + r.abs()),
                        "{lang} {name} eps {eps} t {t}: {got} vs rust {r}"
                    );
                }
            }
            row += 1;
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
