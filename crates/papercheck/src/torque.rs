//! Sections 3.2–3.3 (torque input): Proposition 2, the linearization (27)–(28), Table 2's
//! legible entries, the averaged (30)–(31) and the long-time laws, against the engine; the
//! integration decides differences.

use crate::PaperCheckError;
use crate::{parse_time_series, Entry, Outcome, Ts};
use crate::{simulate_torque, ParameterPoint, TorqueStart};
use std::collections::HashMap;
use twistcar_algebra::{rational, rational_to_f64, Polynomial, Rational, RationalFunction, Ring};
use twistcar_model::ReducedEquations;
use twistcar_paper_vehicle::{BodyModel, BodyVelocity};
use twistcar_perturb::{
    at_point, expand_torque, linearize, mean_rate, mean_speed, slow_dynamics, taylor_in_x, time_derivative,
    Configuration, Linearization, SlowDynamics, TorqueExpansion, TorqueMode, VBAR,
};

/// The transcription of Sections 3.2–3.3.
pub const SECTION_3_2: &str = include_str!("../data/section-3.2.txt");

/// The paper's point for the torque input: α = 0.2, β = 0.5, v0 = 3.
fn paper_point() -> ParameterPoint {
    ParameterPoint { alpha: (1, 5), beta: (1, 2), v0: (3, 1) }
}

fn exact(p: &ParameterPoint) -> HashMap<String, Rational> {
    [
        ("alpha".to_string(), rational(p.alpha.0, p.alpha.1)),
        ("beta".to_string(), rational(p.beta.0, p.beta.1)),
        ("v0".to_string(), rational(p.v0.0, p.v0.1)),
    ]
    .into()
}

fn quantity<'a>(e: &'a TorqueExpansion, q: &str) -> Result<&'a twistcar_perturb::Series, PaperCheckError> {
    e.quantities()
        .into_iter()
        .find(|(n, _)| *n == q)
        .map(|(_, s)| s)
        .ok_or_else(|| PaperCheckError::Transcription(format!("unknown quantity '{q}'")))
}

fn value(r: &RationalFunction, point: &HashMap<String, Rational>) -> f64 {
    r.eval_rational(point).map(|q| rational_to_f64(&q)).unwrap_or(f64::NAN)
}

