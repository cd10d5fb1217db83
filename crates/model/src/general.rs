//! The reduction of any model file under a prescribed shape motion: every shape moving, the
//! first one's angle, rate and acceleration named `cos_phi`/`sin_phi`, `phidot`, `phiddot`, the
//! others' under their own names (`cos_psi`, `sin_psi`, `psidot`, `psiddot`), so that an
//! expansion can drive several shapes or hold the others at 0 ([`GeneralReduction::holding`]).
//! Any number m of constraints (1 ≤ m ≤ 3 on the body velocities), any number of shapes, damping.
//!
//! The body velocity ξ = (v_x, v_y, θ̇) solves W_b(s) ξ + W_s(s) ṡ = 0. Eliminating the
//! constraints by exact Gaussian elimination (pivots chosen from θ̇, v_y, v_x in that order, so the
//! forward speed stays free where it can) gives ξ = N(s) p + K(s) ṡ, p the free components (the
//! momentum variables, d = 3 − m of them). Projecting the body equations
//! M_bb ξ̇ + M_bs s̈ + B_b + D_b v = W_bᵀ λ onto N eliminates λ:
//! (Nᵀ M_bb N) ṗ = −Nᵀ [M_bb (∂ξ/∂s ṡ + K s̈) + M_bs s̈ + B_b + D_b v],
//! with B from the file (derived from M unless given). τ is not needed for the motion; the
//! torque each shape needs follows from its own row and the body rows projected on its column
//! of K (a torque-driven expansion solves those torques for the driven shapes' accelerations).

use crate::file::{trig_names, ModelFile};
use crate::reduce::{PHIDDOT, PHIDOT};
use crate::shape::{ShapeFunction, COS, SIN};
use std::collections::HashMap;
use std::fmt;
use twistcar_algebra::{rational, RationalFunction};

/// The momentum variable of a free body velocity: `p_x`, `p_y`, `p_theta` for vx, vy, thetadot.
pub fn momentum_name(velocity: &str) -> String {
    match velocity {
        "vx" => "p_x".into(),
        "vy" => "p_y".into(),
        "thetadot" => "p_theta".into(),
        other => format!("p_{other}"),
    }
}

/// The motion of a model under its first shape's prescribed motion.
#[derive(Clone, Debug)]
pub struct GeneralReduction {
    /// The model's name.
    pub model_name: String,
    /// The first shape's name; its angle, rate and acceleration are `cos_phi`/`sin_phi`,
    /// `phidot`, `phiddot` in the expressions below.
    pub shape: String,
    /// The other shapes, with the names their (cos, sin, rate, acceleration) take in the
    /// expressions ([`shape_names`], renamed where they would be the first shape's); none once
    /// [`GeneralReduction::holding`] has fixed them.
    pub others: Vec<(String, [String; 4])>,
    /// The free body velocities (names among vx, vy, thetadot), whose momentum variables
    /// [`momentum_name`] the expressions use.
    pub free: Vec<String>,
    /// (v_x, v_y, θ̇) = N p + K ṡ, as functions of the shape, its rate and the momenta.
    pub body: [ShapeFunction; 3],
    /// ṗ for each momentum variable: a polynomial of degree ≤ 2 in the momenta, with
    /// coefficients functions of the shape, its rate and its acceleration.
    pub rates: Vec<ShapeFunction>,
    /// The product of the elimination's pivots: where it vanishes, the constraints do not
    /// determine the body velocity.
    pub pivots: ShapeFunction,
    /// The torque on each shape (the first, then [`GeneralReduction::others`] in order) the
    /// motion needs, τ_j = k_jᵀ(M v̇ + B + D v) with k_j = ∂v/∂ṡ_j = (K_j, e_j) (W k_j = 0, so
    /// the multipliers drop out) and ṗ from `rates`: functions of the shapes, their rates and
    /// accelerations, and the momenta.
    pub torques: Vec<ShapeFunction>,
}

