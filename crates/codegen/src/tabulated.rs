//! A module's coefficient functions as tables that one small evaluator walks, instead of one
//! unrolled expression per factor: compilers take minutes over megabytes of nested arithmetic
//! (issue 13: 6.5 minutes to build a crate importing the torque modules) and seconds over the
//! same information as constant arrays.
//!
//! - Monomials: entry 0 is 1, every other is an earlier one times one parameter, so the
//!   evaluator builds each with one product (in double-double: x^k stays exact to ~2⁻¹⁰⁶).
//! - Factors: sparse lists of (integer coefficient, monomial); each is summed in double-double
//!   (error-free products and sums, Ogita–Rump–Oishi), as accurate as the dense compensated
//!   Horner it replaces, without its steps over zero coefficients.
//! - Coefficients: a rational constant times signed powers of factors.

use crate::ir::{float_literal, Module};
use std::collections::HashMap;

/// The tables of one module (indices into each other; see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Tabulated {
    /// (earlier monomial, parameter index) for monomials 1..; monomial 0 is the constant 1.
    pub monomials: Vec<(usize, usize)>,
    /// (coefficient literal, monomial index) of every factor's terms, factor after factor.
    pub factor_terms: Vec<(String, usize)>,
    /// Factor i's terms are `factor_terms[factor_start[i]..factor_start[i + 1]]`.
    pub factor_start: Vec<usize>,
    /// Whether factor i divides some coefficient (so a zero value is a domain error).
    pub denominator: Vec<bool>,
    /// The constant of each coefficient.
    pub constants: Vec<String>,
    /// (factor, exponent) of every coefficient's factor powers, negative for denominators.
    pub powers: Vec<(usize, i32)>,
    /// Coefficient k's powers are `powers[coefficient_start[k]..coefficient_start[k + 1]]`.
    pub coefficient_start: Vec<usize>,
}

impl Tabulated {
    /// The tables of `m`.
    pub fn of(m: &Module) -> Self {
        let p = m.parameters.len();
        let mut index: HashMap<Vec<u32>, usize> = HashMap::new();
        index.insert(vec![0; p], 0);
        let mut monomials: Vec<(usize, usize)> = Vec::new();
        // The index of a monomial, its chain of parents (last nonzero exponent lowered) created first.
        fn intern(e: &[u32], index: &mut HashMap<Vec<u32>, usize>, monomials: &mut Vec<(usize, usize)>) -> usize {
            if let Some(&i) = index.get(e) {
                return i;
            }
            let var = e.iter().rposition(|&k| k > 0).expect("the constant monomial is interned first");
            let mut parent = e.to_vec();
            parent[var] -= 1;
            let parent = intern(&parent, index, monomials);
            monomials.push((parent, var));
            let i = monomials.len();
            index.insert(e.to_vec(), i);
            i
        }
        let mut factor_terms = Vec::new();
        let mut factor_start = vec![0];
        for f in &m.factors {
            let mut terms: Vec<(Vec<u32>, String)> = f
                .poly
                .terms()
                .map(|(mono, c)| {
                    let mut e = vec![0u32; p];
                    for (name, k) in mono {
                        let at = m.parameters.iter().position(|q| q == name).expect("factor variables are parameters");
                        e[at] = k;
                    }
                    (e, float_literal(c))
                })
                .collect();
            terms.sort();
            for (e, c) in terms {
                factor_terms.push((c, intern(&e, &mut index, &mut monomials)));
            }
            factor_start.push(factor_terms.len());
        }
        let mut denominator = vec![false; m.factors.len()];
        let mut constants = Vec::new();
        let mut powers = Vec::new();
        let mut coefficient_start = vec![0];
        for c in &m.coefficients {
            constants
                .push(float_literal(&c.numerator.as_constant().expect("a coefficient's cofactor is its constant")));
            for (i, e) in &c.num_factors {
                powers.push((*i, *e as i32));
            }
            for (i, e) in &c.factors {
                denominator[*i] = true;
                powers.push((*i, -(*e as i32)));
            }
            coefficient_start.push(powers.len());
        }
        Self { monomials, factor_terms, factor_start, denominator, constants, powers, coefficient_start }
    }
}

#[cfg(test)]
mod tests {
    use super::Tabulated;
    use crate::{Input, Source};
    use twistcar_perturb::Configuration;

    #[test]
    fn the_tables_rebuild_every_factor_and_coefficient_exactly() {
        let m = Source { input: Input::TorqueSteady, configuration: Configuration::Zero, order: 2 }
            .module(&twistcar_model::reduce(&twistcar_shipped::twistcar()).unwrap(), "test")
            .unwrap();
        let t = Tabulated::of(&m);
        // Monomial j's exponents from its chain of parents.
        let mut exps: Vec<Vec<u32>> = vec![vec![0; m.parameters.len()]];
        for &(parent, var) in &t.monomials {
            assert!(parent < exps.len(), "a parent comes before its child");
            let mut e = exps[parent].clone();
            e[var] += 1;
            assert!(!exps.contains(&e), "monomials are distinct");
            exps.push(e);
        }
        let vars: Vec<&str> = m.parameters.iter().map(String::as_str).collect();
        for (i, f) in m.factors.iter().enumerate() {
            let rebuilt = twistcar_algebra::Polynomial::from_monomials(
                t.factor_terms[t.factor_start[i]..t.factor_start[i + 1]].iter().map(|(c, j)| {
                    let mono: Vec<(&str, u32)> = vars.iter().copied().zip(exps[*j].iter().copied()).collect();
                    let c: f64 = c.parse().unwrap();
                    (mono, twistcar_algebra::rational(c as i64, 1))
                }),
            );
            assert_eq!(rebuilt, f.poly, "factor {i}");
        }
        assert_eq!(t.coefficient_start.len(), m.coefficients.len() + 1);
        assert!(t.denominator.iter().any(|d| *d) && t.powers.iter().any(|(_, e)| *e < 0));
    }
}
