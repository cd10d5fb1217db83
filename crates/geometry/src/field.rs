//! The connection and the curvature sampled over a square of the two shapes' plane, for
//! pictures: sysplotter's vector fields and height functions, from the exact functions.

use crate::connection::Connection;
use crate::GeometryError;
use std::collections::HashMap;
use twistcar_algebra::{rational_to_f64, RationalFunction};

/// Where |pivots| is at most this, the point is taken as singular (the pivots are O(1) away
/// from the singular set; on it rounding leaves about 1e-16).
const SINGULAR: f64 = 1e-9;

/// A denominator at most this times its largest coefficient counts as zero (rounding in an
/// expanded product of O(1) trigonometric values leaves about 1e-16 of it).
const VANISHING: f64 = 1e-12;

/// How far beside a removable 0/0 the function is evaluated.
const OFF: f64 = 1e-4;

/// The body components, as the pictures and outputs name them.
pub const COMPONENTS: [&str; 3] = ["x", "y", "theta"];

/// Values on an n × n grid of (s₁, s₂) ∈ [lo, hi]²; `[i][k]` is s₁ = `axis[i]`, s₂ = `axis[k]`.
/// On the singular set (where the pivots vanish) the values are NaN.
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeGrid {
    /// The two shapes' names.
    pub shapes: [String; 2],
    /// The sample values along each shape.
    pub axis: Vec<f64>,
    /// `connection[c][j]`: component c (x, y, θ) of A_j.
    pub connection: [[Vec<Vec<f64>>; 2]; 3],
    /// The curvature's components (x, y, θ).
    pub curvature: [Vec<Vec<f64>>; 3],
    /// The elimination's pivots (zero on the singular set).
    pub pivots: Vec<Vec<f64>>,
}

impl ShapeGrid {
    /// Samples `connection` (every parameter given a value) and its `curvature` at n × n points
    /// of [lo, hi]².
    pub fn sample(
        connection: &Connection,
        curvature: &[RationalFunction; 3],
        (lo, hi): (f64, f64),
        n: usize,
    ) -> Result<Self, GeometryError> {
        if connection.columns.len() != 2 {
            let (model, shapes) = (connection.model_name.clone(), connection.columns.len());
            return Err(GeometryError::ShapeCount { model, shapes });
        }
        let axis: Vec<f64> = (0..n).map(|i| lo + (hi - lo) * i as f64 / (n.max(2) - 1) as f64).collect();
        // NaN where the written form's denominator is 0 to rounding: an expanded product such as
        // (cos s1 - cos s2)(...) leaves about 1e-17 instead of 0 at s1 = s2, and the quotient of
        // two such residues is noise, not the function's value. `scale`: the denominator's
        // largest coefficient.
        let value = |f: &RationalFunction, scale: f64, point: &HashMap<String, f64>| -> Result<f64, GeometryError> {
            let den = f.denom().eval_f64(point)?;
            if den.abs() <= VANISHING * scale {
                return Ok(f64::NAN);
            }
            let v = f.numer().eval_f64(point)? / den;
            Ok(if v.is_finite() { v } else { f64::NAN })
        };
        let scale_of =
            |f: &RationalFunction| f.denom().terms().map(|(_, c)| rational_to_f64(c).abs()).fold(0.0f64, f64::max);
        let at = |a: f64, b: f64| -> HashMap<String, f64> {
            let mut point = HashMap::new();
            for ((c, s), x) in connection.angles.iter().zip([a, b]) {
                point.insert(c.clone(), x.cos());
                point.insert(s.clone(), x.sin());
            }
            point
        };
        let pivot_scale = scale_of(&connection.pivots);
        let pivots = axis
            .iter()
            .map(|&a| axis.iter().map(|&b| value(&connection.pivots, pivot_scale, &at(a, b))).collect())
            .collect::<Result<Vec<Vec<f64>>, _>>()?;
        // On the singular set (the pivots vanish) nothing is defined: NaN. Elsewhere a 0/0 of
        // the written form (its denominators vanish where the function does not, as on the
        // snake's s1 = s2) takes the function's limit from points beside it.
        let grid = |f: &RationalFunction| -> Result<Vec<Vec<f64>>, GeometryError> {
            let scale = scale_of(f);
            let mut rows = Vec::with_capacity(n);
            for (i, &a) in axis.iter().enumerate() {
                let mut row = Vec::with_capacity(n);
                for (k, &b) in axis.iter().enumerate() {
                    let pivot = pivots[i][k];
                    let v = if pivot.is_nan() || pivot.abs() <= SINGULAR {
                        f64::NAN
                    } else {
                        let v = value(f, scale, &at(a, b))?;
                        if v.is_nan() {
                            // The mean of two points 1e-4 off on either side: first-order
                            // errors cancel (about 1e-8), and rounding in the 0/0 stays small.
                            (value(f, scale, &at(a + OFF, b - OFF))? + value(f, scale, &at(a - OFF, b + OFF))?) / 2.0
                        } else {
                            v
                        }
                    };
                    row.push(v);
                }
                rows.push(row);
            }
            Ok(rows)
        };
        let column = |c: usize| -> Result<[Vec<Vec<f64>>; 2], GeometryError> {
            Ok([grid(&connection.columns[0][c])?, grid(&connection.columns[1][c])?])
        };
        Ok(Self {
            shapes: [connection.shapes[0].clone(), connection.shapes[1].clone()],
            connection: [column(0)?, column(1)?, column(2)?],
            curvature: [grid(&curvature[0])?, grid(&curvature[1])?, grid(&curvature[2])?],
            pivots,
            axis,
        })
    }
}
