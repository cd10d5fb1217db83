//! The paper's simulation figures: Fig. 2 (TC, angle input), Fig. 3 (RR, two l3), Fig. 4 (torque).

use crate::plot::{write_csv, LinePlot, LineStyle, Series, VehicleSnapshot};
use crate::FigureError;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use twistcar_numeric::InputSignal;
use twistcar_paper_vehicle::{simulate, Actuation, Sample, Simulation, SimulationSpec, Vehicle};

/// A written file and what it shows.
#[derive(Clone, Debug)]
pub struct FigureFile {
    /// Where the SVG was written.
    pub path: PathBuf,
    /// One line saying what it shows.
    pub description: String,
}

fn run(spec: &SimulationSpec, progress: &mut dyn FnMut(&str, f64), name: &str) -> Result<Simulation, FigureError> {
    simulate(spec, &mut |f| progress(name, f)).map_err(|e| FigureError::Simulation(format!("{name}: {e}")))
}

fn xy(samples: &[Sample], f: impl Fn(&Sample) -> f64) -> Vec<(f64, f64)> {
    samples.iter().map(|s| (s.t, f(s))).collect()
}

/// The vehicle at a sample, drawn `scale` times its size about p (so it stays readable beside a
/// long trajectory; the title says when it is enlarged).
fn snapshot(v: &Vehicle, s: &Sample, scale: f64, label: &'static str) -> VehicleSnapshot {
    let p = (s.x, s.y);
    let points = v.outline(&s.q()).map(|(x, y)| (p.0 + scale * (x - p.0), p.1 + scale * (y - p.1)));
    VehicleSnapshot { points, headings: (s.theta, s.theta + s.phi), axle_half_width: 0.12 * scale, label }
}

fn samples_csv(path: &Path, samples: &[Sample]) -> Result<(), FigureError> {
    let rows: Vec<Vec<f64>> = samples.iter().map(|s| s.values().to_vec()).collect();
    write_csv(path, &Sample::COLUMNS, &rows)
}

