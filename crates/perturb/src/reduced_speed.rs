//! The paper's steady convention carried into the general reduction: for a model of the paper's
//! form served by the general reduction (its (u, φ) rates irrational, say), the steady series'
//! neutral speed is the paper's reduced speed v, whose ε^k parts start at 0 (v_k(0) = 0), not
//! the forward speed's. So the model's steady series are the ones the paper's route gives
//! wherever both apply, and the inertias → 0 limit of such a model is the paper's series term
//! by term.
//!
//! With the body velocity ξ = w_v(φ) v + w_u(φ) u and φ̇ = h_u(φ) u, the reduced speed is
//! v = (v_x − w_u,x(φ) φ̇ / h_u(φ)) / w_v,x(φ). After order k is solved with v_x,k(0) from the
//! steady solver, the constant that makes v_k(0) vanish is added to v_x,k: a constant along v_x
//! is a solution of the homogeneous problem (a change of the base speed is another relative
//! equilibrium), and v_k(0) moves by it over w_v,x(φ0).

use crate::series::{eval_shape, ExpansionCoeff, SeriesOver};
use std::collections::HashMap;
use twistcar_algebra::{AlgebraError, Rational};
use twistcar_model::ShapeFunction;

/// The paper's reduced speed in the general reduction's variables (functions of the first
/// shape's cos and sin, which the general reduction names as the paper's reduction does).
#[derive(Clone, Debug, PartialEq)]
pub struct ReducedSpeed {
    /// w_v,x(φ): v_x per unit v.
    pub w_v_x: ShapeFunction,
    /// w_u,x(φ): v_x per unit u.
    pub w_u_x: ShapeFunction,
    /// h_u(φ): φ̇ per unit u.
    pub h_u: ShapeFunction,
}

impl ReducedSpeed {
    /// With `point`'s parameters substituted.
    pub fn at_parameters(&self, point: &HashMap<String, Rational>) -> Result<Self, AlgebraError> {
        Ok(Self {
            w_v_x: self.w_v_x.at_parameters(point)?,
            w_u_x: self.w_u_x.at_parameters(point)?,
            h_u: self.h_u.at_parameters(point)?,
        })
    }

    /// The constant to add to v_x,k so that v_k(0) = 0, from the series through ε^k (`values`:
    /// the shape's cos and sin by their names; `vx`, `rate`: v_x's and φ̇'s coefficients by order).
    pub(crate) fn correction<C: ExpansionCoeff>(
        &self,
        values: &HashMap<&str, SeriesOver<C>>,
        vx: &[twistcar_algebra::PoissonSeries<C>],
        rate: &[twistcar_algebra::PoissonSeries<C>],
        k: usize,
    ) -> Result<C, AlgebraError> {
        let at_zero = |s: &SeriesOver<C>| -> Vec<C> { (0..=k).map(|j| s.coeff(j).at_zero()).collect() };
        let plain = |c: &[twistcar_algebra::PoissonSeries<C>]| -> Vec<C> {
            (0..=k).map(|j| c.get(j).map_or_else(C::zero, |s| s.at_zero())).collect()
        };
        let wv = at_zero(&eval_shape(&self.w_v_x, values, k)?);
        let wu = at_zero(&eval_shape(&self.w_u_x, values, k)?);
        let hu = at_zero(&eval_shape(&self.h_u, values, k)?);
        let u = divide(&plain(rate), &hu)?;
        let vx_less = subtract(&plain(vx), &multiply(&wu, &u));
        let v = divide(&vx_less, &wv)?;
        Ok(v[k].mul(&wv[0]).neg())
    }
}

fn multiply<C: ExpansionCoeff>(a: &[C], b: &[C]) -> Vec<C> {
    (0..a.len()).map(|k| (0..=k).fold(C::zero(), |acc, j| acc.add(&a[j].mul(&b[k - j])))).collect()
}

fn subtract<C: ExpansionCoeff>(a: &[C], b: &[C]) -> Vec<C> {
    a.iter().zip(b).map(|(x, y)| x.sub(y)).collect()
}

/// a / b as power series in ε (b's constant term nonzero).
fn divide<C: ExpansionCoeff>(a: &[C], b: &[C]) -> Result<Vec<C>, AlgebraError> {
    let inv0 = b[0].inv().ok_or(AlgebraError::DivisionByZero)?;
    let mut q: Vec<C> = Vec::with_capacity(a.len());
    for k in 0..a.len() {
        let rest = (1..=k).fold(a[k].clone(), |acc, j| acc.sub(&b[j].mul(&q[k - j])));
        q.push(rest.mul(&inv0));
    }
    Ok(q)
}