impl GeneralReduction {
    /// Every shape with the names its (cos, sin, rate, acceleration) take in the expressions:
    /// the first shape's are [`COS`], [`SIN`], [`PHIDOT`], [`PHIDDOT`], then
    /// [`GeneralReduction::others`] in order.
    pub fn shape_variables(&self) -> Vec<(&str, [String; 4])> {
        std::iter::once((self.shape.as_str(), [COS, SIN, PHIDOT, PHIDDOT].map(String::from)))
            .chain(self.others.iter().map(|(s, n)| (s.as_str(), n.clone())))
            .collect()
    }

    /// Whether the vehicle is principally kinematic: the constraints leave no body velocity
    /// free (no momentum), so the body's motion is the shapes' alone, ξ = −A(s) ṡ.
    pub fn is_kinematic(&self) -> bool {
        self.free.is_empty()
    }
}

/// The names a shape's angle, rate and acceleration take in a reduction's expressions:
/// (cos, sin, rate, acceleration), e.g. `cos_psi`, `sin_psi`, `psidot`, `psiddot`.
pub fn shape_names(shape: &str) -> [String; 4] {
    let (c, s) = trig_names(shape);
    [c, s, format!("{shape}dot"), format!("{shape}ddot")]
}

/// The expression names of a shape other than the first (number `index`): its own, unless a
/// shape named `phi` that is not first would take the first shape's; then suffixed by `#index`,
/// which no name in a file can be.
fn other_shape_names(shape: &str, index: usize) -> [String; 4] {
    let names = shape_names(shape);
    if names.iter().any(|n| [COS, SIN, PHIDOT, PHIDDOT].contains(&n.as_str())) {
        names.map(|n| format!("{n}#{index}"))
    } else {
        names
    }
}

impl GeneralReduction {
    /// The torque on the first shape ([`GeneralReduction::torques`]).
    pub fn torque(&self) -> &ShapeFunction {
        &self.torques[0]
    }

    /// The reduction with the model's parameters given values (exact constants, for expanding at
    /// one parameter point).
    pub fn at_parameters(
        &self,
        point: &HashMap<String, twistcar_algebra::Rational>,
    ) -> Result<Self, twistcar_algebra::AlgebraError> {
        self.map(self.others.clone(), |f| f.at_parameters(point))
    }

    /// The reduction with the other shapes held at 0, at rest: functions of the first shape alone.
    pub fn holding(&self) -> Result<Self, twistcar_algebra::AlgebraError> {
        let mut frozen: HashMap<String, twistcar_algebra::Rational> = HashMap::new();
        for (_, [c, si, rate, acceleration]) in self.others.clone() {
            frozen.insert(c, rational(1, 1));
            for name in [si, rate, acceleration] {
                frozen.insert(name, rational(0, 1));
            }
        }
        self.map(Vec::new(), |f| Ok(ShapeFunction::new(f.rf().partial_eval(&frozen)?)))
    }

    /// The reduction in the first shape's offset x = s − s0 from an operating angle s0 given by
    /// its cosine and sine (functions of the parameters, e.g. of a symbolic angle's half-angle
    /// tangent): every function of s rewritten as the function of x it is
    /// ([`ShapeFunction::shifted`]), the rates and accelerations unchanged.
    pub fn shifted(
        &self,
        cos0: &twistcar_algebra::RationalFunction,
        sin0: &twistcar_algebra::RationalFunction,
    ) -> Result<Self, twistcar_algebra::AlgebraError> {
        self.map(self.others.clone(), |f| f.shifted(cos0, sin0))
    }

    /// The same reduction with `f` applied to each of its functions.
    fn map(
        &self,
        others: Vec<(String, [String; 4])>,
        f: impl Fn(&ShapeFunction) -> Result<ShapeFunction, twistcar_algebra::AlgebraError>,
    ) -> Result<Self, twistcar_algebra::AlgebraError> {
        // Held shapes leave the list with their names (their torques would be holding torques).
        let torques = self.torques[..1 + others.len()].iter().map(&f).collect::<Result<_, _>>()?;
        Ok(Self {
            model_name: self.model_name.clone(),
            shape: self.shape.clone(),
            others,
            free: self.free.clone(),
            body: [f(&self.body[0])?, f(&self.body[1])?, f(&self.body[2])?],
            rates: self.rates.iter().map(&f).collect::<Result<_, _>>()?,
            pivots: f(&self.pivots)?,
            torques,
        })
    }
}

