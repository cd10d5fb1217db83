//! Series of a model file's vehicle against the generic simulation of the same file
//! ([`FileVehicle`]), as the default vehicle's are checked against its dedicated simulator (`twistcar-papercheck`).

use crate::VerifyError;
use crate::{compare, eval, vanishing, FileVehicle, PointQuantity, PointSeries, Track, VerifyReport};
use std::collections::HashMap;
use twistcar_algebra::Rational;

use twistcar_numeric::{
    simulate_matrix_vehicle, InputSignal, IntegratorOptions, MatrixRunSpec, ShapeDrive, ShapeInput,
};
use twistcar_perturb::{
    at_point, expand, ExpansionAngle, Gait, Input, Problem, Route, Series, Solution, TorqueMode, HALF_ANGLE_TANGENT,
};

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

/// A point's expansion for floating point: series in Q(√D) with √D a rational within 2^−120 of
/// it, or where the rates are complex, v_x and θ in real forms.
fn evaluable(e: twistcar_perturb::Expansion, p: &ModelPoint) -> Result<PointExpansion, VerifyError> {
    let at_p = |e: twistcar_perturb::ProblemError| VerifyError::from(e).at(&p.label());
    let forms = e.real_forms().map_err(at_p)?;
    let e = if forms.is_some() { e } else { e.in_floating_point().map_err(at_p)? };
    point_expansion(e.solution, p, forms)
}

/// A point's series as the comparison reads them, from the expansion there (or the shared
/// symbolic one).
fn point_expansion(
    solution: Solution,
    p: &ModelPoint,
    forms: Option<twistcar_perturb::RealForms>,
) -> Result<PointExpansion, VerifyError> {
    Ok(match (solution, forms) {
        (Solution::Angle(e), _) => {
            let e = *e;
            let none: [twistcar_algebra::RationalFunction; 0] = [];
            PointExpansion::of_paper(e.vx, e.theta, e.phi, &none, Vec::new())
        }
        (Solution::General(e), Some(forms)) => {
            // Complex rates: v_x and θ compared in real forms; the start (the base state, order 0)
            // needs no rate. The rates' real parts say whether a transient grows.
            let real = |name: &str| {
                forms
                    .quantity(name)
                    .cloned()
                    .map(|s| PointQuantity::Real(s, forms.rates.collapsed_rates(), forms.rates.omega()))
            };
            let missing = || VerifyError::Request("the real forms lack v_x or theta".into());
            let (vx_real, theta_real) = (real("vx").ok_or_else(missing)?, real("theta").ok_or_else(missing)?);
            let e = *e;
            let rates = forms.rates.real_parts.iter().map(twistcar_algebra::rational_to_f64).collect();
            let base = |s: &Series| s.truncate(0);
            PointExpansion {
                shape: base(&e.phi),
                shape_rate: base(&e.phi),
                other_shapes: e.other_shapes.iter().map(|(_, x)| (base(x), base(x))).collect(),
                vx: e.vx,
                theta: e.theta,
                free: Vec::new(),
                rates,
                real: Some((vx_real, theta_real)),
            }
        }
        (Solution::Torque(e), _) => {
            let e = *e;
            let rates = rates_at(&e.linearization.eigenvalues, p)?;
            PointExpansion::of_paper(e.vx, e.theta, e.phi, &e.linearization.eigenvalues, rates)
        }
        (Solution::General(e), None) => {
            let e = *e;
            let rates = rates_at(&e.rates, p)?;
            let mut free = Vec::new();
            if e.momenta.iter().any(|v| v == "vy") {
                free.push((1, e.vy.clone()));
            }
            if e.momenta.iter().any(|v| v == "thetadot") {
                free.push((2, e.thetadot.clone()));
            }
            let shape_rate = rate_of(&e.phi, &e.rates);
            let other_shapes = e.other_shapes.iter().map(|(_, x)| (x.clone(), rate_of(x, &e.rates))).collect();
            PointExpansion { vx: e.vx, theta: e.theta, shape: e.phi, shape_rate, other_shapes, free, rates, real: None }
        }
    })
}

/// How a model's simulation is driven and started (where its series start), for
/// [`verify_model`] and [`simulate_model`].
struct RunSetup<'a> {
    model: &'a twistcar_model::ModelFile,
    input: ModelInput<'a>,
    /// The series' order (a steady solution starts at its whole value).
    n: usize,
}

