//! The paper's figures that put the engine's series beside the simulations: Fig. 5 (angle
//! input) and Figs. 6–8 (torque input). The curves come from `twistcar-verify`; this module only
//! draws them. All quantities are nondimensional (lengths in l = l1 + l2, time in 1/ω), and the
//! labels say so.

use crate::paper::FigureFile;
use crate::plot::{write_csv, LinePlot, LineStyle, Series};
use crate::FigureError;
use std::path::Path;

fn zip(a: &[f64], b: &[f64]) -> Vec<(f64, f64)> {
    a.iter().copied().zip(b.iter().copied()).collect()
}

fn failed(what: &str) -> impl Fn(twistcar_verify::VerifyError) -> FigureError + '_ {
    move |e| FigureError::Simulation(format!("{what}: {e}"))
}

/// Nondimensional time axis.
const T_AXIS: &str = "t  [1/ω]";

/// Writes Figs. 5a–c, 6a–c, 7a–c and 8 with their CSV into `dir`; `progress(what, fraction)`.
pub fn series_figures(dir: &Path, progress: &mut dyn FnMut(&str, f64)) -> Result<Vec<FigureFile>, FigureError> {
    twistcar_files::create_dir(dir).map_err(FigureError::File)?;
    let mut out = fig5(dir, progress)?;
    progress("figs. 6-8 (torque input, t up to 3000)", 0.0);
    out.extend(torque_figures(dir)?);
    Ok(out)
}

fn plot(dir: &Path, name: &str, plot: LinePlot, height: u32, description: &str) -> Result<FigureFile, FigureError> {
    let path = dir.join(format!("{name}.svg"));
    plot.write_svg(&path, 800, height)?;
    Ok(FigureFile { path, description: description.to_string() })
}

fn fig5(dir: &Path, progress: &mut dyn FnMut(&str, f64)) -> Result<Vec<FigureFile>, FigureError> {
    let d = twistcar_papercheck::fig5_data(&mut |k, n| progress("fig5c sweep", k as f64 / n as f64))
        .map_err(failed("fig. 5"))?;
    let mut out = Vec::new();
    let plots = [
        (
            "fig5a_theta",
            format!("Fig. 5a  θ(t): simulation vs the series through ε³ (17); ε = {}, α = 0.2, β = 0.5", d.eps),
            "θ  [rad]",
            &d.theta_simulated,
            &d.theta_series,
            "series through ε³",
            "Fig. 5a: series vs simulation",
        ),
        (
            "fig5b_vx",
            format!("Fig. 5b  v_x(t): simulation vs the series through ε² (16); ε = {}", d.eps),
            "v_x  [l ω]",
            &d.vx_simulated,
            &d.vx_series,
            "series through ε²",
            "Fig. 5b: series vs simulation",
        ),
    ];
    for (name, title, y_label, sim, ser, label, description) in plots {
        out.push(plot(
            dir,
            name,
            LinePlot {
                title,
                x_label: T_AXIS.into(),
                y_label: y_label.into(),
                series: vec![
                    Series::solid("simulation", zip(&d.t, sim)),
                    Series::solid(label, zip(&d.t, ser)).with_style(LineStyle::Dashed),
                ],
                ..Default::default()
            },
            420,
            description,
        )?);
        let rows: Vec<Vec<f64>> = d.t.iter().zip(sim.iter().zip(ser)).map(|(t, (a, b))| vec![*t, *a, *b]).collect();
        write_csv(&dir.join(format!("{name}.csv")), &["t", "simulation", "series"], &rows)?;
    }
    let lg = |v: &[f64]| d.eps_sweep.iter().zip(v).map(|(e, a)| (*e, a.abs())).collect::<Vec<_>>();
    // The simulation as markers, the laws as lines: the order-6 law lies on the markers.
    out.push(plot(
        dir,
        "fig5c_mean_acceleration",
        LinePlot {
            title: "Fig. 5c  mean forward acceleration vs ε (log-log), α = 0.2, β = 0.5".into(),
            x_label: "ε  [rad]".into(),
            y_label: "|mean forward acceleration|  [l ω²]".into(),
            series: vec![
                Series::solid("simulation (least-squares slope of v_x)", lg(&d.mean_acceleration_simulated))
                    .with_style(LineStyle::Circles),
                Series::solid("a₂ ε²", lg(&d.mean_acceleration_eps2)).with_style(LineStyle::Dashed),
                Series::solid("a₂ ε² + a₄ ε⁴ + a₆ ε⁶", lg(&d.mean_acceleration_order6)).with_width(1),
            ],
            log_x: true,
            log_y: true,
            ..Default::default()
        },
        520,
        "Fig. 5c: mean acceleration, simulation vs eps^2 and order-6 laws",
    )?);
    let rows: Vec<Vec<f64>> = (0..d.eps_sweep.len())
        .map(|i| {
            vec![
                d.eps_sweep[i],
                d.mean_acceleration_simulated[i],
                d.mean_acceleration_eps2[i],
                d.mean_acceleration_order6[i],
            ]
        })
        .collect();
    write_csv(&dir.join("fig5c_mean_acceleration.csv"), &["eps", "simulated", "eps2_law", "order6_law"], &rows)?;
    Ok(out)
}

