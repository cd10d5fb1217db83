//! The torque-input expansion of any model's [`GeneralReduction`]: τ = ε sin t (or ε g(t), any
//! exact trig polynomial) on the first shape (the others held at 0), from a relative equilibrium
//! with the shape at s0 = 0 or π.
//!
//! The reduction gives the torque the motion needs, τ = a(s) s̈ + b(s, ṡ, p), and the momenta's
//! rates ṗ = f(s, ṡ, s̈, p). With s̈ = (τ − b)/a the state z = (p, s − s0, ṡ) obeys a first-order
//! system ż = G(z, τ). Order k solves ż_k = A z_k + r_k(t), A = ∂G/∂z at the base state and r_k
//! the order-k part of G on the lower orders, by [`LinearFlow`] with z_k(0) = 0: the `full`
//! solution, transients e^{λt} included; its `steady` part drops them (the motion they leave).

use crate::flow::Flow;
use crate::general_angle::{base_text, initial_names, GeneralExpansion, GeneralExpansionError, VX0};
use crate::general_drive::{expand_general, Drive};
use crate::initial::InitialValues;
use crate::relaxed::Relaxed;
use crate::series::{eval_shape, tidy, ExpansionCoeff, SeriesOver};
use crate::OperatingAngle;
use std::collections::HashMap;
use twistcar_algebra::{rational, EpsSeries, PoissonSeries, Rational, RationalFunction, Ring};
use twistcar_model::{momentum_name, GeneralReduction, ShapeFunction, COS, PHIDDOT, PHIDOT, SIN};

/// The input torque's variable inside the reduced functions (not a possible parameter name).
const TAU: &str = "τ";

