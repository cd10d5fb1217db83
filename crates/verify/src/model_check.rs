//! Series of a model file's vehicle against the generic simulation of the same file
//! ([`FileVehicle`]), as the built-in twistcar's are checked against its dedicated simulator.

use crate::VerifyError;
use crate::{compare, eval, vanishing, FileVehicle, PointSeries, Track, VerifyReport};
use std::collections::HashMap;
use twistcar_algebra::Rational;
use twistcar_model::{GeneralReduction, ModelFile, ReducedEquations};
use twistcar_numeric::{simulate_matrix_vehicle, InputSignal, IntegratorOptions, MatrixRunSpec, ShapeInput};
use twistcar_perturb::{at_point, expand_angle, expand_general_gait_at, Configuration, Gait, Series};

/// A parameter point of a model: each declared parameter and the reduced speed v0, exact, in
/// the order they are named.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelPoint {
    /// (name, value) pairs.
    pub values: Vec<(String, Rational)>,
}

impl ModelPoint {
    /// `alpha=1/5,beta=1/2,v0=1/2`.
    pub fn label(&self) -> String {
        self.values.iter().map(|(n, q)| format!("{n}={q}")).collect::<Vec<_>>().join(",")
    }

    fn exact(&self) -> HashMap<String, Rational> {
        self.values.iter().cloned().collect()
    }
}

/// Which reduction a model's series come from.
#[derive(Clone, Copy, Debug)]
pub enum ModelReduction<'a> {
    /// The paper's reduction (one shape, two constraints, no damping), symbolic, with the
    /// reduced speed v0 in each point.
    Paper(&'a ReducedEquations),
    /// The general reduction, expanded at each point, with the initial forward speed vx0 in
    /// each point.
    General(&'a GeneralReduction),
}

/// The angle input's series (the first shape s = s0 + ε g(t), g the gait, evaluated exactly at
/// each point) against the generic simulation of the file under the same input, started where
/// the series starts: pose 0, v_x(0) the series' ε⁰ value at t = 0, the other velocities from the
/// constraints (free ones at 0).
#[allow(clippy::too_many_arguments)]
pub fn verify_model_angle(
    model: &ModelFile,
    reduction: ModelReduction<'_>,
    config: Configuration,
    gait: &Gait,
    points: &[ModelPoint],
    orders: &[usize],
    eps_list: &[f64],
    t_end: f64,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<VerifyReport, VerifyError> {
    let max_order = orders.iter().copied().max().unwrap_or(1);
    // Two orders beyond the largest, to know which omitted orders vanish: (vx, theta) per point.
    // With damping the general series carry transients exp(mu t): their rates at each point.
    let mut expansions: Vec<(Series, Series)> = Vec::new();
    let mut point_rates: Vec<[f64; 2]> = Vec::new();
    match reduction {
        ModelReduction::Paper(_) if !gait.is_sine() => {
            return Err(VerifyError::Request(format!(
                "the paper's reduction expands {} = {} + eps sin t only: verify the gait {gait} through the general reduction",
                gait.shape,
                config.phi0_name()
            )))
        }
        ModelReduction::Paper(r) => {
            let e = expand_angle(r, config, max_order + 2, &mut |_, _| {})?;
            expansions.push((e.vx, e.theta));
            point_rates.push([0.0; 2]);
        }
        ModelReduction::General(r) => {
            for p in points {
                let e = expand_general_gait_at(r, config, gait, max_order + 2, &p.exact(), &mut |_, _| {})
                    .map_err(|e| VerifyError::from(e).at(&p.label()))?;
                let mut rates = [0.0; 2];
                for (slot, mu) in rates.iter_mut().zip(&e.rates) {
                    let q = mu.eval_rational(&p.exact()).map_err(|e| VerifyError::from(e).at(&p.label()))?;
                    *slot = twistcar_algebra::rational_to_f64(&q);
                }
                expansions.push((e.vx, e.theta));
                point_rates.push(rates);
            }
        }
    }
    let expansion_of = |i: usize| &expansions[i.min(expansions.len() - 1)];
    let index = |p: &ModelPoint| points.iter().position(|q| q == p).unwrap_or(0);
    // As for the twistcar: 100x the largest integration error seen at these tolerances.
    let floor = 1e-12;
    let series_at = |p: &ModelPoint| -> Result<PointSeries, VerifyError> {
        let exact = p.exact();
        let i = index(p);
        let (vx, theta) = expansion_of(i);
        Ok(PointSeries {
            vx: at_point(vx, &exact).map_err(|e| VerifyError::from(e).at(&p.label()))?,
            theta: at_point(theta, &exact).map_err(|e| VerifyError::from(e).at(&p.label()))?,
            rates: point_rates[i.min(point_rates.len() - 1)],
        })
    };
    let track_at = |p: &ModelPoint, eps: f64, times: &[f64]| -> Result<Track, VerifyError> {
        let vehicle = FileVehicle::new(model, &p.exact())?;
        // v_x(0) is the ε⁰ term at t = 0: evaluate that term alone, not the whole series again.
        let vx_order0 = at_point(&expansion_of(index(p)).0.truncate(0), &p.exact())?;
        let vx0 = eval(&vx_order0, 0, eps, 0.0, [0.0; 2]);
        let driven = crate::gait_signal(gait, config.phi0(), eps, 1.0);
        let spec = MatrixRunSpec {
            input: ShapeInput::Angles(
                std::iter::once(driven).chain((1..model.shapes.len()).map(|_| InputSignal::constant(0.0))).collect(),
            ),
            vx_initial: vx0,
            velocities_initial: vec![],
            t_end,
            options: IntegratorOptions { rtol: 1e-13, atol: 1e-15, ..Default::default() },
        };
        let run = simulate_matrix_vehicle(&vehicle, &spec, times, &mut |_| {})
            .map_err(|e| VerifyError::from(e).at(&format!("{} at eps = {eps}", p.label())))?;
        Ok(run.samples.iter().map(|s| (s.velocity[0], s.pose[2])).collect())
    };
    let (rows, fits) =
        compare(points, &ModelPoint::label, orders, eps_list, t_end, floor, &series_at, &track_at, progress)?;
    let scope = match reduction {
        ModelReduction::Paper(_) => "identically",
        ModelReduction::General(_) => "at every point checked",
    };
    Ok(VerifyReport {
        model: Some(model.name.clone()),
        input: "angle",
        mode: None,
        configuration: config.phi0_name(),
        t_end,
        eps: eps_list.to_vec(),
        orders: orders.to_vec(),
        accuracy_floor: floor,
        rows,
        fits,
        vanishing_orders: vanishing(
            &expansions.iter().map(|(a, b)| (a, b)).collect::<Vec<_>>(),
            scope,
            max_order + 2,
            "(derived from the series)",
        ),
        notes: std::iter::once(format!(
            "simulated through the generic path: the entries of {} as written, evaluated in floating point, \
             the constrained equations solved at every step",
            model.name
        ))
        .chain((!gait.is_sine()).then(|| {
            format!(
                "gait: {} = {} + eps*({}), the same input in the series and the simulation",
                gait.shape,
                config.phi0_name(),
                twistcar_perturb::waveform_text(&gait.waveform)
            )
        }))
        .collect(),
        long_time: Vec::new(),
    })
}