fn torque_figures(dir: &Path) -> Result<Vec<FigureFile>, FigureError> {
    let mut out = Vec::new();
    let d6 = twistcar_papercheck::fig6_data().map_err(failed("fig. 6"))?;
    for (name, what, y_label, sim, ser, eq) in [
        ("fig6a_vx", "v_x", "v_x  [l ω]", &d6.vx_simulated, &d6.vx_series, "(26)"),
        ("fig6b_phi", "φ", "φ  [rad]", &d6.phi_simulated, &d6.phi_series, "(22)"),
        ("fig6c_theta", "θ", "θ  [rad]", &d6.theta_simulated, &d6.theta_series, "(25)"),
    ] {
        out.push(plot(
            dir,
            name,
            LinePlot {
                title: format!(
                    "Fig. 6  {what}(t) under torque τ = ε sin t: simulation vs the steady series {eq}; ε = {}, v₀ = {}",
                    d6.eps, d6.v0
                ),
                x_label: T_AXIS.into(),
                y_label: y_label.into(),
                series: vec![
                    Series::solid("simulation", zip(&d6.t, sim)),
                    Series::solid(format!("steady series {eq}"), zip(&d6.t, ser)).with_style(LineStyle::Dashed),
                ],
                ..Default::default()
            },
            420,
            "Fig. 6: torque input, simulation vs the leading-order steady solution",
        )?);
        let rows: Vec<Vec<f64>> = d6.t.iter().zip(sim.iter().zip(ser)).map(|(t, (a, b))| vec![*t, *a, *b]).collect();
        write_csv(&dir.join(format!("{name}.csv")), &["t", "simulation", "series"], &rows)?;
    }
    let d7 = twistcar_papercheck::fig7_data().map_err(failed("fig. 7"))?;
    // The oscillation is a faint band; the mean-speed curves are drawn over it, heavier.
    out.push(plot(
        dir,
        "fig7a_mean_speed",
        LinePlot {
            title: format!(
                "Fig. 7a  speed v(t), its extrema and their moving average, and v̄(t) of (31); ε = {}, v̄₀ = {}",
                d7.eps, d7.vbar0
            ),
            x_label: T_AXIS.into(),
            y_label: "v  [l ω]".into(),
            series: vec![
                Series::solid("simulation v(t)", zip(&d7.t, &d7.v_simulated)).with_width(1).faint(),
                Series::solid("extrema of v", d7.extrema.clone()).with_style(LineStyle::Crosses).with_width(1).faint(),
                Series::solid("moving average of the extrema", d7.moving_average.clone())
                    .with_style(LineStyle::Circles)
                    .with_width(2),
                Series::solid("v̄(t) from (31)", zip(&d7.t, &d7.vbar)).with_style(LineStyle::Dashed).with_width(3),
            ],
            ..Default::default()
        },
        420,
        "Fig. 7a: mean speed, simulation vs the averaged (31)",
    )?);
    for (name, what, c, i) in [
        ("fig7b_phi_error", "φ", &d7.phi_error_constant, &d7.phi_error_improved),
        ("fig7c_theta_error", "θ", &d7.theta_error_constant, &d7.theta_error_improved),
    ] {
        out.push(plot(
            dir,
            name,
            LinePlot {
                title: format!("Fig. 7  error of the leading-order {what}: constant v₀ vs v₀ → v̄(t)"),
                x_label: T_AXIS.into(),
                y_label: format!("|error of {what}|  [rad]"),
                // The error oscillates 64 times over the window: its |value| faint, and the
                // largest |value| of each period of the input as the curve to read.
                series: vec![
                    Series::solid("", zip(&d7.t, &magnitudes(c))).with_width(1).faint().with_colour(0),
                    Series::solid("", zip(&d7.t, &magnitudes(i))).with_width(1).faint().with_colour(1),
                    Series::solid("constant v₀: largest |error| of each period", envelope(&d7.t, c)).with_colour(0),
                    Series::solid("v₀ → v̄(t): largest |error| of each period", envelope(&d7.t, i))
                        .with_style(LineStyle::Dashed)
                        .with_colour(1),
                ],
                ..Default::default()
            },
            420,
            "Fig. 7b/c: errors of the leading-order solution, constant v0 vs vbar(t)",
        )?);
    }
    let rows: Vec<Vec<f64>> = (0..d7.t.len())
        .map(|k| {
            vec![
                d7.t[k],
                d7.v_simulated[k],
                d7.vbar[k],
                d7.phi_error_constant[k],
                d7.phi_error_improved[k],
                d7.theta_error_constant[k],
                d7.theta_error_improved[k],
            ]
        })
        .collect();
    write_csv(
        &dir.join("fig7.csv"),
        &["t", "v", "vbar", "phi_error_constant", "phi_error_improved", "theta_error_constant", "theta_error_improved"],
        &rows,
    )?;
    let d8 = twistcar_papercheck::fig8_data(3000.0).map_err(failed("fig. 8"))?;
    let law = |d: f64, e: f64| {
        (1..=60).map(|i| 10f64.powf(i as f64 * 3.5 / 60.0)).map(|t| (t, d * t.powf(e))).collect::<Vec<_>>()
    };
    out.push(plot(
        dir,
        "fig8_decay",
        LinePlot {
            title: format!(
                "Fig. 8  peaks of |φ| and |θ − mean| (ε = {}, v̄₀ = {}): fitted slopes {:.3}, {:.3}",
                d8.eps, d8.vbar0, d8.phi_fitted, d8.theta_fitted
            ),
            x_label: "t  [1/ω]".into(),
            y_label: "amplitude  [rad]".into(),
            series: vec![
                Series::solid("peaks of |φ|", d8.phi_peaks.clone()).with_style(LineStyle::Crosses),
                Series::solid("peaks of |θ − mean|", d8.theta_peaks.clone()).with_style(LineStyle::Crosses),
                Series::solid(format!("d_φ t^({:.1})", d8.phi_exponent), law(d8.d_phi, d8.phi_exponent))
                    .with_style(LineStyle::Dashed),
                Series::solid(format!("d_θ t^({:.1})", d8.theta_exponent), law(d8.d_theta, d8.theta_exponent))
                    .with_style(LineStyle::Dashed),
            ],
            log_x: true,
            log_y: true,
            ..Default::default()
        },
        420,
        "Fig. 8: long-time decay of the oscillations against t^(-2/5), t^(-1/5)",
    )?);
    let rows: Vec<Vec<f64>> = d8.phi_peaks.iter().map(|(t, a)| vec![*t, *a]).collect();
    write_csv(&dir.join("fig8_phi_peaks.csv"), &["t", "abs_phi"], &rows)?;
    let rows: Vec<Vec<f64>> = d8.theta_peaks.iter().map(|(t, a)| vec![*t, *a]).collect();
    write_csv(&dir.join("fig8_theta_peaks.csv"), &["t", "theta_amplitude"], &rows)?;
    Ok(out)
}