/// Checks every entry (σ = ±1 for the linearization, σ = 1 otherwise).
pub fn check_torque(entries: &[Entry]) -> Result<Vec<Outcome>, PaperCheckError> {
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar())?;
    let tc = expand_torque(&reduced, Configuration::Zero, TorqueMode::Steady, 4, &mut |_, _| {})?;
    let slow = slow_dynamics(&tc)?;
    let mut out = Vec::new();
    for entry in entries {
        let kind = entry.compare.0.as_str();
        let configs: &[Configuration] = match kind {
            "matrix" | "forcing" | "eigenvalues" => &[Configuration::Zero, Configuration::Pi],
            _ => &[Configuration::Zero],
        };
        for &config in configs {
            let lin = linearize(&reduced, config)?;
            let diffs = differences(entry, config, &tc, &lin, &slow, &reduced)?;
            let evidence = if diffs.is_empty() { None } else { Some(evidence(entry, &tc, &slow, &reduced)?) };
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

/// paper − engine per order (empty when the formula holds).
fn differences(
    entry: &Entry,
    config: Configuration,
    tc: &TorqueExpansion,
    lin: &Linearization,
    slow: &SlowDynamics,
    reduced: &ReducedEquations,
) -> Result<Vec<(usize, String)>, PaperCheckError> {
    let sigma = config.sigma();
    let (kind, q) = (entry.compare.0.as_str(), entry.compare.1.as_str());
    let mut diffs = Vec::new();
    if kind == "eigenvalues" {
        let paper: Vec<RationalFunction> = entry
            .orders
            .iter()
            .map(|(_, t)| parse_time_series(t, sigma).map(|ts| ts.mean()))
            .collect::<Result<_, _>>()?;
        let same = paper.len() == 2
            && ((paper[0] == lin.eigenvalues[0] && paper[1] == lin.eigenvalues[1])
                || (paper[0] == lin.eigenvalues[1] && paper[1] == lin.eigenvalues[0]));
        if !same {
            diffs.push((
                1,
                format!(
                    "paper {{{}, {}}}, engine {{{}, {}}}",
                    paper[0], paper[1], lin.eigenvalues[0], lin.eigenvalues[1]
                ),
            ));
        }
        return Ok(diffs);
    }
    for (k, text) in &entry.orders {
        let paper = parse_time_series(text, sigma)?;
        let engine: Ts = match kind {
            "series" => quantity(tc, q)?.coeff(*k),
            "rate" => time_derivative(quantity(tc, q)?).coeff(*k),
            "mean" => Ts::constant(mean_rate(quantity(tc, q)?, *k)),
            "matrix" => {
                let (i, j) = match q {
                    "u,u" => (1, 1),
                    "u,phi" => (1, 2),
                    "phi,u" => (2, 1),
                    other => return Err(PaperCheckError::Transcription(format!("unknown matrix entry '{other}'"))),
                };
                Ts::constant(lin.matrix[i][j].clone())
            }
            "forcing" => Ts::constant(lin.forcing[1].clone()),
            "start" => {
                // The printed form a_x t + b_x sin 2t + c_x (cos 2t - 1): only harmonics 0 and 2
                // and t^1 (a term outside it is a difference of its own), and 0 at t = 0.
                let engine = quantity(tc, q)?.coeff(*k);
                let outside: Vec<String> = engine
                    .terms()
                    .filter(|(key, _)| !(key.t_power == 0 && [0, 2].contains(&key.harmonic)))
                    .filter(|(key, _)| !(key.t_power == 1 && key.harmonic == 0))
                    .map(|(key, c)| format!("{c} ({key:?})"))
                    .collect();
                if !outside.is_empty() {
                    diffs.push((*k, format!("terms outside the printed form: {}", outside.join(", "))));
                }
                Ts::constant(engine.at_zero())
            }
            "second" => Ts::constant(second_order_coefficients(reduced)?[second_index(q)?].clone()),
            "slowest" => {
                let parts: Vec<Rational> = q
                    .split(',')
                    .map(|x| {
                        x.parse::<Rational>().map_err(|_| PaperCheckError::Transcription(format!("bad point '{q}'")))
                    })
                    .collect::<Result<_, _>>()?;
                let point: HashMap<String, Rational> =
                    ["alpha", "beta", "v0"].iter().zip(parts).map(|(n, v)| (n.to_string(), v)).collect();
                let values: Vec<Rational> = lin
                    .eigenvalues
                    .iter()
                    .map(|l| l.eval_rational(&point).map_err(PaperCheckError::from))
                    .collect::<Result<_, _>>()?;
                let slowest = values.into_iter().max().expect("two eigenvalues");
                Ts::constant(RationalFunction::constant(slowest))
            }
            "implicit" => {
                let vb = RationalFunction::var(VBAR);
                let mut acc = RationalFunction::zero();
                for c in slow.implicit.iter().rev() {
                    acc = acc.mul(&vb).add(c);
                }
                Ts::constant(acc)
            }
            "decay" => {
                let law = if q == "phi" { &slow.phi_amplitude } else { &slow.theta_amplitude };
                Ts::constant(RationalFunction::constant(slow.decay_exponent(law)))
            }
            other => return Err(PaperCheckError::Transcription(format!("unknown comparison '{other}'"))),
        };
        let d = paper.sub(&engine);
        if !d.is_empty() {
            diffs.push((*k, d.to_string()));
        }
    }
    Ok(diffs)
}

/// The engine's (29): v̇₂ = c1 u1² + c2 v0² φ1² + c3 v0 u1 φ1 + c4 φ1 sin t about φ0 = 0, from
/// v̇ = f_v v² + f_u u² + f_uv u v + f_τ τ with v = v0 + O(ε²), u = ε u1, φ = ε φ1, τ = ε sin t:
/// c1 = f_u(0), c2 = f_v''(0)/2, c3 = f_uv'(0), c4 = f_τ'(0) (the first-order terms vanish, (27)).
fn second_order_coefficients(reduced: &ReducedEquations) -> Result<[RationalFunction; 4], PaperCheckError> {
    let taylor = |f: &twistcar_model::ShapeFunction, k: usize| -> Result<RationalFunction, PaperCheckError> {
        Ok(taylor_in_x::<RationalFunction>(f, twistcar_perturb::OperatingAngle::ZERO, 2)?.coeff(k))
    };
    Ok([taylor(&reduced.f_u, 0)?, taylor(&reduced.f_v, 2)?, taylor(&reduced.f_uv, 1)?, taylor(&reduced.f_tau, 1)?])
}

/// Which of (29)'s coefficients a `second` entry names.
fn second_index(q: &str) -> Result<usize, PaperCheckError> {
    ["u2", "phi2", "uphi", "phitau"]
        .iter()
        .position(|n| *n == q)
        .ok_or_else(|| PaperCheckError::Transcription(format!("unknown term '{q}' of (29)")))
}

/// The mean of v̇₂ (the a_v of (24)) from (29)'s four coefficients and the engine's u1, φ1.
fn mean_growth(c: &[RationalFunction; 4], tc: &TorqueExpansion) -> RationalFunction {
    let (u1, phi1) = (tc.u.coeff(1), tc.phi.coeff(1));
    let v0 = RationalFunction::var(twistcar_perturb::V0);
    let scale = |ts: &Ts, r: &RationalFunction| ts.map(|x| x.mul(r));
    let terms = [
        scale(&u1.mul(&u1), &c[0]),
        scale(&phi1.mul(&phi1), &c[1].mul(&v0).mul(&v0)),
        scale(&u1.mul(&phi1), &c[2].mul(&v0)),
        scale(&phi1.mul(&twistcar_algebra::PoissonSeries::sin(1)), &c[3]),
    ];
    terms.iter().fold(Ts::zero(), |acc, t| acc.add(t)).mean()
}

fn slope(eps: &[f64], err: &[f64]) -> f64 {
    let x: Vec<f64> = eps.iter().map(|e| e.ln()).collect();
    let y: Vec<f64> = err.iter().map(|e| e.max(1e-300).ln()).collect();
    twistcar_numeric::least_squares_slope(&x, &y)
}

/// Simulated (v, u, θ, v_x, φ) at t.
fn simulated(sim: &twistcar_paper_vehicle::Simulation, body: &BodyModel, t: f64) -> HashMap<&'static str, f64> {
    let s = sim.sample(t).expect("inside");
    let vb = BodyVelocity::new(s.vx, s.vy, s.thetadot, s.phidot);
    let (v, u) = body.reduced_coordinates(s.phi, &vb);
    [("v", v), ("u", u), ("theta", s.theta), ("vx", s.vx), ("phi", s.phi)].into_iter().collect()
}

/// What the full-model integration says about a difference.
fn evidence(
    entry: &Entry,
    tc: &TorqueExpansion,
    slow: &SlowDynamics,
    reduced: &ReducedEquations,
) -> Result<String, PaperCheckError> {
    let p = paper_point();
    let point = exact(&p);
    let body = BodyModel { alpha: 0.2, beta: 0.5 };
    let (kind, q) = (entry.compare.0.as_str(), entry.compare.1.as_str());
    match kind {
        "series" | "rate" => {
            // After the transient (slowest e^{-4.8 t}) on t in [6, 12]: a correct order-1 term
            // leaves an error like eps^3 (the eps^2 terms of phi, u, theta vanish); a wrong one, eps.
            let engine = quantity(tc, q)?;
            let top = entry.orders.iter().map(|(k, _)| *k).max().unwrap_or(0);
            let mut coeffs: Vec<Ts> = (0..=top).map(|k| engine.coeff(k)).collect();
            for (k, text) in &entry.orders {
                let mut ts = parse_time_series(text, 1)?;
                if kind == "rate" {
                    ts = ts.integrate();
                }
                coeffs[*k] = ts;
            }
            let paper = twistcar_algebra::EpsSeries::new(coeffs, top);
            let (pa, en) = (at_point(&paper, &point)?, at_point(&engine.truncate(top), &point)?);
            let eps = [0.01, 0.02, 0.04];
            let mut errs = (Vec::new(), Vec::new());
            for &e in &eps {
                let sim = simulate_torque(Configuration::Zero, &p, e, 12.0)?;
                let (mut wp, mut we) = (0.0f64, 0.0f64);
                for i in 0..=200 {
                    let t = 6.0 + 6.0 * i as f64 / 200.0;
                    let truth = simulated(&sim, &body, t)[q];
                    let ev = |s: &twistcar_algebra::EpsSeries<twistcar_algebra::PoissonSeries<Rational>>| -> f64 {
                        s.coefficients().iter().enumerate().map(|(k, c)| c.eval_f64(t) * e.powi(k as i32)).sum()
                    };
                    wp = wp.max((truth - ev(&pa)).abs());
                    we = we.max((truth - ev(&en)).abs());
                }
                errs.0.push(wp);
                errs.1.push(we);
            }
            let (sp, se) = (slope(&eps, &errs.0), slope(&eps, &errs.1));
            let right = |s: f64| s > top as f64 + 0.5;
            let verdict = match (right(se), right(sp)) {
                (true, false) => "the engine",
                (false, true) => "the paper",
                (true, true) => "both",
                (false, false) => "neither",
            };
            Ok(format!(
                "at {}: after the transient (t in [6, 12]) the max error of {q} for eps = 0.01, 0.02, 0.04 scales like eps^{sp:.2} with the paper's terms ({:.2e}, {:.2e}, {:.2e}) and like eps^{se:.2} with the engine's ({:.2e}, {:.2e}, {:.2e}): the simulation supports {verdict}",
                p.label(), errs.0[0], errs.0[1], errs.0[2], errs.1[0], errs.1[1], errs.1[2]
            ))
        }
        "mean" => {
            let eps = 0.05;
            let sim = simulate_torque(Configuration::Zero, &p, eps, 60.0)?;
            let (ts, ys): (Vec<f64>, Vec<f64>) =
                (0..=4000).map(|i| 10.0 + 50.0 * i as f64 / 4000.0).map(|t| (t, simulated(&sim, &body, t)[q])).unzip();
            let a_sim = twistcar_numeric::least_squares_slope(&ts, &ys) / (eps * eps);
            let paper = parse_time_series(&entry.orders[0].1, 1)?.mean();
            let engine = mean_rate(quantity(tc, q)?, 2);
            let (ap, ae) = (value(&paper, &point), value(&engine, &point));
            Ok(format!(
                "at {}: least-squares slope of the simulated {q} on [10, 60] at eps = 0.05, divided by eps^2, is {a_sim:.5}; the paper's formula gives {ap:.5}, the engine's {ae:.5}: the simulation supports the {}",
                p.label(),
                if (a_sim - ae).abs() < (a_sim - ap).abs() { "engine" } else { "paper" }
            ))
        }
        "second" => {
            // The printed coefficient in place of the engine's changes the mean growth a_v of v at
            // eps^2; the simulated v's slope decides.
            let engine = second_order_coefficients(reduced)?;
            let mut paper = engine.clone();
            paper[second_index(q)?] = parse_time_series(&entry.orders[0].1, 1)?.mean();
            let (ap, ae) = (value(&mean_growth(&paper, tc), &point), value(&mean_growth(&engine, tc), &point));
            let eps = 0.05;
            let sim = simulate_torque(Configuration::Zero, &p, eps, 60.0)?;
            let (ts, ys): (Vec<f64>, Vec<f64>) = (0..=4000)
                .map(|i| 10.0 + 50.0 * i as f64 / 4000.0)
                .map(|t| (t, simulated(&sim, &body, t)["v"]))
                .unzip();
            let a_sim = twistcar_numeric::least_squares_slope(&ts, &ys) / (eps * eps);
            Ok(format!(
                "at {}: with the printed coefficient, (29) gives a mean growth of v of {ap:.5} eps^2; with the engine's, {ae:.5} eps^2; the least-squares slope of the simulated v on [10, 60] at eps = 0.05, divided by eps^2, is {a_sim:.5}: the simulation supports the {}",
                p.label(),
                if (a_sim - ae).abs() < (a_sim - ap).abs() { "engine" } else { "paper" }
            ))
        }
        "implicit" => {
            // Growth of the mean speed from t = 20 to t = 200 at eps = 0.25 (Fig. 7a's case).
            let eps = 0.25;
            let ab: HashMap<String, Rational> =
                [("alpha".to_string(), rational(1, 5)), ("beta".to_string(), rational(1, 2))].into_iter().collect();
            let coeffs = |cs: &[RationalFunction]| -> Vec<f64> { cs.iter().map(|c| value(c, &ab)).collect() };
            let h = |cs: &[f64], x: f64| cs.iter().rev().fold(0.0, |a, c| a * x + c);
            let (pe, qe) = (coeffs(&slow.inverse_rate), coeffs(&slow.implicit));
            // The paper's Q as coefficients in vbar.
            let paper = parse_time_series(&entry.orders[0].1, 1)?.mean();
            let paper_poly = paper.substitute("alpha", &RationalFunction::constant(rational(1, 5)))?;
            let paper_poly = paper_poly.substitute("beta", &RationalFunction::constant(rational(1, 2)))?;
            let qp: Vec<f64> = paper_poly
                .numer()
                .coefficients_in(VBAR)
                .iter()
                .map(|c: &Polynomial| {
                    rational_to_f64(&c.as_constant().unwrap_or_else(|| rational(0, 1)))
                        / rational_to_f64(&paper_poly.denom().as_constant().unwrap_or_else(|| rational(1, 1)))
                })
                .collect();
            let dqp: Vec<f64> = qp.iter().enumerate().skip(1).map(|(k, c)| c * k as f64).collect();
            let vbar = |q: &[f64], p: &[f64], t: f64| mean_speed(&|x| h(q, x), &|x| h(p, x), 3.0, eps, t);
            let sim = simulate_torque(Configuration::Zero, &p, eps, 210.0)?;
            let mean = |t0: f64| -> f64 {
                (0..400)
                    .map(|i| simulated(&sim, &body, t0 + std::f64::consts::TAU * i as f64 / 400.0)["v"])
                    .sum::<f64>()
                    / 400.0
            };
            let simulated_growth = mean(200.0) - mean(20.0);
            let c = std::f64::consts::PI;
            let engine_growth = vbar(&qe, &pe, 200.0 + c) - vbar(&qe, &pe, 20.0 + c);
            let paper_growth = vbar(&qp, &dqp, 200.0 + c) - vbar(&qp, &dqp, 20.0 + c);
            Ok(format!(
                "at alpha=1/5,beta=1/2, vbar0 = 3, eps = 0.25: growth of the mean of v from t = 20 to 200 is {simulated_growth:.4} in the simulation, {engine_growth:.4} by the engine's (31), {paper_growth:.4} by the printed (31): the simulation supports the {} (the printed (31) lacks the 1/5 and 1/3 of the integral of 1/a_v)",
                if (simulated_growth - engine_growth).abs() < (simulated_growth - paper_growth).abs() { "engine" } else { "paper" }
            ))
        }
        "start" => start_evidence(tc, q, &p, &point, &body),
        _ => Ok("exact algebraic claim: no simulation needed to decide".into()),
    }
}

/// A printed form that fixes a quantity's ε² part at t = 0 (as (26)'s c_x (cos 2t − 1) does)
/// fixes the run's start. Two runs decide it, each started on the steady solution (22)–(25)
/// through ε² (φ, φ̇ as the engine's series give them at t = 0): one from v(0) = v0 (the start
/// the engine's steady series and the paper's v of (24) share), one from the v_x(0) the printed
/// form says. Against each, the engine's series and the printed form with the engine's own
/// coefficients (its constant replaced by the printed one): the right pair errs like ε³ on
/// t in [0, 12], the wrong like ε².
fn start_evidence(
    tc: &TorqueExpansion,
    q: &str,
    p: &ParameterPoint,
    point: &HashMap<String, Rational>,
    body: &BodyModel,
) -> Result<String, PaperCheckError> {
    let series = |s: &twistcar_perturb::Series| at_point(&s.truncate(2), point);
    let (phi, vx) = (series(&tc.phi)?, series(quantity(tc, q)?)?);
    let phidot = twistcar_perturb::time_derivative(&phi);
    let value = |s: &twistcar_algebra::EpsSeries<twistcar_algebra::PoissonSeries<Rational>>, e: f64, t: f64| -> f64 {
        s.coefficients().iter().enumerate().map(|(k, c)| c.eval_f64(t) * e.powi(k as i32)).sum()
    };
    // The printed form: the engine's v_x with its eps^2 part moved to vanish at t = 0.
    let shift = vx.coeff(2).at_zero();
    let mut coeffs = vx.coefficients().to_vec();
    coeffs[2] = coeffs[2].sub(&twistcar_algebra::PoissonSeries::constant(shift.clone()));
    let printed = twistcar_algebra::EpsSeries::new(coeffs, 2);
    let eps = [0.01, 0.02, 0.04];
    let mut errors = [[Vec::new(), Vec::new()], [Vec::new(), Vec::new()]];
    for &e in &eps {
        for (run, start_vx) in [value(&vx, e, 0.0), value(&printed, e, 0.0)].into_iter().enumerate() {
            let start = TorqueStart { phi: value(&phi, e, 0.0), phidot: value(&phidot, e, 0.0), vx: start_vx };
            let sim = crate::simulate_torque_from(Configuration::Zero, p, e, 12.0, start)?;
            let (mut engine, mut paper) = (0.0f64, 0.0f64);
            for i in 0..=240 {
                let t = 12.0 * i as f64 / 240.0;
                let truth = simulated(&sim, body, t)[q];
                engine = engine.max((truth - value(&vx, e, t)).abs());
                paper = paper.max((truth - value(&printed, e, t)).abs());
            }
            errors[run][0].push(engine);
            errors[run][1].push(paper);
        }
    }
    let slopes = errors.clone().map(|[a, b]| [slope(&eps, &a), slope(&eps, &b)]);
    let right = |s: f64| s > 2.5;
    Ok(format!(
        "at {}: the engine's {q} at eps^2 is {} at t = 0. Started on the steady solution through eps^2 from v(0) = v0 (the \
         start of the engine's steady series and of the paper's (24)), a run's max error on [0, 12] for eps = 0.01, 0.02, 0.04 \
         scales like eps^{:.2} with the engine's series and like eps^{:.2} with the printed form; started from the \
         v_x(0) = (1 - alpha) v0 + O(eps^3) the printed form says, like eps^{:.2} with the engine's and eps^{:.2} with the \
         printed form: {}",
        p.label(),
        shift,
        slopes[0][0],
        slopes[0][1],
        slopes[1][0],
        slopes[1][1],
        match (right(slopes[0][0]), right(slopes[0][1]), right(slopes[1][0]), right(slopes[1][1])) {
            (true, false, false, true) => {
                "each form describes its own start, and the printed (26) is the run from v_x(0) = (1 - alpha) v0: not the one the paper derives it from ((26) from (22)-(24) by v_x = (cos phi - alpha) v + alpha (beta^2 + 1) u sin phi, whose (24) starts v at v0 by its c_v (1 - cos 2t)), where v_x starts off (1 - alpha) v0 at eps^2; the simulation supports the engine"
            }
            _ => "the simulation does not separate them as the starts predict",
        }
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_engines_29_reproduces_its_own_mean_growth() {
        // (29) with the engine's coefficients and the engine's u1, phi1 must give exactly the
        // engine's a_v: the check compares like with like.
        let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar()).unwrap();
        let tc = expand_torque(&reduced, Configuration::Zero, TorqueMode::Steady, 2, &mut |_, _| {}).unwrap();
        let c = second_order_coefficients(&reduced).unwrap();
        assert_eq!(mean_growth(&c, &tc), mean_rate(&tc.v, 2));
        assert!(!mean_growth(&c, &tc).is_zero());
    }
}
