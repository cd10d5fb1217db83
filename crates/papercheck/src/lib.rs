//! # twistcar-papercheck
//!
//! The paper (Chakon & Or 2017) against the engine, and the one crate besides the figures that
//! names its vehicle:
//!
//! - its printed formulas (transcribed once, in `data/`) against the engine's and, where they
//!   differ, the full-model integration decides: a series term is supported by the simulation
//!   when replacing the engine's coefficient by the paper's destroys the truncation error's
//!   ε-scaling; a mean acceleration by the least-squares slope of v_x;
//! - the paper's twistcar (`models/twistcar.toml`) under the steering angle and torque: its
//!   series against its dedicated integrator (`twistcar-paper-vehicle`), on the paper's
//!   parameter points — what `twistcar verify` without `--model` reports — with the long-time
//!   checks of the averaged dynamics;
//! - the data of the paper's Figs. 5–8.
//!
//! It owns the transcription, the paper's points and windows, and the judging (through
//! `twistcar-verify`'s comparison); it derives nothing itself.

#![warn(missing_docs)]
mod angle_check;
mod error;
mod point;
mod torque;
mod torque_check;
mod torque_figures;
mod track;

pub use angle_check::{angle_spec, fig5_data, simulate_angle, verify_angle, Fig5Data};
pub use error::PaperCheckError;
pub use point::{default_points, default_torque_points, ParameterPoint};
pub use torque::{check_torque, SECTION_3_2};
pub use torque_check::{
    long_time_torque, simulate_torque, simulate_torque_from, steady_after_transient, torque_spec, torque_window,
    verify_torque, TorqueStart,
};
pub use torque_figures::{fig6_data, fig7_data, fig8_data, Fig6Data, Fig7Data, Fig8Data};
pub(crate) use track::track_of;

use std::collections::HashMap;
use twistcar_algebra::{parse_expr, rational, CallError, EpsSeries, PoissonSeries, Rational, RationalFunction, Ring};
use twistcar_paper_vehicle::BodyModel;
use twistcar_perturb::{
    at_point, expand_angle, mean_rate, stationary, time_derivative, AngleExpansion, Configuration, Series,
};

/// The transcription of Section 3.1.
pub const SECTION_3_1: &str = include_str!("../data/section-3.1.txt");

/// One transcribed formula.
#[derive(Clone, Debug)]
pub struct Entry {
    /// The equation's number or name in the paper, e.g. "(16)".
    pub id: String,
    /// What the formula is.
    pub title: String,
    /// (kind, quantity): kind is series | rate | mean | optimum.
    pub compare: (String, String),
    /// (ε order, expression).
    pub orders: Vec<(usize, String)>,
}

/// Parses the data file's blocks.
pub fn parse_entries(text: &str) -> Result<Vec<Entry>, PaperCheckError> {
    let mut out = Vec::new();
    for block in text.split("\n\n") {
        let lines: Vec<&str> =
            block.lines().filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty()).collect();
        if lines.is_empty() {
            continue;
        }
        let mut e =
            Entry { id: String::new(), title: String::new(), compare: (String::new(), String::new()), orders: vec![] };
        for l in lines {
            let (k, v) = l
                .split_once(':')
                .ok_or_else(|| PaperCheckError::Transcription(format!("line without ':' in the data file: {l}")))?;
            let v = v.trim().to_string();
            match k.trim() {
                "id" => e.id = v,
                "title" => e.title = v,
                "compare" => {
                    let (a, b) = v
                        .split_once(' ')
                        .ok_or_else(|| PaperCheckError::Transcription("compare needs KIND QUANTITY".into()))?;
                    e.compare = (a.to_string(), b.to_string());
                }
                key if key.starts_with("order ") => {
                    let n: usize = key[6..]
                        .trim()
                        .parse()
                        .map_err(|_| PaperCheckError::Transcription(format!("bad order in '{key}'")))?;
                    e.orders.push((n, v));
                }
                other => return Err(PaperCheckError::Transcription(format!("unknown key '{other}' in the data file"))),
            }
        }
        out.push(e);
    }
    Ok(out)
}

pub(crate) type Ts = PoissonSeries<RationalFunction>;