/// Expands the model's motion under τ = ε sin t through ε^order, symbolically in the parameters
/// and the initial forward speed vx0 (the other free velocities and the shape at rest).
pub fn expand_general_torque(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    order: usize,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GeneralExpansion, GeneralExpansionError> {
    expand_general(reduction, s0, Drive::Torque(None), order, None, &InitialValues::none(), progress)
}

/// The expansion under τ = ε g(t) on the first shape, g the `torque` gait's waveform (its shape
/// must be the first), symbolic or at `point` (parameters and vx0 as exact constants).
pub fn expand_general_torque_gait(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    torque: &crate::gait::Gait,
    order: usize,
    point: Option<&HashMap<String, Rational>>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GeneralExpansion, GeneralExpansionError> {
    expand_general(reduction, s0, Drive::Torque(Some(torque)), order, point, &InitialValues::none(), progress)
}

/// [`expand_general_torque`] at a parameter point (and vx0, if given), with exact constants.
pub fn expand_general_torque_at(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    order: usize,
    point: &HashMap<String, Rational>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GeneralExpansion, GeneralExpansionError> {
    expand_general(reduction, s0, Drive::Torque(None), order, Some(point), &InitialValues::none(), progress)
}

/// A shape under torque input, as the solver sees it.
#[derive(Clone, Debug)]
struct TorqueShape<'a> {
    /// The shape's name (`phi`, `psi`).
    shape: String,
    /// Its (cos, sin, rate, acceleration) names in the reduction's expressions.
    names: [String; 4],
    /// Its operating angle (the first shape's s0; the others oscillate about 0).
    s0: OperatingAngle,
    /// The input torque's variable in the solved functions.
    tau: String,
    /// τ = ε g(t): g, or `None` for a shape held at s0.
    torque: Option<&'a PoissonSeries<Rational>>,
}

/// Each shape of `reduction` (the first, then the others) with its torque waveform, where
/// `torques` gives one (shape index, g): the rest are held.
fn torque_shapes<'a>(
    reduction: &GeneralReduction,
    s0: OperatingAngle,
    torques: &[(usize, &'a PoissonSeries<Rational>)],
) -> Vec<TorqueShape<'a>> {
    let first = (reduction.shape.clone(), [COS, SIN, PHIDOT, PHIDDOT].map(String::from), s0);
    let others = reduction.others.iter().map(|(shape, names)| (shape.clone(), names.clone(), OperatingAngle::ZERO));
    std::iter::once(first)
        .chain(others)
        .enumerate()
        .map(|(i, (shape, names, s0))| TorqueShape {
            shape,
            names,
            s0,
            // The first keeps the name the single-shape solver always gave it.
            tau: if i == 0 { TAU.to_string() } else { format!("{TAU}{}", i + 1) },
            torque: torques.iter().find(|(j, _)| *j == i).map(|(_, g)| *g),
        })
        .collect()
}

/// The driven shapes' accelerations and the momenta's rates as functions of (s, ṡ, p, τ), the
/// held shapes at rest at their angles.
struct FirstOrder {
    /// ṗ_i with s̈ eliminated.
    rates: Vec<ShapeFunction>,
    /// Each driven shape's s̈, solving τ = A(s) s̈ + b.
    accelerations: Vec<ShapeFunction>,
    /// The torque on each shape: the input on a driven one, what holding needs on a held one.
    torques: Vec<ShapeFunction>,
    /// (v_x, v_y, θ̇).
    body: Vec<ShapeFunction>,
}

fn first_order(reduction: &GeneralReduction, shapes: &[TorqueShape<'_>]) -> Result<FirstOrder, GeneralExpansionError> {
    let refuse = |m: &str| GeneralExpansionError::BaseMotion(format!("{}: {m}", reduction.model_name));
    // The held shapes at rest at their angles.
    let mut held: HashMap<String, Rational> = HashMap::new();
    for s in shapes.iter().filter(|s| s.torque.is_none()) {
        let [c, si, rate, acceleration] = s.names.clone();
        held.extend([(c, s.s0.cos()), (si, s.s0.sin()), (rate, rational(0, 1)), (acceleration, rational(0, 1))]);
    }
    let hold = |f: &ShapeFunction| -> Result<ShapeFunction, twistcar_algebra::AlgebraError> {
        if held.is_empty() {
            Ok(f.clone())
        } else {
            Ok(ShapeFunction::new(f.rf().partial_eval(&held)?))
        }
    };
    let driven: Vec<&TorqueShape<'_>> = shapes.iter().filter(|s| s.torque.is_some()).collect();
    let torques: Vec<ShapeFunction> = reduction.torques.iter().map(&hold).collect::<Result<_, _>>()?;
    let driven_torques: Vec<&ShapeFunction> =
        shapes.iter().zip(&torques).filter(|(s, _)| s.torque.is_some()).map(|(_, f)| f).collect();
    let momenta: Vec<String> = reduction.free.iter().map(|v| momentum_name(v)).collect();
    let rates_and_accelerations: Vec<&str> =
        driven.iter().flat_map(|s| [s.names[2].as_str(), s.names[3].as_str()]).collect();
    // τ_D = A s̈_D + b: A from the accelerations' coefficients, a function of the shapes alone.
    let mut a: Vec<Vec<ShapeFunction>> = Vec::new();
    let mut rhs: Vec<ShapeFunction> = Vec::new();
    for (s, torque) in driven.iter().zip(&driven_torques) {
        let row: Vec<ShapeFunction> = driven.iter().map(|l| torque.partial(&l.names[3])).collect();
        if row.iter().any(|x| {
            x.rf().variables().iter().any(|v| rates_and_accelerations.contains(&v.as_str()) || momenta.contains(v))
        }) {
            return Err(refuse(
                "the torque does not set the shapes' accelerations through an inertia A(s) (tau = A(s) s'' + b): \
                 torque input is not expanded for this model",
            ));
        }
        let mut b = torque.rf().clone();
        for l in &driven {
            b = b.substitute(&l.names[3], &RationalFunction::zero())?;
        }
        rhs.push(ShapeFunction::var(&s.tau).sub(&ShapeFunction::new(b)));
        a.push(row);
    }
    let accelerations = solve_linear(a, rhs).ok_or_else(|| {
        refuse(if driven.len() == 1 {
            "the torque does not set the shape's acceleration through an inertia a(s) (tau = a(s) s'' + b): \
             torque input is not expanded for this model"
        } else {
            "the driven shapes' inertia matrix A(s) in tau = A(s) s'' + b is singular: \
             the torques do not set the shapes' accelerations"
        })
    })?;
    let eliminate = |f: &ShapeFunction| -> Result<ShapeFunction, twistcar_algebra::AlgebraError> {
        let mut r = f.rf().clone();
        for (s, acceleration) in driven.iter().zip(&accelerations) {
            r = r.substitute(&s.names[3], acceleration.rf())?;
        }
        Ok(ShapeFunction::new(r))
    };
    let rates = reduction.rates.iter().map(|f| eliminate(&hold(f)?)).collect::<Result<_, _>>()?;
    // A driven shape's torque is its input; a held one's what the motion needs.
    let torques = shapes
        .iter()
        .zip(&torques)
        .map(|(s, f)| if s.torque.is_some() { Ok(ShapeFunction::var(&s.tau)) } else { eliminate(f) })
        .collect::<Result<_, _>>()?;
    let body = reduction.body.iter().map(&hold).collect::<Result<_, _>>()?;
    Ok(FirstOrder { rates, accelerations, torques, body })
}

/// A x = b for a square matrix of shape functions, by exact elimination (the first nonzero pivot
/// of each column); `None` if A is singular. One equation is x = b / a.
fn solve_linear(mut a: Vec<Vec<ShapeFunction>>, mut b: Vec<ShapeFunction>) -> Option<Vec<ShapeFunction>> {
    let n = b.len();
    for col in 0..n {
        let pivot = (col..n).find(|&r| !a[r][col].is_zero())?;
        a.swap(col, pivot);
        b.swap(col, pivot);
        for r in col + 1..n {
            if a[r][col].is_zero() {
                continue;
            }
            let f = a[r][col].div(&a[col][col]).ok()?;
            let (pivot_row, pivot_rhs) = (a[col].clone(), b[col].clone());
            for (x, p) in a[r].iter_mut().zip(&pivot_row).skip(col) {
                *x = x.sub(&f.mul(p));
            }
            b[r] = b[r].sub(&f.mul(&pivot_rhs));
        }
    }
    let mut x: Vec<ShapeFunction> = vec![ShapeFunction::constant(rational(0, 1)); n];
    for i in (0..n).rev() {
        let mut r = b[i].clone();
        for j in i + 1..n {
            r = r.sub(&a[i][j].mul(&x[j]));
        }
        x[i] = r.div(&a[i][i]).ok()?;
    }
    Some(x)
}

/// f at the base state: the driven shapes at rest at their angles, no torque, the momenta at `base`.
fn at_base(
    f: &ShapeFunction,
    driven: &[&TorqueShape<'_>],
    base: &[(String, RationalFunction)],
) -> Result<RationalFunction, GeneralExpansionError> {
    let mut constants: HashMap<String, Rational> = HashMap::new();
    for s in driven {
        constants.extend([
            (s.names[0].clone(), s.s0.cos()),
            (s.names[1].clone(), s.s0.sin()),
            (s.names[2].clone(), rational(0, 1)),
            (s.tau.clone(), rational(0, 1)),
        ]);
    }
    let mut r = f.rf().partial_eval(&constants)?;
    for (name, value) in base {
        r = r.substitute(name, value)?;
    }
    Ok(r)
}

/// ∂f/∂s of a driven shape: d/dφ for the first, the chain rule through cos and sin for the others.
fn shape_derivative(f: &ShapeFunction, s: &TorqueShape<'_>) -> ShapeFunction {
    if s.names[0] == COS {
        return f.d_dphi();
    }
    let [c, si, _, _] = &s.names;
    f.partial(c).mul(&ShapeFunction::var(si).neg()).add(&f.partial(si).mul(&ShapeFunction::var(c)))
}

/// A model expansion's series over a working field.
pub struct ModelSolution<C> {
    /// [s − s0, θ, v_x, v_y, θ̇, τ] of the first shape.
    pub series: [SeriesOver<C>; 6],
    /// The basis rates of the exponential factors (none in a steady solution).
    pub rates: Vec<C>,
    /// Whether the linearization has a nonzero eigenvalue: a start off the steady solution (the
    /// base state, say) carries transients.
    pub transients: bool,
    /// Under torques on several shapes, each other shape's s (about 0) and torque.
    pub others: Vec<(String, SeriesOver<C>, SeriesOver<C>)>,
    /// How the steady series are found (in steady mode the series still carry the transients
    /// where this is [`SteadyConvention::Settled`]: they are dropped at the end).
    pub convention: crate::SteadyConvention,
}

/// The expansion over a working coefficient field under τ_j = ε g_j(t) on the shapes `torques`
/// names (index 0 the first shape, i the reduction's other shape i; the rest held at their
/// angles, at rest): [s − s0, θ, v_x, v_y, θ̇, τ] of the first shape, the basis rates, and the
/// other shapes' s and τ. The free velocities other than vx, and the driven shapes' rates, start
/// at `initial` (0 where not given; a rate's ε⁰ part must be 0: the shapes start at rest); in
/// `Steady` mode the transient-free solution whose neutral part starts there ([`SteadyFlow`]).
///
/// [`SteadyFlow`]: crate::SteadyFlow
#[allow(clippy::too_many_arguments)]
pub(crate) fn expand_general_torque_in<C: ExpansionCoeff>(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    torques: &[(usize, &PoissonSeries<Rational>)],
    order: usize,
    vx0: Option<Rational>,
    initial: &InitialValues,
    solve: crate::flow::Solve,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<ModelSolution<C>, GeneralExpansionError> {
    let n = order;
    let shapes = torque_shapes(reduction, s0.into(), torques);
    let driven: Vec<&TorqueShape<'_>> = shapes.iter().filter(|s| s.torque.is_some()).collect();
    let m = driven.len();
    let system = first_order(reduction, &shapes)?;
    let momenta: Vec<String> = reduction.free.iter().map(|v| momentum_name(v)).collect();
    let d = momenta.len();
    let rate_names: Vec<String> = driven.iter().map(|s| format!("{}dot", s.shape)).collect();
    let mut allowed: Vec<String> = initial_names(reduction);
    allowed.extend(rate_names.iter().cloned());
    initial.check_names(&allowed).map_err(GeneralExpansionError::Initial)?;
    for rate in &rate_names {
        if !initial.coefficient(rate, 0).is_zero() {
            return Err(GeneralExpansionError::BaseMotion(format!(
                "initial value of {rate}: the shape starts at rest at its operating angle, so its rate may start \
                 at order eps (e.g. {rate}=eps/2), not at {}",
                initial.coefficient(rate, 0)
            )));
        }
    }
    // The base motion: the free forward speed at vx0, the other free velocities at their ε⁰ values.
    let base: Vec<(String, RationalFunction)> = reduction
        .free
        .iter()
        .zip(&momenta)
        .map(|(v, p)| {
            let value = match (v == "vx", &vx0) {
                (true, Some(q)) => RationalFunction::from_rational(q),
                (true, None) => RationalFunction::var(VX0),
                (false, _) => RationalFunction::from_rational(&initial.coefficient(v, 0)),
            };
            (p.clone(), value)
        })
        .collect();
    // State z = (p_1..p_d, x_j = s_j − s0_j, w_j = ṡ_j of each driven shape) and ż = G(z, τ).
    let mut g: Vec<ShapeFunction> = system.rates.clone();
    g.extend(driven.iter().map(|s| ShapeFunction::var(&s.names[2])));
    g.extend(system.accelerations.iter().cloned());
    for (i, f) in g.iter().enumerate() {
        if !at_base(f, &driven, &base)?.is_zero() {
            let what =
                if i < d { format!("{}'", reduction.free[i]) } else { format!("{}''", driven[(i - d) % m].shape) };
            let shapes_text = if shapes.len() == 1 {
                "the shape at rest at its operating angle"
            } else {
                "the shapes at rest at their operating angles"
            };
            return Err(GeneralExpansionError::BaseMotion(format!(
                "the base motion (vx = vx0, {}, {shapes_text}, no torque) is not a relative equilibrium: {what} is \
                 not zero there{}",
                base_text(initial),
                if vx0.is_none() { " (from rest it may be: expand at a point with vx0=0)" } else { "" }
            )));
        }
    }
    let mut a: Vec<Vec<C>> = Vec::new();
    for f in &g {
        let mut row = Vec::new();
        for p in &momenta {
            row.push(C::from_rational_function(&at_base(&f.partial(p), &driven, &base)?));
        }
        for s in &driven {
            row.push(C::from_rational_function(&at_base(&shape_derivative(f, s), &driven, &base)?));
        }
        for s in &driven {
            row.push(C::from_rational_function(&at_base(&f.partial(&s.names[2]), &driven, &base)?));
        }
        a.push(row);
    }
    // z by name; the order-k solution starts at the ε^k part of their initial values (the
    // shapes' offsets are never given: they start at their angles).
    let mut names: Vec<String> = reduction.free.clone();
    names.extend(driven.iter().map(|s| s.shape.clone()));
    names.extend(rate_names.iter().cloned());
    let start = |k: usize| -> Vec<C> { initial.start(&names, k).iter().map(C::from_rational).collect() };
    let a_vx: Vec<C> = match reduction.free.iter().position(|v| v == "vx") {
        Some(i) => a.iter().map(|row| row[i].clone()).collect(),
        None => Vec::new(),
    };
    let flow_error = |source: crate::FlowError| {
        let hint = matches!(source, crate::FlowError::Full(_)) && solve == crate::flow::Solve::Full;
        // A discriminant that is no number: the parameters are symbolic, and a point would serve.
        let symbolic = matches!(&source, crate::FlowError::Full(e) if e.1.is_none() && e.0.contains("not rational"));
        GeneralExpansionError::Linearization {
            prefix: format!("{}: torque input: ", reduction.model_name),
            source,
            suffix: match (hint, symbolic) {
                (true, true) => " (--mode steady, the transient-free series, needs no eigenvalue; at a point, --at, \
                     the full series is exact where the rates are irrational or complex)"
                    .into(),
                (true, false) => " (--mode steady, the transient-free series, needs no eigenvalue)".into(),
                _ => String::new(),
            },
        }
    };
    let flow = Flow::new(a, &names, solve).map_err(flow_error)?;
    let mu = flow.rates();
    let input = |g: &PoissonSeries<Rational>| -> SeriesOver<C> {
        EpsSeries::new(
            vec![
                PoissonSeries::zero(),
                g.map(|q| C::from_polynomial(twistcar_algebra::Polynomial::constant(q.clone()))),
            ],
            n,
        )
    };
    let taus: Vec<SeriesOver<C>> = driven.iter().map(|s| input(s.torque.expect("driven"))).collect();
    // z's coefficients by order, z_0 the base state.
    let mut z: Vec<Vec<PoissonSeries<C>>> = base
        .iter()
        .map(|(_, v)| vec![PoissonSeries::constant(C::from_rational_function(v))])
        .chain((0..2 * m).map(|_| vec![PoissonSeries::zero()]))
        .collect();
    let values_at =
        |z: &[Vec<PoissonSeries<C>>], k: usize| -> Result<HashMap<&str, SeriesOver<C>>, GeneralExpansionError> {
            let series = |c: &Vec<PoissonSeries<C>>| EpsSeries::new(c.clone(), k);
            let mut values: HashMap<&str, SeriesOver<C>> = HashMap::new();
            for (j, s) in driven.iter().enumerate() {
                let (cos, sin) = crate::series::shifted_cos_sin(&series(&z[d + j]), s.s0)?;
                values.insert(s.names[0].as_str(), tidy(&cos));
                values.insert(s.names[1].as_str(), tidy(&sin));
                values.insert(s.names[2].as_str(), series(&z[d + m + j]));
                values.insert(s.tau.as_str(), taus[j].truncate(k));
            }
            for (i, p) in momenta.iter().enumerate() {
                values.insert(p.as_str(), series(&z[i]));
            }
            Ok(values)
        };
    // G evaluated order by order on z and τ (crate::relaxed): inputs z_0.., then the torques.
    let mut relaxed = Relaxed::new();
    let mut bound: HashMap<&str, usize> = HashMap::new();
    for (i, p) in momenta.iter().enumerate() {
        bound.insert(p.as_str(), relaxed.input(i));
    }
    for (j, s) in driven.iter().enumerate() {
        let x = relaxed.input(d + j);
        let (cos, sin) = relaxed.shifted_cos_sin(x, s.s0);
        bound.insert(s.names[0].as_str(), cos);
        bound.insert(s.names[1].as_str(), sin);
        bound.insert(s.names[2].as_str(), relaxed.input(d + m + j));
        bound.insert(s.tau.as_str(), relaxed.input(z.len() + j));
    }
    let g_nodes: Vec<usize> = g.iter().map(|f| relaxed.add_function(f, &bound)).collect();
    progress(0, n);
    for k in 1..=n {
        // The order-k unknowns are still zero: G's order-k part is the forcing from below.
        let inputs: Vec<&[PoissonSeries<C>]> =
            z.iter().map(Vec::as_slice).chain(taus.iter().map(EpsSeries::coefficients)).collect();
        relaxed.step(&inputs)?;
        let r: Vec<PoissonSeries<C>> = g_nodes.iter().map(|&i| relaxed.top(i).clone()).collect();
        let solved = flow.solve_from(&r, &start(k)).map_err(flow_error)?;
        for (zi, next) in z.iter_mut().zip(solved) {
            zi.push(next);
        }
        if let (crate::SteadyConvention::NeutralStart, Some(speed), Some(vx)) =
            (flow.convention(), initial.reduced_speed(), reduction.free.iter().position(|v| v == "vx"))
        {
            // The paper's convention: its reduced speed's ε^k part starts at 0.
            let delta = speed.correction(&values_at(&z, k)?, &z[vx], &z[d + m], k)?;
            if !delta.is_zero() {
                if (0..z.len()).any(|i| !a_vx[i].is_zero()) {
                    return Err(GeneralExpansionError::BaseMotion(format!(
                        "{}: the paper's steady convention needs the base speed to be free (a constant change of \
                         vx solving the linearization), which it is not here",
                        reduction.model_name
                    )));
                }
                z[vx][k] = z[vx][k].add(&PoissonSeries::constant(delta));
            }
        }
        progress(k, n);
    }
    let values = values_at(&z, n)?;
    let body: Vec<SeriesOver<C>> = system.body.iter().map(|f| eval_shape(f, &values, n)).collect::<Result<_, _>>()?;
    let torque_series: Vec<SeriesOver<C>> = shapes
        .iter()
        .zip(&system.torques)
        .map(|(s, f)| match driven.iter().position(|l| l.shape == s.shape) {
            Some(j) => Ok(taus[j].clone()),
            None => Ok(tidy(&eval_shape(f, &values, n)?)),
        })
        .collect::<Result<_, GeneralExpansionError>>()?;
    let angle = |i: usize| -> SeriesOver<C> {
        match driven.iter().position(|l| l.shape == shapes[i].shape) {
            Some(j) => EpsSeries::new(z[d + j].clone(), n),
            None => EpsSeries::new(vec![], n),
        }
    };
    let theta = tidy(&body[2].map(|ts| ts.integrate_with_rates(&mu)));
    let others = (1..shapes.len()).map(|i| (shapes[i].shape.clone(), angle(i), torque_series[i].clone())).collect();
    Ok(ModelSolution {
        series: [angle(0), theta, body[0].clone(), body[1].clone(), body[2].clone(), torque_series[0].clone()],
        rates: mu,
        transients: flow.has_transients(),
        others,
        convention: flow.convention(),
    })
}
