//! Functions of the unknown series evaluated order by order ("relaxed" evaluation): a model
//! function is a graph of sums, products, quotients, cosines and sines over the unknowns, and
//! each node keeps its ε coefficients from step to step.
//!
//! At step k of a perturbation recursion the unknowns are known below ε^k and their ε^k parts
//! are still zero. A node's ε^j coefficient involves its inputs' coefficients up to ε^j only, so
//! at step k every node's coefficients below ε^(k−1) are final from earlier steps; the step
//! finalizes ε^(k−1) (its inputs' ε^(k−1) parts are known now) and forms ε^k with the unknowns'
//! ε^k parts zero: O(k) products per product node per step. Evaluating the functions in full at
//! every step (then taking their ε^k coefficient) repeated every lower order's products, and
//! cos(s0 + x) by its Taylor series in x took all powers of x anew.

use crate::operating_angle::OperatingAngle;
use crate::series::{map_for, tidy_terms, ExpansionCoeff};
use std::collections::HashMap;
use twistcar_algebra::{AlgebraError, Field, PoissonSeries, Polynomial, Rational, Ring};
use twistcar_model::ShapeFunction;

/// One node; its operands come before it (the nodes are in evaluation order).
enum Node<C> {
    /// A series given at every step ([`Relaxed::step`]'s inputs).
    Input(usize),
    /// A constant (ε⁰ only).
    Constant(C),
    /// Σ cᵢ · nodeᵢ with constant cᵢ.
    Linear(Vec<(C, usize)>),
    /// a · b.
    Product(usize, usize),
    /// a / b, b's ε⁰ coefficient a nonzero constant.
    Quotient(usize, usize),
    /// cos x (`sine` false) or sin x of an input x without ε⁰ part, with the node of its
    /// partner (sin x, or cos x): k cos_k = −Σ j x_j sin_(k−j), k sin_k = Σ j x_j cos_(k−j).
    Trig { x: usize, sine: bool, partner: usize },
}

/// Products of terms in one level from which it is formed on all cores.
const PARALLEL_PRODUCTS: usize = 2_000;

impl<C> Node<C> {
    /// The nodes whose coefficient of the same order this one's needs (a cosine's partner only
    /// at lower orders).
    fn operands(&self) -> Vec<usize> {
        match self {
            Node::Input(_) | Node::Constant(_) => vec![],
            Node::Linear(terms) => terms.iter().map(|(_, n)| *n).collect(),
            Node::Product(a, b) | Node::Quotient(a, b) => vec![*a, *b],
            Node::Trig { x, .. } => vec![*x],
        }
    }
}

/// Functions of the inputs, each a node, evaluated order by order.
pub(crate) struct Relaxed<C: ExpansionCoeff> {
    nodes: Vec<Node<C>>,
    /// Each node's coefficients: final through ε^(k−1), then its ε^k at step k.
    coefficients: Vec<Vec<PoissonSeries<C>>>,
    /// Whether a node's coefficients are tidied ([`ExpansionCoeff::tidy`]) as they form: where
    /// the full evaluation tidied its series (numerators, denominators, quotients, the driven
    /// shapes' cosines and sines), not every partial sum of a Horner scheme.
    tidied: Vec<bool>,
    /// The node of each function, in the order they were added.
    outputs: Vec<usize>,
    /// Steps taken.
    k: usize,
    /// The nodes by level ([`Relaxed::levels`]), found at the first step.
    levels: Vec<Vec<usize>>,
}

impl<C: ExpansionCoeff> Relaxed<C> {
    /// No functions yet.
    pub fn new() -> Self {
        Self {
            nodes: Vec::new(),
            coefficients: Vec::new(),
            tidied: Vec::new(),
            outputs: Vec::new(),
            k: 0,
            levels: Vec::new(),
        }
    }