/// Parses a formula as a Poisson series in t over rational functions, with σ given.
pub fn parse_time_series(text: &str, sigma: i64) -> Result<Ts, PaperCheckError> {
    let expr = parse_expr(text).map_err(|e| PaperCheckError::Transcription(format!("{e} in '{text}'")))?;
    let name = |n: &str| -> Ts {
        match n {
            "t" => Ts::t_power(1),
            "sigma" => Ts::constant(RationalFunction::constant(rational(sigma, 1))),
            other => Ts::constant(RationalFunction::var(other)),
        }
    };
    let call = |f: &str, arg: &Ts| -> Result<Ts, CallError> {
        let trig = match f {
            "sin" => 0,
            "cos" => 1,
            _ => return Err(CallError::UnknownFunction),
        };
        // The argument must be k*t with a nonnegative integer k.
        let k = arg.terms().next().and_then(|(key, c)| {
            let ok = arg.len() == 1 && key.t_power == 1 && key.harmonic == 0;
            c.as_constant().filter(|q| ok && q.is_integer() && *q >= rational(0, 1))
        });
        match k {
            Some(q) => {
                let n: u32 = q.numer().try_into().expect("small harmonic");
                Ok(if trig == 0 { Ts::sin(n) } else { Ts::cos(n) })
            }
            None => Err(CallError::Argument { needs: "an argument k*t" }),
        }
    };
    expr.eval(&name, &call).map_err(|e| PaperCheckError::Transcription(format!("{e} in '{text}'")))
}

/// The outcome for one entry and one configuration.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The entry's id.
    pub id: String,
    /// The entry's title.
    pub title: String,
    /// "0" or "pi".
    pub phi0: &'static str,
    /// None when the formula holds; else the difference paper − engine per order.
    pub difference: Option<Vec<(usize, String)>>,
    /// For differences: what the integration says.
    pub evidence: Option<String>,
}

fn point_for(c: Configuration) -> ParameterPoint {
    match c {
        Configuration::Zero => ParameterPoint { alpha: (1, 5), beta: (1, 2), v0: (1, 2) },
        // l3 > l1 (alpha > beta), where the paper says the roller racer moves forward.
        Configuration::Pi => ParameterPoint { alpha: (3, 10), beta: (1, 5), v0: (1, 2) },
    }
}

fn exact(p: &ParameterPoint) -> HashMap<String, Rational> {
    [
        ("alpha".to_string(), rational(p.alpha.0, p.alpha.1)),
        ("beta".to_string(), rational(p.beta.0, p.beta.1)),
        ("v0".to_string(), rational(p.v0.0, p.v0.1)),
    ]
    .into()
}

fn eval(s: &EpsSeries<PoissonSeries<Rational>>, eps: f64, t: f64) -> f64 {
    s.coefficients().iter().enumerate().map(|(k, c)| c.eval_f64(t) * eps.powi(k as i32)).sum()
}

/// Max error over [0, 10] of a series of `quantity` against the simulation, for each ε.
fn errors(
    config: Configuration,
    quantity: &str,
    s: &EpsSeries<PoissonSeries<Rational>>,
    eps: &[f64],
) -> Result<Vec<f64>, PaperCheckError> {
    let p = point_for(config);
    let body = BodyModel { alpha: p.alpha.0 as f64 / p.alpha.1 as f64, beta: p.beta.0 as f64 / p.beta.1 as f64 };
    eps.iter()
        .map(|&e| {
            let sim = simulate_angle(config, &p, e, 10.0)?;
            let mut worst = 0.0f64;
            for i in 0..=200 {
                let t = i as f64 * 0.05;
                let x = sim.sample(t).expect("inside");
                let vb = twistcar_paper_vehicle::BodyVelocity::new(x.vx, x.vy, x.thetadot, x.phidot);
                let (v, u) = body.reduced_coordinates(x.phi, &vb);
                let truth = match quantity {
                    "vx" => x.vx,
                    "theta" => x.theta,
                    "v" => v,
                    "u" => u,
                    other => return Err(PaperCheckError::Transcription(format!("no simulated quantity '{other}'"))),
                };
                worst = worst.max((truth - eval(s, e, t)).abs());
            }
            Ok(worst)
        })
        .collect()
}

