//! The plain expression syntax: numbers (integers, decimals, `p/q`), names, `+ - * / ^`,
//! parentheses, and calls `f(x)` for the evaluators that know functions. `^` takes an integer
//! exponent (`x^-2` and `x^(-2)` are allowed). Errors carry the 1-based character position.

use crate::ratfun::RationalFunction;
use crate::ring::{Field, Rational};
use num_bigint::BigInt;
use std::fmt;

/// A parse or evaluation error, with the position (1-based, in characters) where it was found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// What is wrong.
    pub message: String,
    /// Where (1-based character index into the input).
    pub position: usize,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} at position {}", self.message, self.position)
    }
}

impl std::error::Error for ParseError {}

/// A parsed expression; every node keeps its position for error messages.
///
/// Sums and products are n-ary and runs of unary signs fold into one node, so a flat input of
/// any length gives a shallow tree; nesting (parentheses, call arguments) is bounded by
/// [`MAX_NESTING`], so evaluating and dropping a tree never exhausts the stack.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// An exact number.
    Number(Rational),
    /// A name and its position.
    Name(String, usize),
    /// −a.
    Neg(Box<Expr>),
    /// Σ ±termᵢ: `true` marks a subtracted term.
    Sum(Vec<(bool, Expr)>),
    /// Π factorᵢ^(±1): `Some(position)` marks a divisor.
    Product(Vec<(Expr, Option<usize>)>),
    /// Base, integer exponent, position of the exponent.
    Pow(Box<Expr>, i64, usize),
    /// Function name, argument, position of the name.
    Call(String, Box<Expr>, usize),
}

/// Deepest nesting of parentheses and calls the parser accepts.
pub const MAX_NESTING: usize = 200;
/// Most digits one number literal may have: more than any coefficient the default
/// [`Limits`](crate::Limits) let a result have (2^18 bits, 78 914 digits), so every printed
/// value parses back.
pub const MAX_NUMBER_DIGITS: usize = 80_000;

/// Names that read as numbers to a user but are not exact values.
const NOT_NAMES: [&str; 3] = ["inf", "infinity", "nan"];

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(Rational),
    Name(String),
    Op(char),
    LParen,
    RParen,
}

fn err(message: impl Into<String>, position: usize) -> ParseError {
    ParseError { message: message.into(), position }
}

fn lex(src: &str) -> Result<Vec<(Tok, usize)>, ParseError> {
    let chars: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let pos = i + 1;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit())) {
            let start = i;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            let int: String = chars[start..i].iter().collect();
            let mut frac = String::new();
            if i < chars.len() && chars[i] == '.' {
                i += 1;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    frac.push(chars[i]);
                    i += 1;
                }
            }
            if int.len() + frac.len() > MAX_NUMBER_DIGITS {
                return Err(err(format!("number with more than {MAX_NUMBER_DIGITS} digits"), pos));
            }
            let mut exp10: i64 = 0;
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                let neg = chars.get(j) == Some(&'-');
                if chars.get(j) == Some(&'-') || chars.get(j) == Some(&'+') {
                    j += 1;
                }
                let ds: String = chars[j..].iter().take_while(|c| c.is_ascii_digit()).collect();
                if !ds.is_empty() {
                    exp10 = ds.parse::<i64>().map_err(|_| err("number exponent out of range", pos))?;
                    if neg {
                        exp10 = -exp10;
                    }
                    i = j + ds.len();
                }
            }
            let digits = format!("{}{}", if int.is_empty() { "0" } else { &int }, frac);
            let mantissa: BigInt = digits.parse().map_err(|_| err("malformed number", pos))?;
            let scale = exp10 - frac.len() as i64;
            if scale.abs() > 10_000 {
                return Err(err("number exponent out of range (at most 10000 decimal places)", pos));
            }
            let ten = BigInt::from(10);
            let q = if scale >= 0 {
                Rational::from_integer(mantissa * num_traits::pow(ten, scale as usize))
            } else {
                Rational::new(mantissa, num_traits::pow(ten, (-scale) as usize))
            };
            out.push((Tok::Num(q), pos));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            let name: String = chars[start..i].iter().collect();
            if NOT_NAMES.contains(&name.to_ascii_lowercase().as_str()) {
                return Err(err(
                    format!(
                        "'{name}' is not allowed: values are exact numbers, and names cannot be {}",
                        NOT_NAMES.join("/")
                    ),
                    pos,
                ));
            }
            out.push((Tok::Name(name), pos));
        } else if "+-*/^".contains(c) {
            out.push((Tok::Op(c), pos));
            i += 1;
        } else if c == '(' {
            out.push((Tok::LParen, pos));
            i += 1;
        } else if c == ')' {
            out.push((Tok::RParen, pos));
            i += 1;
        } else if c.is_alphabetic() {
            return Err(err(format!("unexpected character '{c}': names use ASCII letters, digits and '_'"), pos));
        } else {
            return Err(err(format!("unexpected character '{c}'"), pos));
        }
    }
    Ok(out)
}