    fn push(&mut self, node: Node<C>) -> usize {
        self.nodes.push(node);
        self.coefficients.push(Vec::new());
        self.tidied.push(false);
        self.nodes.len() - 1
    }

    fn push_tidied(&mut self, node: Node<C>) -> usize {
        let i = self.push(node);
        self.tidied[i] = true;
        i
    }

    /// The node of an input.
    pub fn input(&mut self, i: usize) -> usize {
        self.push(Node::Input(i))
    }

    /// cos(s0 + x) and sin(s0 + x) for the node x of an input without ε⁰ part, by the addition
    /// theorem as [`crate::series::shifted_cos_sin`] forms them.
    pub fn shifted_cos_sin(&mut self, x: usize, s0: OperatingAngle) -> (usize, usize) {
        let cos = self.nodes.len();
        self.push(Node::Trig { x, sine: false, partner: cos + 1 });
        self.push(Node::Trig { x, sine: true, partner: cos });
        let sin = cos + 1;
        let (c, s) = (C::from_rational(&s0.cos()), C::from_rational(&s0.sin()));
        if s0.is_straight() {
            return (
                self.push_tidied(Node::Linear(vec![(c.clone(), cos)])),
                self.push_tidied(Node::Linear(vec![(c, sin)])),
            );
        }
        let shifted_cos = self.push_tidied(Node::Linear(vec![(c.clone(), cos), (s.neg(), sin)]));
        let shifted_sin = self.push_tidied(Node::Linear(vec![(s, cos), (c, sin)]));
        (shifted_cos, shifted_sin)
    }

    /// Adds a function of the bound names (`bound` gives each one's node; other variables are
    /// parameters, kept in the coefficients) and returns its index among the outputs.
    pub fn add_function(&mut self, f: &ShapeFunction, bound: &HashMap<&str, usize>) -> usize {
        let num = self.polynomial(f.rf().numer(), bound);
        self.tidied[num] = true;
        let node = match f.rf().denom().as_constant() {
            Some(d) => self.push_tidied(Node::Linear(vec![(C::from_rational(&d.recip()), num)])),
            None => {
                let den = self.polynomial(f.rf().denom(), bound);
                self.tidied[den] = true;
                self.push_tidied(Node::Quotient(num, den))
            }
        };
        self.outputs.push(node);
        self.outputs.len() - 1
    }

    /// A polynomial in Horner form in its bound variables, as [`crate::series::eval_polynomial`]
    /// evaluates it.
    fn polynomial(&mut self, p: &Polynomial, bound: &HashMap<&str, usize>) -> usize {
        let names: Vec<&str> = p.variables().iter().map(String::as_str).filter(|v| bound.contains_key(v)).collect();
        self.horner(p, &names, bound)
    }

    fn horner(&mut self, p: &Polynomial, names: &[&str], bound: &HashMap<&str, usize>) -> usize {
        let Some((first, rest)) = names.split_first() else {
            return self.push(Node::Constant(C::from_polynomial(p.clone())));
        };
        let x = bound[first];
        let mut acc: Option<usize> = None;
        for c in p.coefficients_in(first).iter().rev() {
            acc = acc.map(|a| self.push(Node::Product(a, x)));
            if !c.is_zero() {
                let term = self.horner(c, rest, bound);
                acc = Some(match acc {
                    Some(a) => self.push(Node::Linear(vec![(C::one(), a), (C::one(), term)])),
                    None => term,
                });
            }
        }
        acc.unwrap_or_else(|| self.push(Node::Constant(C::zero())))
    }

