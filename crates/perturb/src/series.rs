//! The series type of the expansions and the evaluation of model functions on it.

use std::collections::HashMap;
use twistcar_algebra::{AlgebraError, EpsSeries, PoissonSeries, Polynomial, Rational, RationalFunction, Ring};
use twistcar_model::ShapeFunction;

/// Coefficients: rational functions of the parameters (α, β, v0).
pub type Coeff = RationalFunction;
/// A function of t: a Poisson series over [`Coeff`].
pub type TimeSeries = PoissonSeries<Coeff>;
/// A truncated series in ε of functions of t.
pub type Series = EpsSeries<TimeSeries>;

/// A constant series.
pub fn constant(c: Coeff, order: usize) -> Series {
    EpsSeries::new(vec![TimeSeries::constant(c)], order)
}

/// Evaluates a polynomial whose variables are either parameters (kept symbolic in the
/// coefficients) or names bound in `values` (replaced by series).
pub fn eval_polynomial(p: &Polynomial, values: &HashMap<&str, Series>, order: usize) -> Series {
    let bound: Vec<&str> = p.variables().iter().map(String::as_str).filter(|v| values.contains_key(v)).collect();
    eval_rec(p, &bound, values, order)
}

fn eval_rec(p: &Polynomial, bound: &[&str], values: &HashMap<&str, Series>, order: usize) -> Series {
    let Some((first, rest)) = bound.split_first() else {
        return constant(RationalFunction::from_polynomial(p.clone()), order);
    };
    let coeffs = p.coefficients_in(first);
    let x = &values[first];
    // Horner in the first bound variable.
    let mut acc = EpsSeries::new(vec![], order);
    for c in coeffs.iter().rev() {
        acc = acc.mul(x);
        if !c.is_zero() {
            acc = acc.add(&eval_rec(c, rest, values, order));
        }
    }
    acc
}

/// Evaluates a function of φ (and other bound names) on series; its denominator's value at
/// ε = 0 must be invertible.
pub fn eval_shape(f: &ShapeFunction, values: &HashMap<&str, Series>, order: usize) -> Result<Series, AlgebraError> {
    let num = eval_polynomial(f.rf().numer(), values, order);
    if f.rf().denom().is_constant() {
        return Ok(num.scale(&f.rf().denom().as_constant().expect("constant").recip()));
    }
    let den = eval_polynomial(f.rf().denom(), values, order);
    let inv = den.inverse().ok_or(AlgebraError::DivisionByZero)?;
    Ok(num.mul(&inv))
}

/// d/dt of every coefficient.
pub fn time_derivative(s: &Series) -> Series {
    s.map(TimeSeries::derivative)
}

/// ∫₀ᵗ of every coefficient.
pub fn time_integral(s: &Series) -> Series {
    s.map(TimeSeries::integrate)
}

/// Substitutes exact values for parameters in every coefficient.
pub fn at_point(
    s: &Series,
    point: &HashMap<String, Rational>,
) -> Result<EpsSeries<PoissonSeries<Rational>>, AlgebraError> {
    let coeffs = s
        .coefficients()
        .iter()
        .map(|ts| {
            ts.try_map(|c| {
                let r = c.partial_eval(point)?;
                r.as_constant().ok_or_else(|| AlgebraError::MissingValue {
                    variable: r.variables().first().cloned().unwrap_or_default(),
                })
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(EpsSeries::new(coeffs, s.order()))
}
