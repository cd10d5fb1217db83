//! Section 3.3's claims against the integration: the averaged mean speed (31) follows the moving
//! average of the extrema of v (Fig. 7a), the update v0 -> vbar(t) shrinks the long-time errors
//! of phi and theta (Fig. 7b, c), and the oscillations decay like t^(-2/5) and t^(-1/5) with the
//! derived prefactors d_phi, d_theta (Fig. 8).

use twistcar_papercheck::{fig7_data, fig8_data};

fn rms(t: &[f64], e: &[f64], t0: f64) -> f64 {
    let v: Vec<f64> = t.iter().zip(e).filter(|(x, _)| **x >= t0).map(|(_, y)| y * y).collect();
    (v.iter().sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn the_averaged_speed_and_the_improved_solution_follow_the_integration() {
    let d = fig7_data().unwrap();
    eprintln!("vbar vs moving average of extrema, relative RMS after t = 50: {:.2e}", d.vbar_relative_rms);
    assert!(d.vbar_relative_rms < 0.01);
    let late = 300.0;
    let (pc, pi) = (rms(&d.t, &d.phi_error_constant, late), rms(&d.t, &d.phi_error_improved, late));
    let (tc, ti) = (rms(&d.t, &d.theta_error_constant, late), rms(&d.t, &d.theta_error_improved, late));
    eprintln!("RMS errors for t >= {late}: phi {pc:.2e} -> {pi:.2e}, theta {tc:.2e} -> {ti:.2e}");
    assert!(pi < pc / 10.0, "phi: constant {pc}, improved {pi}");
    assert!(ti < tc / 4.0, "theta: constant {tc}, improved {ti}");
}

#[test]
fn long_time_decay_follows_the_derived_power_laws() {
    let d = fig8_data(3000.0).unwrap();
    eprintln!(
        "fitted decay exponents phi {:.4} (derived {}), theta {:.4} (derived {})",
        d.phi_fitted, d.phi_exponent, d.theta_fitted, d.theta_exponent
    );
    assert!((d.phi_exponent + 0.4).abs() < 1e-12 && (d.theta_exponent + 0.2).abs() < 1e-12);
    assert!((d.phi_fitted - d.phi_exponent).abs() < 0.02, "phi slope {}", d.phi_fitted);
    assert!((d.theta_fitted - d.theta_exponent).abs() < 0.02, "theta slope {}", d.theta_fitted);
    // The prefactors too: the last peaks against d t^p within 3%.
    for (peaks, dd, p, name) in
        [(&d.phi_peaks, d.d_phi, d.phi_exponent, "phi"), (&d.theta_peaks, d.d_theta, d.theta_exponent, "theta")]
    {
        let tail = &peaks[peaks.len() - 20..];
        let mean_ratio = tail.iter().map(|(t, a)| a / (dd * t.powf(p))).sum::<f64>() / tail.len() as f64;
        eprintln!("{name}: peaks / (d t^p) at t ~ 3000: {mean_ratio:.4}");
        assert!((mean_ratio - 1.0).abs() < 0.03, "{name} ratio {mean_ratio}");
    }
}
