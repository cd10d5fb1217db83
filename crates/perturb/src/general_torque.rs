//! The torque-input expansion of any model's [`GeneralReduction`]: τ = ε sin t (or ε g(t), any
//! exact trig polynomial) on the first shape (the others held at 0), from a relative equilibrium
//! with the shape at s0 = 0 or π.
//!
//! The reduction gives the torque the motion needs, τ = a(s) s̈ + b(s, ṡ, p), and the momenta's
//! rates ṗ = f(s, ṡ, s̈, p). With s̈ = (τ − b)/a the state z = (p, s − s0, ṡ) obeys a first-order
//! system ż = G(z, τ). Order k solves ż_k = A z_k + r_k(t), A = ∂G/∂z at the base state and r_k
//! the order-k part of G on the lower orders, by [`LinearFlow`] with z_k(0) = 0: the `full`
//! solution, transients e^{λt} included; its `steady` part drops them (the motion they leave).

use crate::general_angle::{base_text, initial_names, GeneralExpansion, GeneralExpansionError, VX0};
use crate::general_drive::{expand_general, Drive};
use crate::initial::InitialValues;
use crate::linear_flow::LinearFlow;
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

/// The shape's acceleration and the momenta's rates as functions of (s, ṡ, p, τ).
struct FirstOrder {
    /// ṗ_i with s̈ eliminated.
    rates: Vec<ShapeFunction>,
    /// s̈ = (τ − b)/a.
    acceleration: ShapeFunction,
}

fn first_order(reduction: &GeneralReduction) -> Result<FirstOrder, GeneralExpansionError> {
    let refuse = |m: &str| GeneralExpansionError::BaseMotion(format!("{}: {m}", reduction.model_name));
    let torque = &reduction.torque;
    let a = torque.partial(PHIDDOT);
    let momenta: Vec<String> = reduction.free.iter().map(|v| momentum_name(v)).collect();
    let vars = a.rf().variables();
    if a.is_zero() || vars.iter().any(|v| v == PHIDOT || v == PHIDDOT || momenta.contains(v)) {
        return Err(refuse(
            "the torque does not set the shape's acceleration through an inertia a(s) (tau = a(s) s'' + b): \
             torque input is not expanded for this model",
        ));
    }
    let b = ShapeFunction::new(torque.rf().substitute(PHIDDOT, &RationalFunction::zero())?);
    let acceleration = ShapeFunction::var(TAU).sub(&b).div(&a)?;
    let rates = reduction
        .rates
        .iter()
        .map(|f| Ok(ShapeFunction::new(f.rf().substitute(PHIDDOT, acceleration.rf())?)))
        .collect::<Result<_, twistcar_algebra::AlgebraError>>()?;
    Ok(FirstOrder { rates, acceleration })
}

/// f at the base state: the shape at s0 at rest, τ = 0, the momenta at `base`.
fn at_base(
    f: &ShapeFunction,
    s0: OperatingAngle,
    base: &[(String, RationalFunction)],
) -> Result<RationalFunction, GeneralExpansionError> {
    let mut r = f.rf().clone();
    let constants = [(COS, s0.cos()), (SIN, s0.sin()), (PHIDOT, rational(0, 1)), (TAU, rational(0, 1))];
    r = r.partial_eval(&constants.iter().map(|(n, q)| (n.to_string(), q.clone())).collect())?;
    for (name, value) in base {
        r = r.substitute(name, value)?;
    }
    Ok(r)
}

