//! Parameter points where the generic torque formula degenerates (issue 14): coinciding
//! eigenvalues at alpha = beta, and the vehicle at rest (v0 = 0, both eigenvalues zero). The
//! series expanded at the point itself (Jordan basis, t e^(mu t) terms) converges to the
//! integration of the full model at the order it predicts.

use twistcar_papercheck::{verify_torque, ParameterPoint};
use twistcar_perturb::{Configuration, TorqueMode};

fn check(points: &[ParameterPoint], eps: &[f64]) {
    let orders = [1, 2, 3];
    let report =
        verify_torque(Configuration::Zero, TorqueMode::Full, points, &orders, eps, 4.0, &mut |_, _| {}).unwrap();
    assert_eq!(report.fits.len(), points.len() * orders.len() * 2);
    for f in &report.fits {
        assert!(f.agrees, "{f:?}");
    }
}

#[test]
fn coinciding_eigenvalues() {
    let points = [
        ParameterPoint { alpha: (1, 2), beta: (1, 2), v0: (1, 1) },
        ParameterPoint { alpha: (3, 10), beta: (3, 10), v0: (1, 2) },
    ];
    check(&points, &[0.0025, 0.005, 0.01, 0.02]);
}

#[test]
fn vehicle_at_rest() {
    // At rest nothing damps the steering: the coefficients grow like t and are large, so the
    // asymptotic range of eps is smaller.
    check(&[ParameterPoint { alpha: (1, 5), beta: (1, 2), v0: (0, 1) }], &[0.00025, 0.0005, 0.001, 0.002]);
}
