//! Sampling while integrating (memory independent of the step count) gives exactly the values
//! of the stored dense trajectory.

use twistcar_numeric::InputSignal;
use twistcar_paper_vehicle::{simulate, simulate_samples, Actuation, SimulationSpec, Summary};

fn specs() -> Vec<SimulationSpec> {
    let mut triangle = SimulationSpec::paper_fig2(12.0);
    triangle.actuation = Actuation::Angle { phi: InputSignal::triangle(0.0, 0.925, 1.0, 0.0) };
    let mut torque = SimulationSpec::paper_fig2(15.0);
    torque.actuation =
        Actuation::Torque { tau: InputSignal::sine(0.0, 1.0, 1.0, 0.0), phi_initial: 0.0, phidot_initial: 0.0 };
    vec![SimulationSpec::paper_fig2(20.0), triangle, torque]
}

#[test]
fn streamed_samples_equal_the_dense_trajectory_bit_for_bit() {
    for spec in specs() {
        let stored = simulate(&spec, &mut |_| {}).unwrap();
        let grid: Vec<f64> = (0..=400).map(|i| spec.t_end * i as f64 / 400.0).collect();
        // Unsorted, repeated, at the ends and at the triangle's corners (pi/2 + k pi).
        let picks = [spec.t_end, 0.0, 3.0, std::f64::consts::FRAC_PI_2, 3.0, 1.5 * std::f64::consts::PI];
        let run = simulate_samples(&spec, &[&grid, &picks], &mut |_| {}).unwrap();
        assert_eq!(run.stats, stored.trajectory.stats);
        for (times, got) in [&grid[..], &picks[..]].iter().zip(&run.samples) {
            assert_eq!(times.len(), got.len());
            for (t, s) in times.iter().zip(got) {
                assert_eq!(Some(*s), stored.sample(*t), "t = {t}");
            }
        }
        let summary = Summary::of(&run.samples[0], run.stats);
        assert_eq!(summary, stored.summary(401));
    }
}

#[test]
fn times_outside_the_run_are_an_error() {
    let spec = SimulationSpec::paper_fig2(5.0);
    assert!(simulate_samples(&spec, &[&[6.0]], &mut |_| {}).is_err());
    assert!(simulate_samples(&spec, &[&[f64::NAN]], &mut |_| {}).is_err());
}
