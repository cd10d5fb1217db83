//! Section 2.2's observations, measured on simulations of the nominal vehicle.

use std::f64::consts::PI;
use twistcar_numeric::*;
use twistcar_paper_vehicle::*;

fn run(actuation: Actuation, l3: f64, t_end: f64) -> Simulation {
    let mut spec = SimulationSpec::paper_fig2(t_end);
    spec.actuation = actuation;
    spec.vehicle.l3 = l3;
    simulate(&spec, &mut |_| {}).unwrap()
}

/// Amplitude of the harmonic e^{i k t} in a detrended signal over whole periods.
fn harmonic_amplitude(ts: &[f64], ys: &[f64], k: f64) -> f64 {
    let slope = least_squares_slope(ts, ys);
    let n = ts.len() as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (t, y) in ts.iter().zip(ys) {
        let y = y - slope * t;
        re += y * (k * t).cos();
        im += y * (k * t).sin();
    }
    2.0 * (re * re + im * im).sqrt() / n
}

fn window<'a>(s: &'a [Sample], a: f64, b: f64) -> impl Iterator<Item = &'a Sample> + 'a {
    s.iter().filter(move |x| x.t >= a && x.t <= b)
}

fn peak_to_peak(it: impl Iterator<Item = f64>) -> f64 {
    let (lo, hi) = it.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    hi - lo
}

#[test]
fn fig2_forward_speed_oscillates_at_twice_the_input_frequency() {
    let sim = run(Actuation::Angle { phi: InputSignal::sine(0.0, 0.6, 1.0, 0.0) }, 0.2, 6.0 * PI);
    // Skip the first period (start-up), keep two whole periods.
    let s: Vec<Sample> = sim.uniform_samples(6001).into_iter().filter(|x| x.t >= 2.0 * PI - 1e-9).collect();
    let ts: Vec<f64> = s.iter().map(|x| x.t).collect();
    let vx: Vec<f64> = s.iter().map(|x| x.vx).collect();
    let (a1, a2) = (harmonic_amplitude(&ts, &vx, 1.0), harmonic_amplitude(&ts, &vx, 2.0));
    assert!(a2 > 5.0 * a1, "amplitude at omega {a1:e}, at 2 omega {a2:e}");
    assert!(least_squares_slope(&ts, &vx) > 0.0, "TC accelerates forward");
}

#[test]
fn fig2_body_angle_oscillations_grow() {
    let sim = run(Actuation::Angle { phi: InputSignal::sine(0.0, 0.6, 1.0, 0.0) }, 0.2, 6.0 * PI);
    let s = sim.uniform_samples(6001);
    let first = peak_to_peak(window(&s, 0.0, 2.0 * PI).map(|x| x.theta));
    let third = peak_to_peak(window(&s, 4.0 * PI, 6.0 * PI).map(|x| x.theta));
    assert!(third > 1.2 * first, "theta peak-to-peak: period 1 {first}, period 3 {third}");
}

#[test]
fn fig3_roller_racer_reverses_with_the_steering_link_length() {
    let phi = || Actuation::Angle { phi: InputSignal::sine(PI, 0.6, 1.0, 0.0) };
    let slope = |l3: f64| run(phi(), l3, 8.0 * PI).summary(8001).mean_forward_acceleration;
    let (short, long) = (slope(0.2), slope(0.6));
    assert!(short < 0.0, "l3 = 0.2 should move backwards, mean acceleration {short}");
    assert!(long > 0.0, "l3 = 0.6 should move forwards, mean acceleration {long}");
}

#[test]
fn fig4_torque_input_from_twistcar_configuration_decays() {
    let sim = run(
        Actuation::Torque { tau: InputSignal::sine(0.0, 1.0, 1.0, 0.0), phi_initial: 0.0, phidot_initial: 0.0 },
        0.2,
        80.0,
    );
    let s = sim.uniform_samples(8001);
    for (name, f) in [("phi", (|x: &Sample| x.phi) as fn(&Sample) -> f64), ("theta", |x: &Sample| x.theta)] {
        let early = peak_to_peak(window(&s, 10.0, 10.0 + 2.0 * PI).map(f));
        let late = peak_to_peak(window(&s, 80.0 - 2.0 * PI, 80.0).map(f));
        assert!(late < 0.8 * early, "{name}: early {early}, late {late}");
    }
}

#[test]
fn fig4_torque_input_from_roller_racer_flips_to_oscillate_about_two_pi() {
    let sim = run(
        Actuation::Torque { tau: InputSignal::sine(0.0, 1.0, 1.0, 0.0), phi_initial: PI, phidot_initial: 0.0 },
        0.2,
        60.0,
    );
    let s = sim.uniform_samples(6001);
    let late: Vec<f64> = window(&s, 60.0 - 4.0 * PI, 60.0).map(|x| x.phi).collect();
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    assert!((mean - 2.0 * PI).abs() < 0.5, "late mean of phi {mean}");
    assert!(late.iter().all(|p| (p - PI).abs() > 1.0), "phi must have left pi");
}