    /// Step k = the steps taken + 1, `inputs[i]` the i-th input's coefficients through ε^k (its
    /// ε^k part zero where it is an unknown's): finalizes ε^(k−1) and forms ε^k of every node.
    /// Errors where a quotient's denominator has no invertible ε⁰ part.
    pub fn step(&mut self, inputs: &[&[PoissonSeries<C>]]) -> Result<(), AlgebraError> {
        self.k += 1;
        let k = self.k;
        if k >= 2 {
            self.finalize(k - 1, inputs)?;
        }
        if self.levels.is_empty() {
            self.levels = self.levels();
        }
        for j in if k == 1 { 0..=1 } else { k..=k } {
            for level in &self.levels {
                let form = |&i: &usize| {
                    let c = self.coefficient(i, j, inputs)?;
                    Ok(if self.tidied[i] { tidy_terms(&c) } else { c })
                };
                // On the cores where the level's products are many (a thread costs tens of
                // microseconds, a thousand products of terms at a point about as much).
                let work: usize = level.iter().map(|&i| self.products(i, j)).sum();
                let formed: Vec<Result<PoissonSeries<C>, AlgebraError>> = if work >= PARALLEL_PRODUCTS {
                    map_for::<C, _, _>(level, form)
                } else {
                    level.iter().map(form).collect()
                };
                for (&i, c) in level.iter().zip(formed) {
                    self.coefficients[i].push(c?);
                }
            }
        }
        Ok(())
    }

    /// The products of terms that node i's ε^j coefficient takes (about: its operands' terms).
    fn products(&self, i: usize, j: usize) -> usize {
        let len = |n: usize, l: usize| self.coefficients[n].get(l).map_or(0, PoissonSeries::len);
        let pairs = |a: usize, b: usize, ls: std::ops::Range<usize>| ls.map(|l| len(a, l) * len(b, j - l)).sum();
        match &self.nodes[i] {
            Node::Product(a, b) => pairs(*a, *b, 0..j + 1),
            Node::Quotient(_, b) => pairs(i, *b, 0..j),
            Node::Trig { x, partner, .. } => pairs(*x, *partner, 1..j + 1),
            _ => 0,
        }
    }

    /// The nodes by level: a node's ε^j coefficient needs its operands' ε^j, so each level
    /// (one more than its deepest operand's) depends only on the levels before it.
    fn levels(&self) -> Vec<Vec<usize>> {
        let mut level = vec![0usize; self.nodes.len()];
        let mut levels: Vec<Vec<usize>> = Vec::new();
        for (i, node) in self.nodes.iter().enumerate() {
            level[i] = node.operands().iter().map(|&o| level[o] + 1).max().unwrap_or(0);
            if levels.len() <= level[i] {
                levels.resize(level[i] + 1, Vec::new());
            }
            levels[level[i]].push(i);
        }
        levels
    }

    /// The ε^j coefficients formed at the step before, with the inputs' ε^j parts then zero,
    /// made final: each node's changes only by its operands' changes times their ε⁰ parts (a
    /// product's a₀ δb_j + δa_j b₀ for j ≥ 1), a few products by constants per node where
    /// forming the coefficient again takes j products of series.
    fn finalize(&mut self, j: usize, inputs: &[&[PoissonSeries<C>]]) -> Result<(), AlgebraError> {
        let mut delta: Vec<PoissonSeries<C>> = Vec::with_capacity(self.nodes.len());
        for i in 0..self.nodes.len() {
            let at = |n: usize, l: usize| &self.coefficients[n][l];
            let d = match &self.nodes[i] {
                Node::Input(n) => inputs[*n].get(j).cloned().unwrap_or_else(PoissonSeries::zero).sub(at(i, j)),
                Node::Constant(_) => PoissonSeries::zero(),
                Node::Linear(terms) => PoissonSeries::sum_all(
                    terms
                        .iter()
                        .filter(|(_, n)| !delta[*n].is_zero())
                        .map(|(c, n)| delta[*n].mul_coefficient(c))
                        .collect(),
                ),
                Node::Product(a, b) => {
                    let mut parts = Vec::new();
                    if !delta[*b].is_zero() && !at(*a, 0).is_zero() {
                        parts.push(at(*a, 0).mul(&delta[*b]));
                    }
                    if !delta[*a].is_zero() && !at(*b, 0).is_zero() {
                        parts.push(delta[*a].mul(at(*b, 0)));
                    }
                    PoissonSeries::sum_all(parts)
                }
                Node::Quotient(a, b) => {
                    // δq_j = (δa_j − q₀ δb_j) / b₀.
                    let inv = at(*b, 0).inv().ok_or(AlgebraError::DivisionByZero)?;
                    let mut parts = vec![delta[*a].clone()];
                    if !delta[*b].is_zero() {
                        parts.push(at(i, 0).mul(&delta[*b]).neg());
                    }
                    PoissonSeries::sum_all(parts).mul(&inv)
                }
                // Only the term l = j of Σ l x_l partner_(j−l) changes: δx_j · partner₀.
                Node::Trig { x, sine, partner } => {
                    let change = delta[*x].mul(at(*partner, 0));
                    if *sine {
                        change
                    } else {
                        change.neg()
                    }
                }
            };
            if !d.is_zero() {
                let c = self.coefficients[i][j].add(&d);
                self.coefficients[i][j] = if self.tidied[i] { tidy_terms(&c) } else { c };
            }
            delta.push(d);
        }
        Ok(())
    }