/// Why a model cannot be reduced this way.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeneralReductionError(pub String);

impl fmt::Display for GeneralReductionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for GeneralReductionError {}

/// Reduces `model` with its first shape driven and the others fixed at 0.
pub fn reduce_general(model: &ModelFile) -> Result<GeneralReduction, GeneralReductionError> {
    reduce_general_moving(model)?
        .holding()
        .map_err(|e| GeneralReductionError(format!("{}: holding the other shapes at 0: {e}", model.name)))
}

/// Reduces `model` with every shape moving (prescribed): the expressions keep the other shapes'
/// angles, rates and accelerations as variables ([`shape_names`]).
pub fn reduce_general_moving(model: &ModelFile) -> Result<GeneralReduction, GeneralReductionError> {
    let fail = |m: String| GeneralReductionError(format!("{}: {m}", model.name));
    let driven = &model.shapes[0];
    let others: Vec<(String, [String; 4])> =
        model.shapes.iter().enumerate().skip(1).map(|(i, s)| (s.clone(), other_shape_names(s, i + 1))).collect();
    let names = model.velocity_names();
    let n = names.len();
    // Shapes: the first as cos_phi/sin_phi and phidot/phiddot, the others under their own names
    // (renamed first where those are the first shape's).
    let (dc, ds) = trig_names(driven);
    let rename = |r: &RationalFunction| -> Result<ShapeFunction, GeneralReductionError> {
        let mut r = r.clone();
        for (s, internal) in &others {
            let [c, si, _, _] = shape_names(s);
            for (from, to) in [(c, &internal[0]), (si, &internal[1])] {
                if &from != to && r.variables().contains(&from) {
                    r = r.substitute(&from, &RationalFunction::var(to)).map_err(|e| fail(e.to_string()))?;
                }
            }
        }
        if dc != COS {
            for (from, to) in [(dc.as_str(), COS), (ds.as_str(), SIN)] {
                r = r.substitute(from, &RationalFunction::var(to)).map_err(|e| fail(e.to_string()))?;
            }
        }
        Ok(ShapeFunction::new(r))
    };
    let matrix = |m: &[Vec<RationalFunction>]| -> Result<Vec<Vec<ShapeFunction>>, GeneralReductionError> {
        m.iter().map(|row| row.iter().map(&rename).collect()).collect()
    };
    let mass = matrix(&model.mass)?;
    let damping = matrix(&model.damping)?;
    let w = matrix(&model.constraints)?;
    let m = w.len();
    if m > 3 {
        return Err(fail(format!("{m} constraints on 3 body velocities: the vehicle cannot move")));
    }
    // Each shape's rate and acceleration, the first's as phidot, phiddot.
    let rate_names: Vec<String> =
        std::iter::once(PHIDOT.to_string()).chain(others.iter().map(|(_, n)| n[2].clone())).collect();
    let acceleration_names: Vec<String> =
        std::iter::once(PHIDDOT.to_string()).chain(others.iter().map(|(_, n)| n[3].clone())).collect();
    let shape_rates: Vec<ShapeFunction> = rate_names.iter().map(|r| ShapeFunction::var(r)).collect();
    let shape_accelerations: Vec<ShapeFunction> = acceleration_names.iter().map(|r| ShapeFunction::var(r)).collect();
    let phidot = shape_rates[0].clone();
    let zero = || ShapeFunction::constant(rational(0, 1));
    let sum = |terms: Vec<ShapeFunction>| terms.into_iter().fold(zero(), |acc, x| acc.add(&x));
    // d/dt of a function of the shapes: Σ_j ∂f/∂s_j ṡ_j (the first shape's d/dφ, the others' by
    // the chain rule through their cos and sin).
    let time_derivative = |f: &ShapeFunction| -> ShapeFunction {
        let mut acc = f.d_dphi().mul(&phidot);
        for ((_, [c, si, _, _]), rate) in others.iter().zip(&shape_rates[1..]) {
            let d = f.partial(c).mul(&ShapeFunction::var(si).neg()).add(&f.partial(si).mul(&ShapeFunction::var(c)));
            acc = acc.add(&d.mul(rate));
        }
        acc
    };
    // Gaussian elimination on [W_b | −W_s ṡ], pivots from θ̇, v_y, v_x.
    let mut rows: Vec<(Vec<ShapeFunction>, ShapeFunction)> = w
        .iter()
        .map(|r| (r[..3].to_vec(), sum(r[3..].iter().zip(&shape_rates).map(|(x, y)| x.mul(y)).collect()).neg()))
        .collect();
    let mut pivot_of_row: Vec<usize> = Vec::new();
    let mut pivots = ShapeFunction::poly(twistcar_algebra::Polynomial::one());
    for r in 0..m {
        let col = [2usize, 1, 0]
            .into_iter()
            .find(|c| !pivot_of_row.contains(c) && !rows[r].0[*c].is_zero())
            .ok_or_else(|| {
                fail("the constraints are dependent on the body velocities (a row is a combination of others)".into())
            })?;
        let p = rows[r].0[col].clone();
        pivots = pivots.mul(&p);
        let normalize = |x: &ShapeFunction| x.div(&p).map_err(|e| fail(e.to_string()));
        let row: Vec<ShapeFunction> = rows[r].0.iter().map(normalize).collect::<Result<_, _>>()?;
        let rhs = normalize(&rows[r].1)?;
        rows[r] = (row, rhs);
        for other in 0..m {
            if other == r || rows[other].0[col].is_zero() {
                continue;
            }
            let f = rows[other].0[col].clone();
            let (pr, prhs) = (rows[r].0.clone(), rows[r].1.clone());
            for (x, y) in rows[other].0.iter_mut().zip(&pr) {
                *x = x.sub(&f.mul(y));
            }
            rows[other].1 = rows[other].1.sub(&f.mul(&prhs));
        }
        pivot_of_row.push(col);
    }
    let free: Vec<usize> = (0..3).filter(|c| !pivot_of_row.contains(c)).collect();
    let p_var = |c: usize| ShapeFunction::poly(twistcar_algebra::Polynomial::var(&momentum_name(&names[c])));
    let mut body: Vec<ShapeFunction> =
        (0..3).map(|_| ShapeFunction::poly(twistcar_algebra::Polynomial::zero())).collect();
    for &c in &free {
        body[c] = p_var(c);
    }
    for (r, &c) in pivot_of_row.iter().enumerate() {
        let mut x = rows[r].1.clone();
        for &f in &free {
            x = x.sub(&rows[r].0[f].mul(&p_var(f)));
        }
        body[c] = x;
    }
    // The full velocity v = (ξ, ṡ_1, ṡ_2, …) and B(s, v) with it.
    let mut velocity: HashMap<String, ShapeFunction> = HashMap::new();
    for (i, name) in names.iter().enumerate() {
        let value = if i < 3 { body[i].clone() } else { shape_rates[i - 3].clone() };
        velocity.insert(name.clone(), value);
    }
    let (b_used, _) = model.velocity_terms_used();
    let mut b_body = Vec::new();
    for b in &b_used {
        // The shapes' trig variables first, then the velocities all at once (through names no
        // file can use: a velocity's value may contain another velocity's name, e.g. `phidot`).
        let mut r = rename(b)?.rf().clone();
        for (i, name) in names.iter().enumerate() {
            if r.variables().contains(name) {
                r = r.substitute(name, &RationalFunction::var(&format!("#v{i}"))).map_err(|e| fail(e.to_string()))?;
            }
        }
        for (i, name) in names.iter().enumerate() {
            let temporary = format!("#v{i}");
            if r.variables().contains(&temporary) {
                r = r.substitute(&temporary, velocity[name].rf()).map_err(|e| fail(e.to_string()))?;
            }
        }
        b_body.push(ShapeFunction::new(r));
    }
    let v: Vec<ShapeFunction> = (0..n).map(|i| velocity[&names[i]].clone()).collect();
    let dot = |a: &[ShapeFunction], b: &[ShapeFunction]| {
        a.iter()
            .zip(b)
            .fold(ShapeFunction::poly(twistcar_algebra::Polynomial::zero()), |acc, (x, y)| acc.add(&x.mul(y)))
    };
    // ∂ξ/∂s ṡ + K s̈: the body acceleration without the N ṗ part.
    let k_cols: Vec<Vec<ShapeFunction>> =
        rate_names.iter().map(|r| (0..3).map(|i| body[i].partial(r)).collect()).collect();
    let xi_dot_rest: Vec<ShapeFunction> = (0..3)
        .map(|i| {
            let mut acc = time_derivative(&body[i]);
            for (k, a) in k_cols.iter().zip(&shape_accelerations) {
                acc = acc.add(&k[i].mul(a));
            }
            acc
        })
        .collect();
    let n_cols: Vec<Vec<ShapeFunction>> =
        free.iter().map(|&f| (0..3).map(|i| body[i].partial(&momentum_name(&names[f]))).collect()).collect();
    // Residual body force without the N ṗ term, per body row.
    let residual: Vec<ShapeFunction> = (0..3)
        .map(|i| {
            let mut acc =
                dot(&mass[i][..3], &xi_dot_rest).add(&dot(&mass[i][3..], &shape_accelerations)).add(&b_body[i]);
            acc = acc.add(&dot(&damping[i], &v));
            acc
        })
        .collect();
    let d = free.len();
    let a: Vec<Vec<ShapeFunction>> = (0..d)
        .map(|i| {
            (0..d)
                .map(|j| dot(&n_cols[i], &(0..3).map(|r| dot(&mass[r][..3], &n_cols[j])).collect::<Vec<_>>()))
                .collect()
        })
        .collect();
    let rhs: Vec<ShapeFunction> = (0..d).map(|i| dot(&n_cols[i], &residual).neg()).collect();
    let singular =
        || fail("the momenta's mass matrix N^T M N is singular: the free velocities carry no inertia".into());
    let rates = match d {
        0 => vec![],
        1 => vec![rhs[0].div(&a[0][0]).map_err(|_| singular())?],
        2 => {
            let det = a[0][0].mul(&a[1][1]).sub(&a[0][1].mul(&a[1][0]));
            if det.is_zero() {
                return Err(singular());
            }
            let x0 = a[1][1].mul(&rhs[0]).sub(&a[0][1].mul(&rhs[1]));
            let x1 = a[0][0].mul(&rhs[1]).sub(&a[1][0].mul(&rhs[0]));
            vec![x0.div(&det).map_err(|_| singular())?, x1.div(&det).map_err(|_| singular())?]
        }
        _ => return Err(fail("no constraints: the body moves freely (nothing to reduce)".into())),
    };
    // Each shape's torque: the body rows projected on its K column, plus the shape's own row,
    // with the body acceleration N ṗ + (∂ξ/∂s ṡ + K s̈) in full.
    let mut xi_dot = xi_dot_rest.clone();
    for (cols, rate) in n_cols.iter().zip(&rates) {
        for (x, c) in xi_dot.iter_mut().zip(cols) {
            *x = x.add(&c.mul(rate));
        }
    }
    let mut v_dot: Vec<ShapeFunction> = xi_dot;
    v_dot.extend(shape_accelerations.iter().cloned());
    let row_force = |r: usize| dot(&mass[r], &v_dot).add(&b_body[r]).add(&dot(&damping[r], &v));
    // A body row's force only where some shape's K column reaches it.
    let body_forces: Vec<Option<ShapeFunction>> =
        (0..3).map(|r| k_cols.iter().any(|k| !k[r].is_zero()).then(|| row_force(r))).collect();
    let torques: Vec<ShapeFunction> = k_cols
        .iter()
        .enumerate()
        .map(|(j, k)| {
            let mut torque = row_force(3 + j);
            for (force, k) in body_forces.iter().zip(k) {
                if let (Some(force), false) = (force, k.is_zero()) {
                    torque = torque.add(&k.mul(force));
                }
            }
            torque
        })
        .collect();
    let [b0, b1, b2] = [body[0].clone(), body[1].clone(), body[2].clone()];
    Ok(GeneralReduction {
        model_name: model.name.clone(),
        shape: driven.clone(),
        others,
        free: free.iter().map(|&c| names[c].clone()).collect(),
        body: [b0, b1, b2],
        rates,
        pivots,
        torques,
    })
}