/// Runs the simulations behind Figs. 2, 3 and 4 of the paper and writes SVG plots and CSV data
/// into `out`. `progress(name, fraction)` reports each run.
pub fn paper_figures(out: &Path, progress: &mut dyn FnMut(&str, f64)) -> Result<Vec<FigureFile>, FigureError> {
    twistcar_files::create_dir(out).map_err(FigureError::File)?;
    let mut files = Vec::new();
    let mut emit = |plot: &LinePlot, name: &str, what: &str| -> Result<(), FigureError> {
        let path = out.join(format!("{name}.svg"));
        plot.write_svg(&path, 800, if plot.equal_aspect { 640 } else { 420 })?;
        files.push(FigureFile { path, description: what.to_string() });
        Ok(())
    };

    // Fig. 2: TC under φ = 0.6 sin t, snapshots at t = 0, 2π, 4π, 6π.
    let t2 = 6.0 * PI;
    let fig2 = run(&SimulationSpec::paper_fig2(t2), progress, "fig2")?;
    let s2 = fig2.uniform_samples(2001);
    samples_csv(&out.join("fig2.csv"), &s2)?;
    let veh = fig2.spec.vehicle;
    emit(
        &LinePlot {
            title: "Fig. 2a  forward speed v_x(t), φ = 0.6 sin t (twistcar, nominal vehicle)".into(),
            x_label: "t [s]".into(),
            y_label: "v_x [m/s]".into(),
            series: vec![Series::solid("", xy(&s2, |s| s.vx))],
            ..Default::default()
        },
        "fig2a_vx",
        "Fig. 2a: forward speed under steering-angle input (TC)",
    )?;
    emit(
        &LinePlot {
            title: "Fig. 2b  body angle θ(t), φ = 0.6 sin t".into(),
            x_label: "t [s]".into(),
            y_label: "θ [rad]".into(),
            series: vec![Series::solid("", xy(&s2, |s| s.theta))],
            ..Default::default()
        },
        "fig2b_theta",
        "Fig. 2b: body angle, diverging oscillations",
    )?;
    let snaps: Vec<VehicleSnapshot> = (0..4)
        .filter_map(|k| fig2.sample(2.0 * PI * k as f64).map(|s| (k, s)))
        .map(|(k, s)| snapshot(&veh, &s, 1.0, ["t = 0", "t = 2π", "t = 4π", "t = 6π"][k]))
        .collect();
    emit(
        &LinePlot {
            title: "Fig. 2c  trajectory of p, vehicle at t = 0, 2π, 4π, 6π s (earlier: lighter)".into(),
            x_label: "x [m]".into(),
            y_label: "y [m]".into(),
            series: vec![Series::solid("trajectory of p", s2.iter().map(|s| (s.x, s.y)).collect())],
            equal_aspect: true,
            snapshots: snaps,
            ..Default::default()
        },
        "fig2c_trajectory",
        "Fig. 2c: trajectory of p with vehicle snapshots",
    )?;

    // Fig. 3: RR, φ = π + 0.6 sin t, l3 = 0.2 (solid) and 0.6 (dashed).
    let mut series = Vec::new();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (k, l3) in [0.2, 0.6].into_iter().enumerate() {
        let mut spec = SimulationSpec::paper_fig2(6.0 * PI);
        spec.vehicle.l3 = l3;
        spec.actuation = Actuation::Angle { phi: InputSignal::sine(PI, 0.6, 1.0, 0.0) };
        let sim = run(&spec, progress, &format!("fig3 l3={l3}"))?;
        let s = sim.uniform_samples(2001);
        if k == 0 {
            rows = s.iter().map(|x| vec![x.t, x.vx]).collect();
        } else {
            for (r, x) in rows.iter_mut().zip(&s) {
                r.push(x.vx);
            }
        }
        let style = if k == 0 { LineStyle::Solid } else { LineStyle::Dashed };
        series.push(Series::solid(format!("l3 = {l3} m"), xy(&s, |x| x.vx)).with_style(style));
    }
    write_csv(&out.join("fig3.csv"), &["t", "vx_l3_0.2", "vx_l3_0.6"], &rows)?;
    emit(
        &LinePlot {
            title: "Fig. 3  v_x(t) of the roller racer, φ = π + 0.6 sin t".into(),
            x_label: "t [s]".into(),
            y_label: "v_x [m/s]".into(),
            series,
            ..Default::default()
        },
        "fig3_vx",
        "Fig. 3: direction reversal of the roller racer with l3",
    )?;

    // Fig. 4: τ = sin t N·m from rest, φ(0) = 0 and φ(0) = π.
    let t4 = 60.0;
    let torque = |phi0: f64| {
        let mut spec = SimulationSpec::paper_fig2(t4);
        spec.actuation =
            Actuation::Torque { tau: InputSignal::sine(0.0, 1.0, 1.0, 0.0), phi_initial: phi0, phidot_initial: 0.0 };
        spec
    };
    let tc = run(&torque(0.0), progress, "fig4 phi0=0")?;
    let rr = run(&torque(PI), progress, "fig4 phi0=pi")?;
    let (stc, srr) = (tc.uniform_samples(3001), rr.uniform_samples(3001));
    samples_csv(&out.join("fig4_phi0_0.csv"), &stc)?;
    samples_csv(&out.join("fig4_phi0_pi.csv"), &srr)?;
    emit(
        &LinePlot {
            title: "Fig. 4a  angles under torque τ = sin t N·m".into(),
            x_label: "t [s]".into(),
            y_label: "angle [rad]".into(),
            series: vec![
                Series::solid("θ, φ(0) = 0", xy(&stc, |s| s.theta)),
                Series::solid("φ, φ(0) = 0", xy(&stc, |s| s.phi)).with_style(LineStyle::Dashed),
                Series::solid("φ, φ(0) = π", xy(&srr, |s| s.phi)).with_style(LineStyle::Dotted),
            ],
            ..Default::default()
        },
        "fig4a_angles",
        "Fig. 4a: decaying angles from phi(0)=0; flip from pi to 2 pi",
    )?;
    let snaps: Vec<VehicleSnapshot> = (0..=4)
        .filter_map(|k| tc.sample(t4 * k as f64 / 4.0).map(|s| (k, s)))
        .map(|(k, s)| snapshot(&tc.spec.vehicle, &s, 4.0, ["t = 0", "t = 15 s", "t = 30 s", "t = 45 s", "t = 60 s"][k]))
        .collect();
    emit(
        &LinePlot {
            title: "Fig. 4b  trajectory of p under τ = sin t N·m, φ(0) = 0; vehicle at t = 0, 15, 30, 45, 60 s, drawn 4× enlarged".into(),
            x_label: "x [m]".into(),
            y_label: "y [m]".into(),
            series: vec![Series::solid("trajectory of p", stc.iter().map(|s| (s.x, s.y)).collect())],
            equal_aspect: true,
            snapshots: snaps,
            ..Default::default()
        },
        "fig4b_trajectory",
        "Fig. 4b: trajectory and snapshots under torque input",
    )?;
    emit(
        &LinePlot {
            title: "Fig. 4c  forward speed v_x(t) under τ = sin t N·m, φ(0) = 0".into(),
            x_label: "t [s]".into(),
            y_label: "v_x [m/s]".into(),
            series: vec![Series::solid("", xy(&stc, |s| s.vx))],
            ..Default::default()
        },
        "fig4c_vx",
        "Fig. 4c: forward speed under torque input",
    )?;
    Ok(files)
}