    /// The ε^j coefficient of node i, its operands' coefficients through ε^j known.
    fn coefficient(
        &self,
        i: usize,
        j: usize,
        inputs: &[&[PoissonSeries<C>]],
    ) -> Result<PoissonSeries<C>, AlgebraError> {
        let at = |n: usize, j: usize| &self.coefficients[n][j];
        Ok(match &self.nodes[i] {
            Node::Input(n) => inputs[*n].get(j).cloned().unwrap_or_else(PoissonSeries::zero),
            Node::Constant(c) if j == 0 => PoissonSeries::constant(c.clone()),
            Node::Constant(_) => PoissonSeries::zero(),
            Node::Linear(terms) => PoissonSeries::sum_all(
                terms.iter().filter(|(_, n)| !at(*n, j).is_zero()).map(|(c, n)| at(*n, j).mul_coefficient(c)).collect(),
            ),
            Node::Product(a, b) => PoissonSeries::sum_of_products(
                &(0..=j)
                    .filter(|&l| !at(*a, l).is_zero() && !at(*b, j - l).is_zero())
                    .map(|l| (at(*a, l), at(*b, j - l)))
                    .collect::<Vec<_>>(),
            ),
            Node::Quotient(a, b) => {
                // As `EpsSeries::inverse` takes it: only a nonzero constant is invertible.
                let inv = at(*b, 0).inv().ok_or(AlgebraError::DivisionByZero)?;
                // q_j = (a_j − Σ_{l<j} q_l b_(j−l)) / b_0.
                let known = PoissonSeries::sum_of_products(
                    &(0..j)
                        .filter(|&l| !at(i, l).is_zero() && !at(*b, j - l).is_zero())
                        .map(|l| (at(i, l), at(*b, j - l)))
                        .collect::<Vec<_>>(),
                );
                at(*a, j).sub(&known).mul(&inv)
            }
            Node::Trig { x, sine, partner } => {
                if j == 0 {
                    return Ok(if *sine { PoissonSeries::zero() } else { PoissonSeries::constant(C::one()) });
                }
                // j cos_j = −Σ_{l=1}^{j} l x_l sin_(j−l), j sin_j = Σ l x_l cos_(j−l).
                let x = &self.coefficients[*x];
                let products: Vec<PoissonSeries<C>> = (1..=j)
                    .filter(|&l| !x[l].is_zero() && !at(*partner, j - l).is_zero())
                    .map(|l| x[l].mul(at(*partner, j - l)).scale(&Rational::from_integer(l.into())))
                    .collect();
                let sign = if *sine { 1 } else { -1 };
                PoissonSeries::sum_all(products).scale(&Rational::new(sign.into(), j.into()))
            }
        })
    }