/// |e| of each sample.
fn magnitudes(e: &[f64]) -> Vec<f64> {
    e.iter().map(|x| x.abs()).collect()
}

/// The largest |e| of each period 2π of the input, at the time it is reached; a last period
/// sampled over less than half its length is left out (its largest value is no envelope).
fn envelope(t: &[f64], e: &[f64]) -> Vec<(f64, f64)> {
    let period_of = |t: f64| (t / std::f64::consts::TAU).floor() as i64;
    let mut out: Vec<(f64, f64)> = Vec::new();
    // (period, first time in it, time of the largest |e|, that |e|)
    let mut current: Option<(i64, f64, f64, f64)> = None;
    for (&ti, &ei) in t.iter().zip(e) {
        match current {
            Some((p, first, tm, m)) if p == period_of(ti) => {
                if ei.abs() > m {
                    current = Some((p, first, ti, ei.abs()));
                } else {
                    current = Some((p, first, tm, m));
                }
            }
            _ => {
                if let Some((_, _, tm, m)) = current {
                    out.push((tm, m));
                }
                current = Some((period_of(ti), ti, ti, ei.abs()));
            }
        }
    }
    if let (Some((_, first, tm, m)), Some(&last)) = (current, t.last()) {
        if last - first >= 0.5 * std::f64::consts::TAU {
            out.push((tm, m));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_envelope_is_the_largest_magnitude_of_each_period() {
        let t: Vec<f64> = (0..=400).map(|k| k as f64 * 0.05 * std::f64::consts::PI).collect();
        let e: Vec<f64> = t.iter().map(|t| (1.0 + t) * (3.0 * t).sin()).collect();
        let env = super::envelope(&t, &e);
        assert_eq!(env.len(), 10, "t from 0 to 20 pi: ten periods (the last sample alone is no period)");
        for w in env.windows(2) {
            assert!(w[1].1 > w[0].1, "growing amplitude: {env:?}");
        }
        let (tm, m) = env[3];
        assert!((m - (1.0 + tm)).abs() < 0.02 * m, "near the peak of |sin 3t|: {tm} {m}");
    }
}
