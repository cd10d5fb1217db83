//! The reduction (8)–(12), derived symbolically from a [`BodyFrameModel`].

use crate::body::{cross4, determinant, dot, mat_vec, poly_of, primitive_vector, BodyFrameModel, VELOCITY};
use crate::shape::{ShapeFunction, COS, SIN};
use twistcar_algebra::Polynomial;

/// Name of the reduced velocities and the torque in the derived expressions.
pub const V: &str = "v";
/// Second reduced velocity.
pub const U: &str = "u";
/// Steering torque.
pub const TAU: &str = "tau";
/// φ̇ and φ̈ in F, G of (12).
pub const PHIDOT: &str = "phidot";
/// φ̈.
pub const PHIDDOT: &str = "phiddot";

/// Everything the reduction derives: the permissible directions, the reduced equations
/// (9)–(11) and the angle-input form (12).
#[derive(Clone, Debug)]
pub struct ReducedEquations {
    /// The model reduced.
    pub model_name: String,
    /// The model's parameter names.
    pub parameters: Vec<String>,
    /// Where the parameters make physical sense (the model's; sign verdicts sample inside).
    pub domains: Vec<crate::ParameterDomain>,
    /// det of the 6×6 matrix of (7), reduced mod s² + c² = 1.
    pub determinant: ShapeFunction,
    /// w_v: the permissible direction with φ̇ = 0.
    pub w_v: [ShapeFunction; 4],
    /// w_u: the permissible direction orthogonal to w_v.
    pub w_u: [ShapeFunction; 4],
    /// v̇ = f_v v² + f_u u² + f_uv u v + f_τ τ.
    pub f_v: ShapeFunction,
    /// The u² coefficient of v̇.
    pub f_u: ShapeFunction,
    /// The u v coefficient of v̇.
    pub f_uv: ShapeFunction,
    /// The τ coefficient of v̇.
    pub f_tau: ShapeFunction,
    /// u̇ = g_v v² + g_u u² + g_uv u v + g_τ τ.
    pub g_v: ShapeFunction,
    /// The u² coefficient of u̇.
    pub g_u: ShapeFunction,
    /// The u v coefficient of u̇.
    pub g_uv: ShapeFunction,
    /// The τ coefficient of u̇.
    pub g_tau: ShapeFunction,
    /// φ̇ = h_u u.
    pub h_u: ShapeFunction,
    /// The v² coefficient after eliminating τ (the engine checks it is zero).
    pub v_squared_after_elimination: ShapeFunction,
    /// v̇ = F(φ, φ̇) v + G(φ, φ̇, φ̈) with τ eliminated.
    pub big_f: ShapeFunction,
    /// G(φ, φ̇, φ̈) of (12).
    pub big_g: ShapeFunction,
}

impl ReducedEquations {
    /// The equations with the parameters given values (α, β; anything but c, s), e.g. to expand
    /// at one parameter point with exact constants instead of rational functions.
    pub fn at_parameters(
        &self,
        point: &std::collections::HashMap<String, twistcar_algebra::Rational>,
    ) -> Result<Self, twistcar_algebra::AlgebraError> {
        let f = |x: &ShapeFunction| x.at_parameters(point);
        let four = |w: &[ShapeFunction; 4]| -> Result<[ShapeFunction; 4], twistcar_algebra::AlgebraError> {
            Ok([f(&w[0])?, f(&w[1])?, f(&w[2])?, f(&w[3])?])
        };
        Ok(Self {
            model_name: self.model_name.clone(),
            parameters: self.parameters.clone(),
            domains: self.domains.clone(),
            determinant: f(&self.determinant)?,
            w_v: four(&self.w_v)?,
            w_u: four(&self.w_u)?,
            f_v: f(&self.f_v)?,
            f_u: f(&self.f_u)?,
            f_uv: f(&self.f_uv)?,
            f_tau: f(&self.f_tau)?,
            g_v: f(&self.g_v)?,
            g_u: f(&self.g_u)?,
            g_uv: f(&self.g_uv)?,
            g_tau: f(&self.g_tau)?,
            h_u: f(&self.h_u)?,
            v_squared_after_elimination: f(&self.v_squared_after_elimination)?,
            big_f: f(&self.big_f)?,
            big_g: f(&self.big_g)?,
        })
    }

    /// (name, function) rows of Table 1, in the paper's order.
    pub fn table(&self) -> Vec<(&'static str, &ShapeFunction)> {
        vec![
            ("f_v", &self.f_v),
            ("f_u", &self.f_u),
            ("f_uv", &self.f_uv),
            ("f_tau", &self.f_tau),
            ("g_v", &self.g_v),
            ("g_u", &self.g_u),
            ("g_uv", &self.g_uv),
            ("g_tau", &self.g_tau),
            ("h_u", &self.h_u),
            ("F", &self.big_f),
            ("G", &self.big_g),
        ]
    }
}

