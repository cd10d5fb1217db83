//! The integrator against problems with known solutions: order, dense output, errors.

use twistcar_numeric::{integrate, DynamicsError, IntegrationError, IntegratorOptions, OdeSystem};

/// y' = cos(t) y, y(0) = 1: y = exp(sin t). Non-autonomous on purpose (every stage's time matters).
struct ExpSin;
impl OdeSystem for ExpSin {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), DynamicsError> {
        dy[0] = t.cos() * y[0];
        Ok(())
    }
}

/// Forced oscillator x'' + x = cos(2t), x(0)=1, x'(0)=0: x = (4/3) cos t − (1/3) cos 2t.
struct Forced;
impl OdeSystem for Forced {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), DynamicsError> {
        dy[0] = y[1];
        dy[1] = -y[0] + (2.0 * t).cos();
        Ok(())
    }
}
fn forced_exact(t: f64) -> f64 {
    4.0 / 3.0 * t.cos() - (2.0 * t).cos() / 3.0
}

fn fixed(h: f64) -> IntegratorOptions {
    IntegratorOptions { fixed_step: Some(h), ..Default::default() }
}

fn slope(hs: &[f64], errs: &[f64]) -> f64 {
    let x: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let y: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    twistcar_numeric::least_squares_slope(&x, &y)
}

#[test]
fn step_order_is_eight_on_a_non_autonomous_problem() {
    let hs = [0.8, 0.6, 0.4, 0.3];
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let tr = integrate(&mut ExpSin, 0.0, &[1.0], 24.0, &fixed(h), &mut |_| {}).unwrap();
            // Worst error over the step end points (a single end point can sit near a zero of the error).
            tr.mesh().map(|t| (tr.eval(t).unwrap()[0] - t.sin().exp()).abs()).fold(0.0, f64::max)
        })
        .collect();
    let p = slope(&hs, &errs);
    assert!((7.3..=9.0).contains(&p), "measured order {p}, errors {errs:?}");
}

#[test]
fn step_order_is_eight_on_a_forced_oscillator() {
    let hs = [1.0, 0.5, 0.25];
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let tr = integrate(&mut Forced, 0.0, &[1.0, 0.0], 10.0, &fixed(h), &mut |_| {}).unwrap();
            (tr.y_end()[0] - forced_exact(10.0)).abs()
        })
        .collect();
    let p = slope(&hs, &errs);
    assert!((7.3..=9.0).contains(&p), "measured order {p}, errors {errs:?}");
}

#[test]
fn dense_output_has_order_seven_or_better_between_steps() {
    let hs = [1.0, 0.5, 0.25];
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let tr = integrate(&mut Forced, 0.0, &[1.0, 0.0], 10.0, &fixed(h), &mut |_| {}).unwrap();
            // Worst error at points strictly inside steps.
            (0..400)
                .map(|i| 0.013 + i as f64 * 0.0247)
                .map(|t| (tr.eval(t).unwrap()[0] - forced_exact(t)).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let p = slope(&hs, &errs);
    assert!(p > 6.5, "dense output order {p}, errors {errs:?}");
}

#[test]
fn adaptive_run_meets_a_tight_tolerance_everywhere() {
    let opts = IntegratorOptions { rtol: 1e-12, atol: 1e-14, ..Default::default() };
    let tr = integrate(&mut Forced, 0.0, &[1.0, 0.0], 30.0, &opts, &mut |_| {}).unwrap();
    let worst = (0..3000)
        .map(|i| i as f64 * 0.01)
        .map(|t| (tr.eval(t).unwrap()[0] - forced_exact(t)).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-10, "max dense-output error {worst:e}");
    assert!(tr.stats.steps > 10 && tr.stats.rhs_evaluations >= 15 * tr.stats.steps);
    assert!(tr.eval(30.1).is_none() && tr.eval(-0.1).is_none());
}

#[test]
fn tolerance_controls_the_error() {
    let err = |rtol: f64| {
        let opts = IntegratorOptions { rtol, atol: rtol, ..Default::default() };
        let tr = integrate(&mut ExpSin, 0.0, &[1.0], 20.0, &opts, &mut |_| {}).unwrap();
        (tr.y_end()[0] - 20f64.sin().exp()).abs()
    };
    let (loose, tight) = (err(1e-6), err(1e-11));
    assert!(tight < loose / 100.0, "loose {loose:e}, tight {tight:e}");
}

/// y' = y², y(0) = 1 blows up at t = 1.
struct BlowUp;
impl OdeSystem for BlowUp {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), DynamicsError> {
        dy[0] = y[0] * y[0];
        Ok(())
    }
}

#[test]
fn a_blow_up_ends_in_a_clear_error_not_a_hang() {
    let r = integrate(
        &mut BlowUp,
        0.0,
        &[1.0],
        2.0,
        &IntegratorOptions { max_steps: 100_000, ..Default::default() },
        &mut |_| {},
    );
    match r {
        Err(IntegrationError::StepSizeUnderflow { t, .. })
        | Err(IntegrationError::TooManySteps { t, .. })
        | Err(IntegrationError::NonFinite { t }) => assert!((0.9..=1.0 + 1e-9).contains(&t), "stopped at {t}"),
        other => panic!("expected a failure near t = 1, got {other:?}"),
    }
}

#[test]
fn step_limit_and_bad_options_are_reported() {
    let r = integrate(
        &mut Forced,
        0.0,
        &[1.0, 0.0],
        100.0,
        &IntegratorOptions { max_steps: 5, ..Default::default() },
        &mut |_| {},
    );
    assert!(matches!(r, Err(IntegrationError::TooManySteps { max_steps: 5, .. })), "{r:?}");
    let bad = IntegratorOptions { rtol: 0.0, ..Default::default() };
    let r = integrate(&mut Forced, 0.0, &[1.0, 0.0], 1.0, &bad, &mut |_| {});
    assert!(matches!(&r, Err(IntegrationError::InvalidOptions(m)) if m.contains("rtol")), "{r:?}");
    let r = integrate(&mut Forced, 0.0, &[1.0, 0.0], 0.0, &IntegratorOptions::default(), &mut |_| {});
    assert!(matches!(r, Err(IntegrationError::InvalidInterval { .. })));
}

struct Failing;
impl OdeSystem for Failing {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, _y: &[f64], dy: &mut [f64]) -> Result<(), DynamicsError> {
        if t > 0.5 {
            return Err(DynamicsError::Singular("singular"));
        }
        dy[0] = 1.0;
        Ok(())
    }
}

#[test]
fn right_hand_side_errors_propagate_with_the_time() {
    let r = integrate(&mut Failing, 0.0, &[0.0], 1.0, &IntegratorOptions::default(), &mut |_| {});
    match r {
        Err(IntegrationError::RightHandSide { t, source }) => {
            assert!(t > 0.5 && source == DynamicsError::Singular("singular"));
        }
        other => panic!("{other:?}"),
    }
}
