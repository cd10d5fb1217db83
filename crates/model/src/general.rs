//! The reduction of any model file under a prescribed shape motion: the first shape driven,
//! the others held at 0. Any number m of constraints (1 ≤ m ≤ 3 on the body velocities), any
//! number of shapes, damping.
//!
//! The body velocity ξ = (v_x, v_y, θ̇) solves W_b(s) ξ + W_s(s) ṡ = 0. Eliminating the
//! constraints by exact Gaussian elimination (pivots chosen from θ̇, v_y, v_x in that order, so the
//! forward speed stays free where it can) gives ξ = N(s) p + K(s) ṡ, p the free components (the
//! momentum variables, d = 3 − m of them). Projecting the body equations
//! M_bb ξ̇ + M_bs s̈ + B_b + D_b v = W_bᵀ λ onto N eliminates λ:
//! (Nᵀ M_bb N) ṗ = −Nᵀ [M_bb (∂ξ/∂s ṡ + K s̈) + M_bs s̈ + B_b + D_b v],
//! with B from the file (derived from M unless given). τ is not needed for the motion; the
//! torque the driven shape needs follows from its own row and the body rows projected on K.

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
    /// The driven shape's name; its angle, rate and acceleration are `cos_phi`/`sin_phi`,
    /// `phidot`, `phiddot` in the expressions below.
    pub shape: String,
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
    /// The torque on the driven shape the motion needs, τ = kᵀ(M v̇ + B + D v) with
    /// k = ∂v/∂ṡ = (K, 1, 0, …) (W k = 0, so the multipliers drop out) and ṗ from `rates`: a
    /// function of the shape, its rate and acceleration, and the momenta.
    pub torque: ShapeFunction,
}

impl GeneralReduction {
    /// The reduction with the model's parameters given values (exact constants, for expanding at
    /// one parameter point).
    pub fn at_parameters(
        &self,
        point: &HashMap<String, twistcar_algebra::Rational>,
    ) -> Result<Self, twistcar_algebra::AlgebraError> {
        let at = |f: &ShapeFunction| f.at_parameters(point);
        Ok(Self {
            model_name: self.model_name.clone(),
            shape: self.shape.clone(),
            free: self.free.clone(),
            body: [at(&self.body[0])?, at(&self.body[1])?, at(&self.body[2])?],
            rates: self.rates.iter().map(at).collect::<Result<_, _>>()?,
            pivots: at(&self.pivots)?,
            torque: at(&self.torque)?,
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
    let fail = |m: String| GeneralReductionError(format!("{}: {m}", model.name));
    let driven = &model.shapes[0];
    let names = model.velocity_names();
    let n = names.len();
    // Shapes: the driven one as cos_phi/sin_phi and phidot/phiddot, the others at 0, at rest.
    let mut frozen: HashMap<String, twistcar_algebra::Rational> = HashMap::new();
    for s in &model.shapes[1..] {
        let (c, si) = trig_names(s);
        frozen.insert(c, rational(1, 1));
        frozen.insert(si, rational(0, 1));
        frozen.insert(format!("{s}dot"), rational(0, 1));
    }
    let (dc, ds) = trig_names(driven);
    let rename = |r: &RationalFunction| -> Result<ShapeFunction, GeneralReductionError> {
        let mut r = r.partial_eval(&frozen).map_err(|e| fail(e.to_string()))?;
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
    // Gaussian elimination on [W_b | −W_s ṡ], pivots from θ̇, v_y, v_x.
    let phidot = ShapeFunction::poly(twistcar_algebra::Polynomial::var(PHIDOT));
    let mut rows: Vec<(Vec<ShapeFunction>, ShapeFunction)> =
        w.iter().map(|r| (r[..3].to_vec(), r[3].mul(&phidot).neg())).collect();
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
    // The full velocity v = (ξ, ṡ_1, 0, …) and B(s, v) with it.
    let mut velocity: HashMap<String, ShapeFunction> = HashMap::new();
    for (i, name) in names.iter().enumerate() {
        let value = match i {
            0..=2 => body[i].clone(),
            3 => phidot.clone(),
            _ => ShapeFunction::poly(twistcar_algebra::Polynomial::zero()),
        };
        velocity.insert(name.clone(), value);
    }
    let (b_used, _) = model.velocity_terms_used();
    let mut b_body = Vec::new();
    for b in &b_used[..4] {
        // Velocities first (to fresh momentum names inside ξ), then the shape's trig variables.
        let mut r = b.clone();
        for name in &names {
            if r.variables().contains(name) {
                r = r.substitute(name, velocity[name].rf()).map_err(|e| fail(e.to_string()))?;
            }
        }
        b_body.push(rename(&r)?);
    }
    let v: Vec<ShapeFunction> = (0..n).map(|i| velocity[&names[i]].clone()).collect();
    let dot = |a: &[ShapeFunction], b: &[ShapeFunction]| {
        a.iter()
            .zip(b)
            .fold(ShapeFunction::poly(twistcar_algebra::Polynomial::zero()), |acc, (x, y)| acc.add(&x.mul(y)))
    };
    // ∂ξ/∂s ṡ + K s̈: the body acceleration without the N ṗ part.
    let phiddot = ShapeFunction::poly(twistcar_algebra::Polynomial::var(PHIDDOT));
    let k_col: Vec<ShapeFunction> = (0..3).map(|i| body[i].partial(PHIDOT)).collect();
    let xi_dot_rest: Vec<ShapeFunction> =
        (0..3).map(|i| body[i].d_dphi().mul(&phidot).add(&k_col[i].mul(&phiddot))).collect();
    let n_cols: Vec<Vec<ShapeFunction>> =
        free.iter().map(|&f| (0..3).map(|i| body[i].partial(&momentum_name(&names[f]))).collect()).collect();
    // Residual body force without the N ṗ term, per body row.
    let residual: Vec<ShapeFunction> = (0..3)
        .map(|i| {
            let mut acc = dot(&mass[i][..3], &xi_dot_rest).add(&mass[i][3].mul(&phiddot)).add(&b_body[i]);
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
    // The driven shape's torque: the body rows projected on K, plus the shape's own row, with
    // the body acceleration N ṗ + (∂ξ/∂s ṡ + K s̈) in full.
    let mut xi_dot = xi_dot_rest.clone();
    for (cols, rate) in n_cols.iter().zip(&rates) {
        for (x, c) in xi_dot.iter_mut().zip(cols) {
            *x = x.add(&c.mul(rate));
        }
    }
    let mut v_dot: Vec<ShapeFunction> = xi_dot;
    v_dot.push(phiddot.clone());
    v_dot.extend((4..n).map(|_| ShapeFunction::poly(twistcar_algebra::Polynomial::zero())));
    let row_force = |r: usize| dot(&mass[r], &v_dot).add(&b_body[r]).add(&dot(&damping[r], &v));
    let mut torque = row_force(3);
    for (r, k) in k_col.iter().enumerate() {
        if !k.is_zero() {
            torque = torque.add(&k.mul(&row_force(r)));
        }
    }
    let [b0, b1, b2] = [body[0].clone(), body[1].clone(), body[2].clone()];
    Ok(GeneralReduction {
        model_name: model.name.clone(),
        shape: driven.clone(),
        free: free.iter().map(|&c| names[c].clone()).collect(),
        body: [b0, b1, b2],
        rates,
        pivots,
        torque,
    })
}