fn slope(eps: &[f64], err: &[f64]) -> f64 {
    let x: Vec<f64> = eps.iter().map(|e| e.ln()).collect();
    let y: Vec<f64> = err.iter().map(|e| e.max(1e-300).ln()).collect();
    twistcar_numeric::least_squares_slope(&x, &y)
}

fn quantity<'a>(e: &'a AngleExpansion, q: &str) -> Result<&'a Series, PaperCheckError> {
    e.quantities()
        .into_iter()
        .find(|(n, _)| *n == q)
        .map(|(_, s)| s)
        .ok_or_else(|| PaperCheckError::Transcription(format!("unknown quantity '{q}'")))
}

/// Checks every entry for σ = 1 and σ = −1.
pub fn check(entries: &[Entry]) -> Result<Vec<Outcome>, PaperCheckError> {
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar())?;
    let mut out = Vec::new();
    for config in [Configuration::Zero, Configuration::Pi] {
        let e = expand_angle(&reduced, config, 4, &mut |_, _| {})?;
        let sigma = config.sigma();
        for entry in entries {
            let (kind, q) = (&entry.compare.0, entry.compare.1.as_str());
            if kind == "optimum" && config == Configuration::Zero {
                continue; // the paper states the optima for the roller racer
            }
            let mut diffs = Vec::new();
            for (k, text) in &entry.orders {
                let paper = parse_time_series(text, sigma)?;
                let engine: Ts = match kind.as_str() {
                    "series" => quantity(&e, q)?.coeff(*k),
                    "rate" => time_derivative(quantity(&e, q)?).coeff(*k),
                    "mean" => Ts::constant(mean_rate(quantity(&e, q)?, *k)),
                    "optimum" => {
                        let other = if q == "beta" { "alpha" } else { "beta" };
                        let s = stationary(&mean_rate(&e.vx, 2), q, other);
                        let sol =
                            s.solutions.first().ok_or_else(|| PaperCheckError::Engine("no exact optimum".into()))?;
                        parse_time_series(sol, sigma)?
                    }
                    other => return Err(PaperCheckError::Transcription(format!("unknown comparison '{other}'"))),
                };
                let d = paper.sub(&engine);
                if !d.is_empty() {
                    diffs.push((*k, d.to_string()));
                }
            }
            let evidence = if diffs.is_empty() { None } else { Some(evidence(config, entry, &e, sigma)?) };
            out.push(Outcome {
                id: entry.id.clone(),
                title: entry.title.clone(),
                phi0: config.phi0_name(),
                difference: (!diffs.is_empty()).then_some(diffs),
                evidence,
            });
        }
    }
    Ok(out)
}