struct Parser {
    toks: Vec<(Tok, usize)>,
    i: usize,
    end: usize,
    depth: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.i).map(|t| &t.0)
    }
    fn pos(&self) -> usize {
        self.toks.get(self.i).map_or(self.end, |t| t.1)
    }
    fn expr(&mut self) -> Result<Expr, ParseError> {
        let mut terms = vec![(false, self.term()?)];
        while let Some(Tok::Op(c @ ('+' | '-'))) = self.peek().cloned() {
            self.i += 1;
            terms.push((c == '-', self.term()?));
        }
        Ok(if terms.len() == 1 { terms.pop().map(|t| t.1).unwrap_or(Expr::Sum(Vec::new())) } else { Expr::Sum(terms) })
    }
    fn term(&mut self) -> Result<Expr, ParseError> {
        let mut factors = vec![(self.unary()?, None)];
        while let Some(Tok::Op(c @ ('*' | '/'))) = self.peek().cloned() {
            self.i += 1;
            let pos = self.pos();
            factors.push((self.unary()?, (c == '/').then_some(pos)));
        }
        Ok(if factors.len() == 1 {
            factors.pop().map(|f| f.0).unwrap_or(Expr::Product(Vec::new()))
        } else {
            Expr::Product(factors)
        })
    }
    /// A run of signs, then a power: counted, not recursed into.
    fn unary(&mut self) -> Result<Expr, ParseError> {
        let mut negative = false;
        while let Some(Tok::Op(c @ ('+' | '-'))) = self.peek() {
            negative ^= *c == '-';
            self.i += 1;
        }
        let p = self.power()?;
        Ok(if negative { Expr::Neg(Box::new(p)) } else { p })
    }
    fn power(&mut self) -> Result<Expr, ParseError> {
        let base = self.atom()?;
        if let Some(Tok::Op('^')) = self.peek() {
            self.i += 1;
            let pos = self.pos();
            let e = self.exponent()?;
            if let Some(Tok::Op('^')) = self.peek() {
                return Err(err("write a^b^c with parentheses: (a^b)^c", self.pos()));
            }
            return Ok(Expr::Pow(Box::new(base), e, pos));
        }
        Ok(base)
    }
    fn exponent(&mut self) -> Result<i64, ParseError> {
        let pos = self.pos();
        let only_integers =
            || err("only integer powers are supported: the exponent after '^' must be an integer such as 2 or -3", pos);
        let (neg, paren) = match self.peek() {
            Some(Tok::LParen) => {
                self.i += 1;
                let neg = matches!(self.peek(), Some(Tok::Op('-')));
                if neg || matches!(self.peek(), Some(Tok::Op('+'))) {
                    self.i += 1;
                }
                (neg, true)
            }
            Some(Tok::Op('-')) => {
                self.i += 1;
                (true, false)
            }
            _ => (false, false),
        };
        let v = match self.peek() {
            Some(Tok::Num(q)) if q.is_integer() => {
                let v: i64 = q.numer().try_into().map_err(|_| err("exponent too large", pos))?;
                self.i += 1;
                v
            }
            _ => return Err(only_integers()),
        };
        if paren {
            match self.peek() {
                Some(Tok::RParen) => self.i += 1,
                None => return Err(err("unbalanced parentheses: missing ')'", self.pos())),
                Some(_) => return Err(only_integers()),
            }
        }
        Ok(if neg { -v } else { v })
    }
    /// `(` … `)` around an expression, at most [`MAX_NESTING`] deep.
    fn nested(&mut self, open: usize) -> Result<Expr, ParseError> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(err(format!("parentheses nested deeper than {MAX_NESTING} levels"), open));
        }
        let e = self.expr()?;
        self.depth -= 1;
        if self.peek() != Some(&Tok::RParen) {
            return Err(err(format!("unbalanced parentheses: '(' at position {open} is not closed"), self.pos()));
        }
        self.i += 1;
        Ok(e)
    }
    fn atom(&mut self) -> Result<Expr, ParseError> {
        let pos = self.pos();
        match self.peek().cloned() {
            Some(Tok::Num(q)) => {
                self.i += 1;
                Ok(Expr::Number(q))
            }
            Some(Tok::Name(n)) => {
                self.i += 1;
                if self.peek() == Some(&Tok::LParen) {
                    let open = self.pos();
                    self.i += 1;
                    let arg = self.nested(open)?;
                    return Ok(Expr::Call(n, Box::new(arg), pos));
                }
                Ok(Expr::Name(n, pos))
            }
            Some(Tok::LParen) => {
                self.i += 1;
                self.nested(pos)
            }
            Some(Tok::RParen) => Err(err("unbalanced parentheses: unexpected ')'", pos)),
            Some(Tok::Op(c)) => Err(err(format!("unexpected '{c}'"), pos)),
            None => Err(err("unexpected end of input", pos)),
        }
    }
}