impl RunSetup<'_> {
    /// The run at point `p` and amplitude `eps` on [0, t_end], the first shape about `first_offset`;
    /// and the angle θ(0) the simulation's θ is offset by.
    fn spec(
        &self,
        e: &PointExpansion,
        p: &ModelPoint,
        eps: f64,
        t_end: f64,
        first_offset: f64,
        options: IntegratorOptions,
    ) -> Result<(MatrixRunSpec, f64), VerifyError> {
        // The value at t = 0 of a series: its eps^0 term from the base state, all of it for the
        // steady torque solution (which starts off the base state).
        let (model, input) = (self.model, self.input);
        let whole = matches!(input, ModelInput::Torque(TorqueMode::Steady, _));
        let start = |s: &Series| -> Result<f64, VerifyError> {
            let order = if whole { self.n } else { 0 };
            Ok(eval(
                &at_point(&s.truncate(order), &p.exact()).map_err(|err| VerifyError::from(err).at(&p.label()))?,
                order,
                eps,
                0.0,
                &e.rates,
            ))
        };
        // Each shape's angle: its gait about its operating angle (s0 for the first, 0 for the
        // others), or held there.
        let angles = |gaits: &[&Gait]| -> Vec<InputSignal> {
            model
                .shapes
                .iter()
                .enumerate()
                .map(|(i, shape)| {
                    let about = if i == 0 { first_offset } else { 0.0 };
                    match gaits.iter().find(|g| &g.shape == shape) {
                        Some(g) => crate::gait_signal(g, about, eps, 1.0),
                        None => InputSignal::constant(about),
                    }
                })
                .collect()
        };
        let (shape_input, velocities_initial) = match input {
            ModelInput::Gait(gait) => (ShapeInput::Angles(angles(&[gait])), vec![]),
            ModelInput::Gaits(gaits) => (ShapeInput::Angles(angles(&gaits.iter().collect::<Vec<_>>())), vec![]),
            ModelInput::Torque(_, torques) => {
                let mut velocities = Vec::new();
                if whole {
                    for (k, series) in &e.free {
                        velocities.push((*k, start(series)?));
                    }
                }
                // Each shape: its torque (sin t on the first where none is given) from where its
                // series starts, or held at its operating angle.
                let (mut drives, mut shapes_initial, mut rates_initial) = (Vec::new(), Vec::new(), Vec::new());
                for (i, shape) in model.shapes.iter().enumerate() {
                    let torque = match torques.iter().find(|g| &g.shape == shape) {
                        Some(g) => Some(crate::gait_signal(g, 0.0, eps, 1.0)),
                        None if i == 0 && torques.is_empty() => Some(InputSignal::sine(0.0, eps, 1.0, 0.0)),
                        None => None,
                    };
                    let about = if i == 0 { first_offset } else { 0.0 };
                    // The other shapes' series are there under several torques; else they are held.
                    let series = match i {
                        0 => Some((&e.shape, &e.shape_rate)),
                        _ => e.other_shapes.get(i - 1).map(|(x, rate)| (x, rate)),
                    };
                    let (angle, rate) = match (whole, series) {
                        (true, Some((x, rate))) => (start(x)?, start(rate)?),
                        _ => (0.0, 0.0),
                    };
                    shapes_initial.push(about + angle);
                    rates_initial.push(rate);
                    drives.push(match torque {
                        Some(signal) => ShapeDrive::Torque(signal),
                        None => ShapeDrive::Angle(InputSignal::constant(about)),
                    });
                }
                (
                    if drives.iter().all(|d| matches!(d, ShapeDrive::Torque(_))) {
                        let torques = drives.into_iter().map(|d| d.signal().clone()).collect();
                        ShapeInput::Torques { torques, shapes_initial, rates_initial }
                    } else {
                        ShapeInput::Mixed { drives, shapes_initial, rates_initial }
                    },
                    velocities,
                )
            }
        };
        let spec = MatrixRunSpec { input: shape_input, vx_initial: start(&e.vx)?, velocities_initial, t_end, options };
        // The simulation starts at theta = 0; the steady series need not (the rotation its
        // dropped transients made): rotating the start rotates the motion, so offset it.
        let theta0 = if whole { start(&e.theta)? } else { 0.0 };
        Ok((spec, theta0))
    }
}