/// Why a model cannot be reduced.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ReductionError {
    /// An entry the reduction cannot take.
    Entry(crate::InvalidEntry),
    /// The model is not of the paper's form (rank, permissible directions, what it says).
    Form(String),
}

impl std::fmt::Display for ReductionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Entry(e) => write!(f, "{e}"),
            Self::Form(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for ReductionError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Entry(e) => Some(e),
            Self::Form(_) => None,
        }
    }
}

fn sf(p: Polynomial) -> ShapeFunction {
    ShapeFunction::poly(p)
}

/// Derives the reduced equations of `model`.
pub fn reduce(model: &BodyFrameModel) -> Result<ReducedEquations, ReductionError> {
    model.validate().map_err(ReductionError::Entry)?;
    let err = |m: &str| ReductionError::Form(m.to_string());
    // det of [[M, Wᵀ], [W, 0]].
    // The 6×6 matrix [[M, Wᵀ], [W, 0]] entry by entry.
    let entry = |i: usize, j: usize| -> Polynomial {
        match (i < 4, j < 4) {
            (true, true) => poly_of(&model.mass[i][j]),
            (true, false) => poly_of(&model.constraints[j - 4][i]),
            (false, true) => poly_of(&model.constraints[i - 4][j]),
            (false, false) => Polynomial::zero(),
        }
    };
    let big: Vec<Vec<Polynomial>> = (0..6).map(|i| (0..6).map(|j| entry(i, j)).collect()).collect();
    let det = sf(determinant(&big));
    if det.is_zero() {
        return Err(err("the 6x6 matrix of (7) is singular for all states"));
    }

    // Permissible directions: w_v = kernel ∩ {φ̇ = 0}, w_u = kernel ∩ w_v⊥ (generalized cross products).
    let [r1, r2] = &model.constraints;
    let e4 = [sf(Polynomial::zero()), sf(Polynomial::zero()), sf(Polynomial::zero()), sf(Polynomial::one())];
    let w_v = orient(primitive_vector(cross4(r1, r2, &e4)), 2, &model.parameters);
    let w_u = orient(primitive_vector(cross4(r1, r2, &w_v)), 3, &model.parameters);
    for (name, w) in [("w_v", &w_v), ("w_u", &w_u)] {
        if w.iter().all(ShapeFunction::is_zero) {
            return Err(ReductionError::Form(format!("{name} vanishes: the constraints do not have rank 2")));
        }
        for row in &model.constraints {
            if !dot(row, w).is_zero() {
                return Err(ReductionError::Form(format!("{name} is not permissible (internal error)")));
            }
        }
    }
    let h_u = w_u[3].clone();
    if !w_v[3].is_zero() {
        return Err(err("w_v has a phi-dot component"));
    }

    // v_b = w_v v + w_u u; v̇_b = w_v v̇ + w_u u̇ + (w_v' v + w_u' u) φ̇ with φ̇ = h_u u.
    let (v, u, tau) = (ShapeFunction::var(V), ShapeFunction::var(U), ShapeFunction::var(TAU));
    let vb: [ShapeFunction; 4] = std::array::from_fn(|i| w_v[i].mul(&v).add(&w_u[i].mul(&u)));
    let drift: [ShapeFunction; 4] =
        std::array::from_fn(|i| w_v[i].d_dphi().mul(&v).add(&w_u[i].d_dphi().mul(&u)).mul(&h_u).mul(&u));
    // B_b(v_b): substitute the velocity names.
    let b: Vec<ShapeFunction> = model
        .velocity_terms
        .iter()
        .map(|e| {
            let mut r = e.rf().clone();
            for (name, value) in VELOCITY.iter().zip(&vb) {
                r = r.substitute(name, value.rf()).expect("polynomial substitution");
            }
            ShapeFunction::new(r)
        })
        .collect();
    let m_drift = mat_vec(&model.mass, &drift);
    // Right side: E τ − B − M · drift.
    let rhs: [ShapeFunction; 4] = std::array::from_fn(|i| model.forcing[i].mul(&tau).sub(&b[i]).sub(&m_drift[i]));
    let mw_v: [ShapeFunction; 4] = mat_vec(&model.mass, &w_v).try_into().expect("4");
    let mw_u: [ShapeFunction; 4] = mat_vec(&model.mass, &w_u).try_into().expect("4");
    let (a11, a12, a21, a22) = (dot(&w_v, &mw_v), dot(&w_v, &mw_u), dot(&w_u, &mw_v), dot(&w_u, &mw_u));
    let (r1, r2) = (dot(&w_v, &rhs), dot(&w_u, &rhs));
    let det2 = a11.mul(&a22).sub(&a12.mul(&a21));
    if det2.is_zero() {
        return Err(err("the projected mass matrix is singular"));
    }
    let vdot = a22.mul(&r1).sub(&a12.mul(&r2)).div(&det2).map_err(|e| err(&e.to_string()))?;
    let udot = a11.mul(&r2).sub(&a21.mul(&r1)).div(&det2).map_err(|e| err(&e.to_string()))?;

    let coeffs = |e: &ShapeFunction| {
        let c = |m: &[(&str, u32)]| e.coefficient(m);
        let parts = [
            c(&[(V, 2), (U, 0), (TAU, 0)]),
            c(&[(V, 0), (U, 2), (TAU, 0)]),
            c(&[(V, 1), (U, 1), (TAU, 0)]),
            c(&[(V, 0), (U, 0), (TAU, 1)]),
        ];
        // Nothing else may remain.
        let rebuilt = parts[0]
            .mul(&v.mul(&v))
            .add(&parts[1].mul(&u.mul(&u)))
            .add(&parts[2].mul(&u.mul(&v)))
            .add(&parts[3].mul(&tau));
        (parts, rebuilt == *e)
    };
    let ([f_v, f_u, f_uv, f_tau], f_ok) = coeffs(&vdot);
    let ([g_v, g_u, g_uv, g_tau], g_ok) = coeffs(&udot);
    if !(f_ok && g_ok) {
        return Err(err("the reduced equations are not of the form (9)-(10)"));
    }

    // Angle input: τ from (10), into (9): v̇ = F v + G.
    let ratio = f_tau.div(&g_tau).map_err(|_| err("g_tau vanishes: phi cannot be prescribed"))?;
    let v2 = f_v.sub(&ratio.mul(&g_v));
    let phidot = ShapeFunction::var(PHIDOT);
    let phiddot = ShapeFunction::var(PHIDDOT);
    let u_of = phidot.div(&h_u).map_err(|_| err("h_u vanishes"))?;
    // u̇ = d/dt(φ̇/h_u) = φ̈/h_u − φ̇² h_u'/h_u².
    let udot_of = phiddot
        .div(&h_u)
        .expect("h_u ≠ 0")
        .sub(&phidot.mul(&phidot).mul(&h_u.d_dphi()).div(&h_u.mul(&h_u)).expect("h_u ≠ 0"));
    let big_f = f_uv.sub(&ratio.mul(&g_uv)).mul(&u_of);
    let big_g = f_u.mul(&u_of).mul(&u_of).add(&ratio.mul(&udot_of.sub(&g_u.mul(&u_of).mul(&u_of))));
    Ok(ReducedEquations {
        model_name: model.name.clone(),
        parameters: model.parameters.clone(),
        domains: model.domains.clone(),
        determinant: det,
        w_v,
        w_u,
        f_v,
        f_u,
        f_uv,
        f_tau,
        g_v,
        g_u,
        g_uv,
        g_tau,
        h_u,
        v_squared_after_elimination: v2,
        big_f,
        big_g,
    })
}

/// Orientation, the paper's convention: v moves along the arc with θ̇ = +sin φ · (…) v, so
/// w_v[2] is positive at φ = π/2; u has h_u(0) < 0 (φ̇ = −(α − 1)² u at φ = 0 for the paper's vehicle).
/// Signs are read at the reference point where every parameter is 1/7 (away from degeneracies).
fn orient(w: [ShapeFunction; 4], k: usize, params: &[String]) -> [ShapeFunction; 4] {
    let mut point: std::collections::HashMap<String, twistcar_algebra::Rational> =
        params.iter().map(|p| (p.clone(), twistcar_algebra::rational(1, 7))).collect();
    let (c, s, want_positive) = if k == 2 { (0, 1, true) } else { (1, 0, false) };
    point.insert(COS.into(), twistcar_algebra::rational(c, 1));
    point.insert(SIN.into(), twistcar_algebra::rational(s, 1));
    let value = w[k].rf().eval_rational(&point).unwrap_or_else(|_| twistcar_algebra::rational(0, 1));
    let zero = twistcar_algebra::rational(0, 1);
    let flip = if want_positive { value < zero } else { value > zero };
    if flip {
        w.map(|e| e.neg())
    } else {
        w
    }
}