/// What the full-model integration says about a difference.
fn evidence(config: Configuration, entry: &Entry, e: &AngleExpansion, sigma: i64) -> Result<String, PaperCheckError> {
    let p = point_for(config);
    let point = exact(&p);
    let (kind, q) = (entry.compare.0.as_str(), entry.compare.1.as_str());
    match kind {
        "series" | "rate" => {
            let engine = quantity(e, q)?;
            let top = entry.orders.iter().map(|(k, _)| *k).max().unwrap_or(0);
            // The paper's version: the engine's series through `top` with the paper's orders in.
            let mut coeffs: Vec<Ts> = (0..=top).map(|k| engine.coeff(k)).collect();
            for (k, text) in &entry.orders {
                let mut ts = parse_time_series(text, sigma)?;
                if kind == "rate" {
                    ts = ts.integrate();
                }
                coeffs[*k] = ts;
            }
            let paper = EpsSeries::new(coeffs, top);
            let ours = engine.truncate(top);
            let (pa, en) = (at_point(&paper, &point)?, at_point(&ours, &point)?);
            let eps = [0.02, 0.04, 0.08];
            let (ep, ee) = (errors(config, q, &pa, &eps)?, errors(config, q, &en, &eps)?);
            let (sp, se) = (slope(&eps, &ep), slope(&eps, &ee));
            // A series right through ε^top errs beyond ε^top; a wrong term at order k ≤ top makes
            // the error scale like ε^k.
            let right = |s: f64| s > top as f64 + 0.5;
            let verdict = match (right(se), right(sp)) {
                (true, false) => "the engine (the paper's terms break the truncation order)",
                (false, true) => "the paper",
                (true, true) => "both (the difference is beyond the truncation order)",
                (false, false) => "neither",
            };
            Ok(format!(
                "at {}: max error of {q} on [0, 10] for eps = 0.02, 0.04, 0.08 scales like eps^{:.2} with the paper's terms ({:.2e}, {:.2e}, {:.2e}) and like eps^{:.2} with the engine's ({:.2e}, {:.2e}, {:.2e}); a series correct through eps^{top} must err like a higher power: the simulation supports {verdict}",
                p.label(), sp, ep[0], ep[1], ep[2], se, ee[0], ee[1], ee[2]
            ))
        }
        "mean" => {
            let eps = 0.1;
            let sim = simulate_angle(config, &p, eps, 40.0)?;
            let samples = sim.uniform_samples(4001);
            let ts: Vec<f64> = samples.iter().map(|s| s.t).collect();
            let vx: Vec<f64> = samples.iter().map(|s| s.vx).collect();
            let a_sim = twistcar_numeric::least_squares_slope(&ts, &vx) / (eps * eps);
            let paper = parse_time_series(&entry.orders[0].1, sigma)?.mean();
            let engine = mean_rate(quantity(e, q)?, 2);
            let f = |r: &RationalFunction| {
                r.eval_rational(&point).map(|x| twistcar_algebra::rational_to_f64(&x)).unwrap_or(f64::NAN)
            };
            let (ap, ae) = (f(&paper), f(&engine));
            Ok(format!(
                "at {}: least-squares slope of the simulated v_x on [0, 40] at eps = 0.1, divided by eps^2, is {a_sim:.5}; the paper's formula gives {ap:.5}, the engine's {ae:.5}: the simulation supports the {}",
                p.label(),
                if (a_sim - ae).abs() < (a_sim - ap).abs() { "engine" } else { "paper" }
            ))
        }
        _ => Ok("no simulation evidence for this kind of claim".into()),
    }
}

/// The report of Sections 3.2–3.3, appended to [`markdown`]'s.
pub fn markdown_torque(outcomes: &[Outcome]) -> String {
    let mut out = String::from(
        "\n# Paper check: Sections 3.2-3.3 (steering-torque input)\n\n\
         Transcribed in `crates/papercheck/data/section-3.2.txt` (Table 2 only where the OCR left it legible) and compared with the\n\
         engine's steady expansion, linearization and averaged dynamics (sigma = -1 too for (27)-(28)). Differences are decided by\n\
         integrating the full model at the paper's alpha = 0.2, beta = 0.5, v0 = 3.\n\n\
         | formula | phi0 | verdict |\n|---|---|---|\n",
    );
    table_and_differences(outcomes, &mut out);
    out
}

fn table_and_differences(outcomes: &[Outcome], out: &mut String) {
    for o in outcomes {
        out.push_str(&format!(
            "| {} | {} | {} |\n",
            o.title,
            o.phi0,
            if o.difference.is_none() { "holds" } else { "differs" }
        ));
    }
    out.push_str("\n## Differences\n");
    for o in outcomes.iter().filter(|o| o.difference.is_some()) {
        out.push_str(&format!("\n### {} (phi0 = {})\n\n", o.title, o.phi0));
        for (k, d) in o.difference.as_ref().expect("filtered") {
            out.push_str(&format!("- paper − engine at eps^{k}: `{d}`\n"));
        }
        if let Some(ev) = &o.evidence {
            out.push_str(&format!("- integration: {ev}\n"));
        }
    }
}

/// The report, as committed in docs/paper-check.md.
pub fn markdown(outcomes: &[Outcome]) -> String {
    let mut out = String::from(
        "# Paper check: Section 3.1 (steering-angle input)\n\n\
         Generated by `cargo run --release -- paper-check > docs/paper-check.md`; a test regenerates it and fails if it is out of date.\n\
         Each printed formula of Section 3.1 is transcribed once in `crates/papercheck/data/section-3.1.txt` and compared with the engine's\n\
         derivation for sigma = 1 (phi0 = 0) and sigma = -1 (phi0 = pi). Where they differ, the full model is integrated to decide.\n\n\
         | formula | phi0 | verdict |\n|---|---|---|\n",
    );
    table_and_differences(outcomes, &mut out);
    out
}
