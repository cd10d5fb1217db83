//! A model entry's expression tree with its names resolved once (to a shape, a velocity or a
//! parameter's value) and its numbers converted once, evaluated with exactly the operations of
//! [`Expr::eval`] in the same order, so every value is the same to the bit: the simulation of a
//! model file evaluates each entry a dozen times per step, and the names' lookups and the
//! numbers' conversions were a third of its time.

use twistcar_algebra::{Expr, Field, ToF64};

/// What a name stands for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Leaf {
    /// Shape i.
    Shape(usize),
    /// Velocity i (vx, vy, thetadot, the shape rates).
    Velocity(usize),
    /// A parameter's value (NaN for a name the model does not declare, as the tree gives).
    Value(f64),
}

/// The resolved tree.
#[derive(Clone, Debug)]
pub(crate) enum Compiled {
    /// A number, converted.
    Number(f64),
    /// A name, resolved.
    Leaf(Leaf),
    Neg(Box<Compiled>),
    Sum(Vec<(bool, Compiled)>),
    /// Factors; `true` marks a divisor.
    Product(Vec<(Compiled, bool)>),
    /// Base and integer exponent (|e| ≤ 10,000 checked when compiled).
    Pow(Box<Compiled>, i64),
    /// sin (true) or cos (false) of the argument.
    Trig(bool, Box<Compiled>),
}

impl Compiled {
    /// The tree of `e` with `leaf` resolving its names; `None` where an evaluation could fail
    /// (an unknown function, an exponent out of range): that entry keeps the tree's evaluation,
    /// which names the error.
    pub fn of(e: &Expr, leaf: &dyn Fn(&str) -> Leaf) -> Option<Self> {
        Some(match e {
            Expr::Number(q) => Compiled::Number(q.to_f64()),
            Expr::Name(n, _) => Compiled::Leaf(leaf(n)),
            Expr::Neg(a) => Compiled::Neg(Box::new(Self::of(a, leaf)?)),
            Expr::Sum(terms) => {
                Compiled::Sum(terms.iter().map(|(neg, t)| Some((*neg, Self::of(t, leaf)?))).collect::<Option<_>>()?)
            }
            Expr::Product(factors) => Compiled::Product(
                factors
                    .iter()
                    .map(|(f, divisor)| Some((Self::of(f, leaf)?, divisor.is_some())))
                    .collect::<Option<_>>()?,
            ),
            Expr::Pow(a, n, _) if n.unsigned_abs() <= 10_000 => Compiled::Pow(Box::new(Self::of(a, leaf)?), *n),
            Expr::Call(f, a, _) if f == "sin" || f == "cos" => Compiled::Trig(f == "sin", Box::new(Self::of(a, leaf)?)),
            _ => return None,
        })
    }

    /// The value over `F`, `leaf` giving the leaves', `number` a number's and `trig` sin/cos;
    /// `None` where the tree's evaluation fails (a division by zero).
    pub fn eval<F: Field>(
        &self,
        leaf: &dyn Fn(Leaf) -> F,
        number: &dyn Fn(f64) -> F,
        trig: &dyn Fn(bool, &F) -> F,
    ) -> Option<F> {
        Some(match self {
            Compiled::Number(x) => number(*x),
            Compiled::Leaf(l) => leaf(*l),
            Compiled::Neg(a) => a.eval(leaf, number, trig)?.neg(),
            Compiled::Sum(terms) => {
                let mut acc = F::zero();
                for (negated, t) in terms {
                    let v = t.eval(leaf, number, trig)?;
                    acc = if *negated { acc.sub(&v) } else { acc.add(&v) };
                }
                acc
            }
            Compiled::Product(factors) => {
                let mut acc = F::one();
                for (f, divisor) in factors {
                    let v = f.eval(leaf, number, trig)?;
                    acc = if *divisor { acc.div(&v)? } else { acc.mul(&v) };
                }
                acc
            }
            Compiled::Pow(a, e) => {
                let p = a.eval(leaf, number, trig)?.pow(e.unsigned_abs() as u32);
                if *e < 0 {
                    p.inv()?
                } else {
                    p
                }
            }
            Compiled::Trig(sine, a) => trig(*sine, &a.eval(leaf, number, trig)?),
        })
    }
}
