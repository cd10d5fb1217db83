//! The maximum of a function without derivatives by Nelder and Mead's simplex search: what a
//! gait's finite-amplitude optimum is found with, where the function is a series evaluation or
//! a simulation (no gradient, a few dozen variables at most).

/// When the search stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimplexOptions {
    /// The first simplex: `x0` and `x0 + step · e_i` for each coordinate i.
    pub step: f64,
    /// Stop when the simplex's values differ by at most this, relative to the best (or 1).
    pub tolerance: f64,
    /// Stop after this many evaluations of the function.
    pub max_evaluations: usize,
}

impl Default for SimplexOptions {
    fn default() -> Self {
        Self { step: 0.2, tolerance: 1e-6, max_evaluations: 400 }
    }
}

/// Where the search ended.
#[derive(Clone, Debug, PartialEq)]
pub struct SimplexMaximum {
    /// The best point found.
    pub argument: Vec<f64>,
    /// The function there.
    pub value: f64,
    /// How many times the function was evaluated.
    pub evaluations: usize,
    /// Whether the simplex's values met the tolerance (else the evaluation budget ran out).
    pub converged: bool,
}

/// The maximum of `f` near `x0` (standard coefficients: reflection 1, expansion 2, contraction
/// and shrink 1/2). A value that is not finite counts as −∞ (the search moves away from it);
/// an error of `f` ends the search with it.
pub fn maximize_simplex<E>(
    f: &mut dyn FnMut(&[f64]) -> Result<f64, E>,
    x0: &[f64],
    options: SimplexOptions,
) -> Result<SimplexMaximum, E> {
    let n = x0.len();
    let mut evaluations = 0;
    let mut eval = |x: &[f64], evaluations: &mut usize| -> Result<f64, E> {
        *evaluations += 1;
        let v = f(x)?;
        Ok(if v.is_finite() { v } else { f64::NEG_INFINITY })
    };
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    let v0 = eval(x0, &mut evaluations)?;
    simplex.push((x0.to_vec(), v0));
    for i in 0..n {
        let mut x = x0.to_vec();
        x[i] += options.step;
        let v = eval(&x, &mut evaluations)?;
        simplex.push((x, v));
    }
    let mut converged = false;
    while evaluations < options.max_evaluations {
        // Best first.
        simplex.sort_by(|a, b| b.1.total_cmp(&a.1));
        let (best, worst) = (simplex[0].1, simplex[n].1);
        if best.is_finite() && (best - worst).abs() <= options.tolerance * best.abs().max(1.0) {
            converged = true;
            break;
        }
        let centroid: Vec<f64> =
            (0..n).map(|j| simplex[..n].iter().map(|(x, _)| x[j]).sum::<f64>() / n as f64).collect();
        let along = |c: f64| -> Vec<f64> { centroid.iter().zip(&simplex[n].0).map(|(m, w)| m + c * (m - w)).collect() };
        let reflected = along(1.0);
        let vr = eval(&reflected, &mut evaluations)?;
        if vr > simplex[0].1 {
            let expanded = along(2.0);
            let ve = eval(&expanded, &mut evaluations)?;
            simplex[n] = if ve > vr { (expanded, ve) } else { (reflected, vr) };
        } else if vr > simplex[n - 1].1 {
            simplex[n] = (reflected, vr);
        } else {
            let (contracted, vc) = if vr > simplex[n].1 {
                let x = along(0.5);
                let v = eval(&x, &mut evaluations)?;
                (x, v)
            } else {
                let x = along(-0.5);
                let v = eval(&x, &mut evaluations)?;
                (x, v)
            };
            if vc > simplex[n].1.max(vr.min(simplex[n].1)) {
                simplex[n] = (contracted, vc);
            } else {
                // Shrink toward the best.
                let x_best = simplex[0].0.clone();
                for point in simplex.iter_mut().skip(1) {
                    let x: Vec<f64> = x_best.iter().zip(&point.0).map(|(b, p)| b + 0.5 * (p - b)).collect();
                    let v = eval(&x, &mut evaluations)?;
                    *point = (x, v);
                }
            }
        }
    }
    simplex.sort_by(|a, b| b.1.total_cmp(&a.1));
    let (argument, value) = simplex.swap_remove(0);
    Ok(SimplexMaximum { argument, value, evaluations, converged })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_maximum_of_a_smooth_function_is_found() {
        // -(x - 1)^2 - 10 (y + 2)^2 + 3 (Rosenbrock-like valley avoided: a plain bowl).
        let mut f = |x: &[f64]| -> Result<f64, ()> { Ok(3.0 - (x[0] - 1.0).powi(2) - 10.0 * (x[1] + 2.0).powi(2)) };
        let m =
            maximize_simplex(&mut f, &[0.0, 0.0], SimplexOptions { tolerance: 1e-12, ..Default::default() }).unwrap();
        assert!(m.converged && (m.value - 3.0).abs() < 1e-9, "{m:?}");
        assert!((m.argument[0] - 1.0).abs() < 1e-4 && (m.argument[1] + 2.0).abs() < 1e-4, "{m:?}");
        // Rosenbrock's banana: the valley floor is found within the budget.
        let mut banana =
            |x: &[f64]| -> Result<f64, ()> { Ok(-(1.0 - x[0]).powi(2) - 100.0 * (x[1] - x[0] * x[0]).powi(2)) };
        let options = SimplexOptions { tolerance: 1e-14, max_evaluations: 2000, step: 0.5 };
        let m = maximize_simplex(&mut banana, &[-1.2, 1.0], options).unwrap();
        assert!((m.argument[0] - 1.0).abs() < 1e-3 && (m.argument[1] - 1.0).abs() < 2e-3, "{m:?}");
    }

    #[test]
    fn non_finite_values_are_avoided_and_errors_end_the_search() {
        let mut f = |x: &[f64]| -> Result<f64, ()> { Ok(if x[0] > 0.5 { f64::NAN } else { x[0] }) };
        let m = maximize_simplex(&mut f, &[0.0], SimplexOptions::default()).unwrap();
        assert!(m.value <= 0.5 && m.value > 0.45, "{m:?}");
        let mut failing = |x: &[f64]| -> Result<f64, &'static str> {
            if x[0] > 0.1 {
                Err("no")
            } else {
                Ok(x[0])
            }
        };
        assert_eq!(maximize_simplex(&mut failing, &[0.0], SimplexOptions::default()), Err("no"));
    }
}