    /// The ε^k coefficient, at step k, of the function of index `output`.
    pub fn top(&self, output: usize) -> &PoissonSeries<C> {
        &self.coefficients[self.outputs[output]][self.k]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::series::{canonical, eval_shape, shifted_cos_sin, SeriesOver};
    use twistcar_algebra::{EpsSeries, FactoredFraction, PoissonKey, RationalFunction, Trig};

    type P = PoissonSeries<FactoredFraction>;

    fn coefficient(text: &str) -> FactoredFraction {
        FactoredFraction::from_rational_function(&text.parse::<RationalFunction>().unwrap())
    }

    /// An unknown's order-k coefficient, symbolic and different at every order.
    fn unknown(k: usize, shift: i64) -> P {
        let a = coefficient(&format!("(alpha + {k})/(beta + {shift})"));
        let b = coefficient(&format!("{k}*alpha - beta + {shift}"));
        P::term(PoissonKey::new(0, k as u32 % 3, Trig::Sin), a).add(&P::term(PoissonKey::new(1, 1, Trig::Cos), b))
    }

    /// At every step, each function's ε^k coefficient is that of the function evaluated in
    /// full on the series known then (the unknowns' ε^k parts zero), for a quotient with a
    /// parameter in it, cosines and sines of the shape about an angle that is not straight,
    /// and a momentum with an ε⁰ part.
    #[test]
    fn each_step_gives_the_full_evaluations_top_coefficient() {
        let f = ShapeFunction::parse("(p*w + alpha*cos_s^2 - sin_s*p)/(2 + beta*cos_s + p^2)").unwrap();
        let g = ShapeFunction::parse("sin_s*cos_s + w^3 - alpha").unwrap();
        let s0 = OperatingAngle::atan2(&rational(4, 1), &rational(3, 1)).unwrap();
        let mut relaxed = Relaxed::<FactoredFraction>::new();
        let (x, w, p) = (relaxed.input(0), relaxed.input(1), relaxed.input(2));
        let (cos, sin) = relaxed.shifted_cos_sin(x, s0);
        let bound: HashMap<&str, usize> = [("cos_s", cos), ("sin_s", sin), ("w", w), ("p", p)].into_iter().collect();
        let (fi, gi) = (relaxed.add_function(&f, &bound), relaxed.add_function(&g, &bound));
        let mut xs = vec![P::zero()];
        let mut ws = vec![P::zero()];
        let mut ps = vec![P::constant(coefficient("alpha + 1"))];
        for k in 1..=5 {
            let zero = |v: &Vec<P>| v.iter().cloned().chain([P::zero()]).collect::<Vec<P>>();
            let (xk, wk, pk) = (zero(&xs), zero(&ws), zero(&ps));
            relaxed.step(&[&xk, &wk, &pk]).unwrap();
            let series = |c: &Vec<P>| EpsSeries::new(c.clone(), k);
            let (c, s) = shifted_cos_sin(&series(&xk), s0).unwrap();
            let values: HashMap<&str, SeriesOver<FactoredFraction>> =
                [("cos_s", c), ("sin_s", s), ("w", series(&wk)), ("p", series(&pk))].into_iter().collect();
            for (function, index) in [(&f, fi), (&g, gi)] {
                let full = eval_shape(function, &values, k).unwrap().coeff(k);
                let top = EpsSeries::new(vec![relaxed.top(index).clone()], 0);
                assert!(
                    canonical(&top) == canonical(&EpsSeries::new(vec![full], 0))
                        && (k == 1 || !relaxed.top(index).is_zero()),
                    "{function} at step {k}"
                );
            }
            xs.push(unknown(k, 1));
            ws.push(unknown(k + 1, 2));
            ps.push(unknown(k + 2, 3));
        }
    }

    fn rational(p: i64, q: i64) -> Rational {
        twistcar_algebra::rational(p, q)
    }
}