/// What drives a model's shapes in [`verify_model`] (read off its problem).
#[derive(Clone, Copy, Debug)]
enum ModelInput<'a> {
    /// Its angle s = s0 + ε g(t).
    Gait(&'a Gait),
    /// Several shapes' angles, one gait each (the first about s0, the others about 0; shapes
    /// without a gait held there), through the reduction with every shape moving.
    Gaits(&'a [Gait]),
    /// The torque τ = ε sin t on it, or τ_j = ε g_j(t) on the shapes the gaits name (their
    /// waveforms; shapes without one held at their operating angle); `Full` from the base state,
    /// `Steady` with the simulation started where the steady series starts.
    Torque(TorqueMode, &'a [Gait]),
}

impl<'a> ModelInput<'a> {
    /// The input of `problem`; `sine` is ε sin t on its first shape.
    fn of(problem: &'a Problem, sine: &'a Gait) -> Self {
        match (problem.input, problem.waveforms.as_slice()) {
            (Input::Torque, torques) => Self::Torque(problem.mode, torques),
            (Input::Angle, []) => Self::Gait(sine),
            (Input::Angle, [g]) if g.shape == problem.model.shapes[0] => Self::Gait(g),
            (Input::Angle, gaits) => Self::Gaits(gaits),
        }
    }
}

/// One point's series, symbolic coefficients evaluated later: v_x, θ, the driven shape s − s0,
/// the free velocities other than v_x (index into v, series), and the basis rates' values.
struct PointExpansion {
    vx: Series,
    theta: Series,
    shape: Series,
    /// d/dt of `shape`, exponential factors included.
    shape_rate: Series,
    /// Each other shape's s and ṡ (zero where held), under torque input.
    other_shapes: Vec<(Series, Series)>,
    free: Vec<(usize, Series)>,
    rates: Vec<f64>,
    /// Where the rates are complex: v_x and θ in real forms (the comparison reads these; the
    /// shapes' series above are then their base-state terms only, all a start from the base
    /// state reads).
    real: Option<(PointQuantity, PointQuantity)>,
}

impl PointExpansion {
    /// A paper-form expansion's series (one shape, no other free velocity), its basis rates `mu`
    /// symbolic and at the point.
    fn of_paper(
        vx: Series,
        theta: Series,
        shape: Series,
        mu: &[twistcar_algebra::RationalFunction],
        rates: Vec<f64>,
    ) -> Self {
        let shape_rate = rate_of(&shape, mu);
        Self { vx, theta, shape, shape_rate, other_shapes: vec![], free: vec![], rates, real: None }
    }
}

fn rate_of(s: &Series, mu: &[twistcar_algebra::RationalFunction]) -> Series {
    s.map(|ts| ts.derivative_with_rates(mu))
}

fn rates_at(rates: &[twistcar_algebra::RationalFunction], p: &ModelPoint) -> Result<Vec<f64>, VerifyError> {
    rates
        .iter()
        .map(|mu| {
            let q = mu.eval_rational(&p.exact()).map_err(|e| VerifyError::from(e).at(&p.label()))?;
            Ok(twistcar_algebra::rational_to_f64(&q))
        })
        .collect()
}

/// The model's series (the first shape driven by `input`, evaluated exactly at each point)
/// against the generic simulation of the file under the same input, started where the series
/// starts: pose 0, v_x(0) the series' value at t = 0 (its ε⁰ term from the base state; the whole
/// series for the steady torque solution, with the shape's angle and rate and the free
/// velocities), the other velocities from the constraints (free ones at 0 from the base state).
/// With no amplitudes given (`eps_list` empty) they are chosen from the series' own scale (the
/// torque on a shape with little inertia drives it far: no fixed list suits every model), and a
/// note says how.
/// The problem gives the model, what drives it, the operating angle and the mode; its order
/// and point are set here (two orders beyond the largest checked, at each point).
pub fn verify_model(
    problem: &Problem,
    points: &[ModelPoint],
    orders: &[usize],
    eps_list: &[f64],
    t_end: f64,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<VerifyReport, VerifyError> {
    let model = &problem.model;
    let sine = Gait::sine(&model.shapes[0]);
    let input = ModelInput::of(problem, &sine);
    let paper = problem.route() == Route::Paper;
    let angle = problem.operating_angle;
    // A symbolic angle's series are those of the shifted reduction about 0, in T0 = tan(s0/2):
    // each point names T0, and the simulation drives the shape about 2 atan(T0).
    let offset_at = |p: &ModelPoint| -> Result<f64, VerifyError> {
        match angle {
            ExpansionAngle::Exact(a) => Ok(a.radians()),
            ExpansionAngle::Symbolic => {
                let t0 = p.exact().get(HALF_ANGLE_TANGENT).cloned().ok_or_else(|| {
                    VerifyError::Request(format!(
                        "a symbolic operating angle is verified at points that name {HALF_ANGLE_TANGENT} = tan(phi0/2): {} does not",
                        p.label()
                    ))
                })?;
                Ok(2.0 * twistcar_algebra::rational_to_f64(&t0).atan())
            }
        }
    };
    for p in points {
        offset_at(p)?;
    }
    let max_order = orders.iter().copied().max().unwrap_or(1);
    // Two orders beyond the largest, to know which omitted orders vanish. With damping, or
    // under torque, the series carry transients exp(mu t): their rates at each point.
    let mut expansions: Vec<PointExpansion> = Vec::new();
    let n = max_order + 2;
    let mut at = problem.clone();
    at.order = n;
    // The paper's angle input is expanded once, symbolically, and evaluated at each point.
    let shared = paper && problem.input == Input::Angle;
    for p in points {
        at.point = (!shared).then(|| p.exact());
        // Series in Q(√D) (irrational rates at the point) are compared in floating point; where
        // the rates are complex, in their real forms.
        let e = expand(&at, &mut |_, _| {}).map_err(|e| VerifyError::from(e).at(&p.label()))?;
        expansions.push(evaluable(e, p)?);
        if shared {
            break;
        }
    }
    let expansion_of = |i: usize| &expansions[i.min(expansions.len() - 1)];
    let index = |p: &ModelPoint| points.iter().position(|q| q == p).unwrap_or(0);
    let exact_at =
        |s: &Series, p: &ModelPoint| at_point(s, &p.exact()).map_err(|e| VerifyError::from(e).at(&p.label()));
    // v_x and θ at a point as the comparison evaluates them.
    let series_at = |p: &ModelPoint| -> Result<PointSeries, VerifyError> {
        let e = expansion_of(index(p));
        Ok(match &e.real {
            Some((vx, theta)) => PointSeries { vx: vx.clone(), theta: theta.clone() },
            None => PointSeries::exact(exact_at(&e.vx, p)?, exact_at(&e.theta, p)?, e.rates.clone()),
        })
    };
    let mut notes = vec![format!(
        "simulated through the generic path: the entries of {} as written, evaluated in floating point, \
         the constrained equations solved at every step",
        model.name
    )];
    // A positive rate (an unstable base motion) makes order k grow like e^(k mu t): the series is
    // asymptotic only while eps e^(mu t) stays small (as for a vehicle about an unstable operating angle).
    let fastest = expansions.iter().flat_map(|e| e.rates.iter().copied()).fold(0.0_f64, f64::max);
    let t_end = if fastest > 0.0 && 2.4 / fastest < t_end {
        notes.push(format!(
            "window cut to T = {:.4} = 2.4/mu: a transient grows like exp({fastest:.4} t) (the base motion is unstable)",
            2.4 / fastest
        ));
        2.4 / fastest
    } else {
        t_end
    };
    // The amplitudes of each point: as given, or from the series' own scale.
    let mut eps_of: Vec<Vec<f64>> = Vec::new();
    for p in points {
        if !eps_list.is_empty() {
            eps_of.push(eps_list.to_vec());
            continue;
        }
        // Successive nonzero orders j < k of v_x and theta, with M_k the largest |coefficient|
        // on the window, give (M_j / M_k)^(1/(k-j)), a root-test estimate of where the terms
        // stop shrinking; the largest amplitude is a quarter of the smallest, or up to a half where
        // the omitted terms would otherwise sink below the accuracy floor.
        let mut radius = f64::INFINITY;
        // The amplitude at which the first omitted term of the largest order checked reaches
        // 1e-9 (ten times the accuracy floor, 100x the integration error): below it nothing is measured.
        let mut visible = 0.0_f64;
        let at_p = series_at(p)?;
        for s in [&at_p.vx, &at_p.theta] {
            let sizes: Vec<(usize, f64)> = (1..=n)
                .map(|k| {
                    let m = (0..=200).map(|j| s.order_value(k, t_end * j as f64 / 200.0).abs()).fold(0.0, f64::max);
                    (k, m)
                })
                .filter(|(_, m)| *m > 0.0)
                .collect();
            for w in sizes.windows(2) {
                let ((j, mj), (k, mk)) = (w[0], w[1]);
                radius = radius.min((mj / mk).powf(1.0 / (k - j) as f64));
            }
            if let Some(&(k, mk)) = sizes.iter().find(|(k, _)| *k > max_order) {
                visible = visible.max((1e-9 / mk).powf(1.0 / k as f64));
            }
        }
        let top = if radius.is_finite() { (radius / 4.0).max(visible).min(radius / 2.0).min(0.3) } else { 0.3 };
        let chosen = vec![top / 8.0, top / 4.0, top / 2.0, top];
        notes.push(format!(
            "{}: amplitudes from the series, a quarter to a half of the smallest root-test ratio (M_j/M_k)^(1/(k-j)) \
             of successive orders of v_x and theta on [0, {t_end:.4}] ({radius:.4e}): eps = {}",
            p.label(),
            chosen.iter().map(|e| format!("{e:.3e}")).collect::<Vec<_>>().join(", ")
        ));
        eps_of.push(chosen);
    }
    // As for the default vehicle: 100x the largest integration error seen at these tolerances.
    let floor = 1e-12;
    let setup = RunSetup { model, input, n };
    let track_at = |p: &ModelPoint, eps: f64, times: &[f64]| -> Result<Track, VerifyError> {
        let vehicle = FileVehicle::new(model, &p.exact())?;
        let options = IntegratorOptions { rtol: 1e-13, atol: 1e-15, ..Default::default() };
        let (spec, theta0) = setup.spec(expansion_of(index(p)), p, eps, t_end, offset_at(p)?, options)?;
        let run = simulate_matrix_vehicle(&vehicle, &spec, times, &mut |_| {})
            .map_err(|e| VerifyError::from(e).at(&format!("{} at eps = {eps}", p.label())))?;
        Ok(run.samples.iter().map(|s| (s.velocity[0], s.pose[2] + theta0)).collect())
    };
    let (mut rows, mut fits) = (Vec::new(), Vec::new());
    let total = eps_of.iter().map(Vec::len).sum::<usize>();
    let mut done = 0;
    for (p, eps) in points.iter().zip(&eps_of) {
        let mut tick = |d: usize, _: usize| progress(done + d, total);
        let (r, f) = compare(
            std::slice::from_ref(p),
            &ModelPoint::label,
            orders,
            eps,
            t_end,
            floor,
            &series_at,
            &track_at,
            &mut tick,
        )?;
        done += eps.len();
        rows.extend(r);
        fits.extend(f);
    }
    let mut all_eps: Vec<f64> = eps_of.concat();
    all_eps.sort_by(f64::total_cmp);
    all_eps.dedup();
    let scope = if shared { "identically" } else { "at every point checked" };
    // The operating angle as the notes name it.
    let s0_text = match angle {
        ExpansionAngle::Exact(a) => a.to_string(),
        ExpansionAngle::Symbolic => {
            notes.push(format!(
                "phi0 symbolic: the series are functions of {HALF_ANGLE_TANGENT} = tan(phi0/2), evaluated at each \
                 point's {HALF_ANGLE_TANGENT}; the simulation drives the shape about 2 atan({HALF_ANGLE_TANGENT})"
            ));
            format!("2 atan({HALF_ANGLE_TANGENT})")
        }
    };
    let (input_name, mode) = match input {
        ModelInput::Gait(gait) => {
            if !gait.is_sine() {
                notes.push(format!(
                    "gait: {} = {} + eps*({}), the same input in the series and the simulation",
                    gait.shape,
                    s0_text,
                    twistcar_perturb::waveform_text(&gait.waveform)
                ));
            }
            ("angle", None)
        }
        ModelInput::Gaits(gaits) => {
            let text: Vec<String> = gaits
                .iter()
                .map(|g| {
                    let about = if g.shape == model.shapes[0] { s0_text.clone() } else { "0".into() };
                    format!("{} = {about} + eps*({})", g.shape, twistcar_perturb::waveform_text(&g.waveform))
                })
                .collect();
            notes.push(format!(
                "gaits: {} (shapes without one held at their operating angle), the same inputs in the series and the simulation",
                text.join(", ")
            ));
            ("angle", None)
        }
        ModelInput::Torque(mode, torques) => {
            if !torques.is_empty() {
                let text: Vec<String> = torques
                    .iter()
                    .map(|g| {
                        let name =
                            if g.shape == model.shapes[0] { "tau".to_string() } else { format!("tau_{}", g.shape) };
                        format!("{name} = eps*({}) on {}", twistcar_perturb::waveform_text(&g.waveform), g.shape)
                    })
                    .collect();
                let held = if torques.len() < model.shapes.len() { " (shapes without one held)" } else { "" };
                notes.push(format!(
                    "torque: {}{held}, the same input in the series and the simulation",
                    text.join(", ")
                ));
            }
            if mode == TorqueMode::Steady {
                notes.push(
                    "steady: the series without its transients, the simulation started where it starts \
                     (shape angle and rate, speeds)"
                        .into(),
                );
            }
            ("torque", Some(mode.name()))
        }
    };
    let pairs: Vec<(&Series, &Series)> = expansions.iter().map(|e| (&e.vx, &e.theta)).collect();
    Ok(VerifyReport {
        model: Some(model.name.clone()),
        input: input_name,
        mode,
        configuration: angle.to_string(),
        t_end,
        eps: all_eps,
        orders: orders.to_vec(),
        accuracy_floor: floor,
        rows,
        fits,
        vanishing_orders: vanishing(&pairs, scope, n, "(derived from the series)"),
        notes,
        long_time: Vec::new(),
    })
}

/// The model's simulation at `point` and amplitude `eps`, driven and started as [`verify_model`]
/// drives and starts it (where the series of `problem` start: pose 0, the shapes about their
/// operating angles, v_x(0) the series' value at t = 0 — its ε⁰ term from the base state, all of
/// the steady torque solution), sampled at `times`: (v_x, v_y, θ, s − s0) of the first shape s,
/// the columns a model sweep's series give.
pub fn simulate_model(
    problem: &Problem,
    point: &ModelPoint,
    eps: f64,
    times: &[f64],
    options: IntegratorOptions,
) -> Result<Vec<[f64; 4]>, VerifyError> {
    let model = &problem.model;
    let sine = Gait::sine(&model.shapes[0]);
    let input = ModelInput::of(problem, &sine);
    let offset = match problem.operating_angle {
        ExpansionAngle::Exact(a) => a.radians(),
        ExpansionAngle::Symbolic => {
            return Err(VerifyError::Request("a simulation needs an operating angle, not a symbolic one".into()))
        }
    };
    // Only the series' values at t = 0 are read: order 1 unless the steady solution starts at
    // its whole value.
    let mut at = problem.clone();
    at.point = Some(point.exact());
    if !matches!(input, ModelInput::Torque(TorqueMode::Steady, _)) {
        at.order = 1;
    }
    let e = expand(&at, &mut |_, _| {}).map_err(|e| VerifyError::from(e).at(&point.label()))?;
    let e = evaluable(e, point)?;
    let t_end = times.iter().copied().fold(0.0, f64::max);
    let setup = RunSetup { model, input, n: at.order };
    let (spec, theta0) = setup.spec(&e, point, eps, t_end, offset, options)?;
    let vehicle = FileVehicle::new(model, &point.exact())?;
    let run = simulate_matrix_vehicle(&vehicle, &spec, times, &mut |_| {})
        .map_err(|e| VerifyError::from(e).at(&format!("{} at eps = {eps}", point.label())))?;
    Ok(run.samples.iter().map(|s| [s.velocity[0], s.velocity[1], s.pose[2] + theta0, s.shapes[0] - offset]).collect())
}