/// Parses `src` into an expression tree.
pub fn parse_expr(src: &str) -> Result<Expr, ParseError> {
    let toks = lex(src)?;
    let end = src.chars().count() + 1;
    if toks.is_empty() {
        return Err(err("empty expression", 1));
    }
    let mut p = Parser { toks, i: 0, end, depth: 0 };
    let e = p.expr()?;
    match p.peek() {
        None => Ok(e),
        Some(Tok::RParen) => Err(err("unbalanced parentheses: unexpected ')'", p.pos())),
        Some(_) => Err(err("expected an operator", p.pos())),
    }
}

/// At most `width` characters of `src` around the 1-based character `position`, with `…` where
/// cut: error messages quote this instead of a long input.
pub fn input_window(src: &str, position: usize, width: usize) -> String {
    let n = src.chars().count();
    if n <= width {
        return src.to_string();
    }
    let centre = position.saturating_sub(1).min(n);
    let start = centre.saturating_sub(width / 2).min(n - width);
    let body: String = src.chars().skip(start).take(width).collect();
    format!("{}{body}{}", if start > 0 { "…" } else { "" }, if start + width < n { "…" } else { "" })
}

/// Why a call `f(x)` has no value in an evaluator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CallError {
    /// The evaluator has no function of this name.
    UnknownFunction,
    /// The function does not take this argument: what it needs (`"an argument k*t"`).
    Argument {
        /// The argument it takes, as a message completes "f() needs ...".
        needs: &'static str,
    },
}

/// How an evaluator treats a call `f(x)`: its value, or why it has none.
pub type CallFn<'a, F> = dyn Fn(&str, &F) -> Result<F, CallError> + 'a;

impl Expr {
    /// Evaluates in a field `F`: names map through `name`, calls through `call`.
    pub fn eval<F: Field>(&self, name: &dyn Fn(&str) -> F, call: &CallFn<'_, F>) -> Result<F, ParseError> {
        Ok(match self {
            Expr::Number(q) => F::from_rational(q),
            Expr::Name(n, _) => name(n),
            Expr::Neg(a) => a.eval(name, call)?.neg(),
            Expr::Sum(terms) => {
                let mut acc = F::zero();
                for (negated, t) in terms {
                    let v = t.eval(name, call)?;
                    acc = if *negated { acc.sub(&v) } else { acc.add(&v) };
                }
                acc
            }
            Expr::Product(factors) => {
                let mut acc = F::one();
                for (f, divisor) in factors {
                    let v = f.eval(name, call)?;
                    acc = match divisor {
                        None => acc.mul(&v),
                        Some(pos) => acc.div(&v).ok_or(err("division by zero", *pos))?,
                    };
                }
                acc
            }
            Expr::Pow(a, e, pos) => {
                let base = a.eval(name, call)?;
                let n = u32::try_from(e.unsigned_abs())
                    .ok()
                    .filter(|n| *n <= 10_000)
                    .ok_or(ParseError { message: "exponent too large".into(), position: *pos })?;
                let p = base.pow(n);
                if *e < 0 {
                    p.inv().ok_or(ParseError {
                        message: "division by zero (negative power of zero)".into(),
                        position: *pos,
                    })?
                } else {
                    p
                }
            }
            Expr::Call(f, arg, pos) => {
                let a = arg.eval(name, call)?;
                let message = match call(f, &a) {
                    Ok(v) => return Ok(v),
                    Err(CallError::UnknownFunction) => format!("unknown function '{f}'"),
                    Err(CallError::Argument { needs }) => format!("{f}() needs {needs}"),
                };
                return Err(ParseError { message, position: *pos });
            }
        })
    }
}

impl std::str::FromStr for RationalFunction {
    type Err = ParseError;
    /// Parses the plain syntax under the default [`Limits`](crate::Limits); functions are not
    /// allowed in rational expressions.
    fn from_str(src: &str) -> Result<Self, ParseError> {
        parse_expr(src)?.to_rational_function(&crate::limits::Limits::default())
    }
}