/// The expansion over a working coefficient field under τ = ε `torque`(t): [s − s0, θ, v_x, v_y,
/// θ̇, τ] and the basis rates. The free velocities other than vx, and the shape's rate, start at
/// `initial` (0 where not given; the rate's ε⁰ part must be 0: the shape starts at rest).
pub fn expand_general_torque_in<C: ExpansionCoeff>(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    torque: &PoissonSeries<Rational>,
    order: usize,
    vx0: Option<Rational>,
    initial: &InitialValues,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<([SeriesOver<C>; 6], [C; 2]), GeneralExpansionError> {
    let n = order;
    let s0: OperatingAngle = s0.into();
    let system = first_order(reduction)?;
    let momenta: Vec<String> = reduction.free.iter().map(|v| momentum_name(v)).collect();
    let d = momenta.len();
    initial.check_names(&initial_names(reduction, true)).map_err(GeneralExpansionError::BaseMotion)?;
    let rate = format!("{}dot", reduction.shape);
    if !initial.coefficient(&rate, 0).is_zero() {
        return Err(GeneralExpansionError::BaseMotion(format!(
            "initial value of {rate}: the shape starts at rest at its operating angle, so its rate may start at \
             order eps (e.g. {rate}=eps/2), not at {}",
            initial.coefficient(&rate, 0)
        )));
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
    // State z = (p_1..p_d, x = s − s0, w = ṡ) and ż = G(z, τ).
    let mut g: Vec<ShapeFunction> = system.rates.clone();
    g.push(ShapeFunction::var(PHIDOT));
    g.push(system.acceleration.clone());
    for (i, f) in g.iter().enumerate() {
        if !at_base(f, s0, &base)?.is_zero() {
            let what = if i < d { format!("{}'", reduction.free[i]) } else { format!("{}''", reduction.shape) };
            return Err(GeneralExpansionError::BaseMotion(format!(
                "the base motion (vx = vx0, {}, the shape at rest at its operating angle, no torque) is not a \
                 relative equilibrium: {what} is not zero there{}",
                base_text(initial),
                if vx0.is_none() { " (from rest it may be: expand at a point with vx0=0)" } else { "" }
            )));
        }
    }
    let mut a: Vec<Vec<C>> = Vec::new();
    for f in &g {
        let mut row = Vec::new();
        for p in &momenta {
            row.push(C::from_rational_function(&at_base(&f.partial(p), s0, &base)?));
        }
        row.push(C::from_rational_function(&at_base(&f.d_dphi(), s0, &base)?));
        row.push(C::from_rational_function(&at_base(&f.partial(PHIDOT), s0, &base)?));
        a.push(row);
    }
    // z = (p, s − s0, ṡ) by name; the order-k solution starts at the ε^k part of their initial
    // values (the shape's offset is never given: it starts at s0).
    let mut names: Vec<String> = reduction.free.clone();
    names.push(reduction.shape.clone());
    names.push(rate.clone());
    let start = |k: usize| -> Vec<C> { initial.start(&names, k).iter().map(C::from_rational).collect() };
    let flow = LinearFlow::new(a, &names)
        .map_err(|e| GeneralExpansionError::BaseMotion(format!("{}: torque input: {e}", reduction.model_name)))?;
    let mu = flow.rates().clone();
    let tau: SeriesOver<C> = EpsSeries::new(
        vec![
            PoissonSeries::zero(),
            torque.map(|q| C::from_polynomial(twistcar_algebra::Polynomial::constant(q.clone()))),
        ],
        n,
    );
    // z's coefficients by order, z_0 the base state.
    let mut z: Vec<Vec<PoissonSeries<C>>> = base
        .iter()
        .map(|(_, v)| vec![PoissonSeries::constant(C::from_rational_function(v))])
        .chain([vec![PoissonSeries::zero()], vec![PoissonSeries::zero()]])
        .collect();
    let values_at =
        |z: &[Vec<PoissonSeries<C>>], k: usize| -> Result<HashMap<&str, SeriesOver<C>>, GeneralExpansionError> {
            let series = |c: &Vec<PoissonSeries<C>>| EpsSeries::new(c.clone(), k);
            let x = series(&z[d]);
            let (cos, sin) = crate::series::shifted_cos_sin(&x, s0)?;
            let mut values: HashMap<&str, SeriesOver<C>> = HashMap::new();
            values.insert(COS, tidy(&cos));
            values.insert(SIN, tidy(&sin));
            values.insert(PHIDOT, series(&z[d + 1]));
            values.insert(TAU, tau.truncate(k));
            for (i, p) in momenta.iter().enumerate() {
                values.insert(p.as_str(), series(&z[i]));
            }
            Ok(values)
        };
    progress(0, n);
    for k in 1..=n {
        // The order-k unknowns are still zero: G's order-k part is the forcing from below.
        let values = values_at(&z, k)?;
        let r: Vec<PoissonSeries<C>> =
            g.iter().map(|f| Ok(eval_shape(f, &values, k)?.coeff(k))).collect::<Result<_, GeneralExpansionError>>()?;
        for (zi, next) in z.iter_mut().zip(flow.solve_from(&r, &start(k))) {
            zi.push(next);
        }
        progress(k, n);
    }
    let values = values_at(&z, n)?;
    let body: Vec<SeriesOver<C>> =
        reduction.body.iter().map(|f| eval_shape(f, &values, n)).collect::<Result<_, _>>()?;
    let phi = EpsSeries::new(z[d].clone(), n);
    let theta = tidy(&body[2].map(|ts| ts.integrate_with_rates(&mu)));
    Ok(([phi, theta, body[0].clone(), body[1].clone(), body[2].clone(), tau], mu))
}
