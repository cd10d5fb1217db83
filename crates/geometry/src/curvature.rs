//! The constraint curvature of a two-shape connection: F = ∂₁A₂ − ∂₂A₁ − [A₁, A₂] (the
//! exterior derivative minus the Lie bracket, in the body frame), whose x, y and θ components
//! are sysplotter's "height functions": the net motion per unit area a small gait encloses.

use crate::connection::Connection;
use crate::trig::{canonical, d_dangle};
use crate::GeometryError;
use twistcar_algebra::{RationalFunction, Ring};

/// The commutator of se(2) elements (x, y, θ): [a, b] = (θ_b y_a − θ_a y_b, θ_a x_b − θ_b x_a, 0).
fn bracket(a: &[RationalFunction; 3], b: &[RationalFunction; 3]) -> [RationalFunction; 3] {
    [b[2].mul(&a[1]).sub(&a[2].mul(&b[1])), a[2].mul(&b[0]).sub(&b[2].mul(&a[0])), RationalFunction::zero()]
}

impl Connection {
    /// F = ∂₁A₂ − ∂₂A₁ − [A₁, A₂] as (x, y, θ) components, exact functions of the two shapes'
    /// cosines and sines (and of the parameters left symbolic).
    pub fn curvature(&self) -> Result<[RationalFunction; 3], GeometryError> {
        if self.columns.len() != 2 {
            return Err(GeometryError::ShapeCount { model: self.model_name.clone(), shapes: self.columns.len() });
        }
        let (a1, a2) = (&self.columns[0], &self.columns[1]);
        let lie = bracket(a1, a2);
        let mut out: [RationalFunction; 3] = std::array::from_fn(|_| RationalFunction::zero());
        for (k, slot) in out.iter_mut().enumerate() {
            let d =
                d_dangle(&a2[k], &self.angles[0], &self.angles)?.sub(&d_dangle(&a1[k], &self.angles[1], &self.angles)?);
            *slot = canonical(&d.sub(&lie[k]), &self.angles)?;
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bracket_is_the_commutator_of_se2_matrices() {
        // [[0, -θ, x], [θ, 0, y], [0, 0, 0]] for a = (1, 2, 3), b = (5, 7, 11): ab - ba.
        let v = |x: [i64; 3]| x.map(|k| RationalFunction::constant(twistcar_algebra::rational(k, 1)));
        let (a, b) = ([1.0, 2.0, 3.0], [5.0, 7.0, 11.0]);
        let m = |e: [f64; 3]| [[0.0, -e[2], e[0]], [e[2], 0.0, e[1]], [0.0, 0.0, 0.0]];
        let (ma, mb) = (m(a), m(b));
        let mut c = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] = (0..3).map(|k| ma[i][k] * mb[k][j] - mb[i][k] * ma[k][j]).sum();
            }
        }
        let got = bracket(&v([1, 2, 3]), &v([5, 7, 11]));
        let value = |r: &RationalFunction| twistcar_algebra::rational_to_f64(&r.as_constant().unwrap());
        assert_eq!([value(&got[0]), value(&got[1]), value(&got[2])], [c[0][2], c[1][2], c[1][0]]);
    }
}
