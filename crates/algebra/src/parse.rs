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
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Number(Rational),
    Name(String, usize),
    Neg(Box<Expr>),
    Add(Box<Expr>, Box<Expr>),
    Sub(Box<Expr>, Box<Expr>),
    Mul(Box<Expr>, Box<Expr>),
    /// Divisor's position.
    Div(Box<Expr>, Box<Expr>, usize),
    Pow(Box<Expr>, i64, usize),
    /// Function name, argument, position of the name.
    Call(String, Box<Expr>, usize),
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(Rational),
    Name(String),
    Op(char),
    LParen,
    RParen,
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
            let mut frac = String::new();
            if i < chars.len() && chars[i] == '.' {
                i += 1;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    frac.push(chars[i]);
                    i += 1;
                }
            }
            let int: String = chars[start..i].iter().take_while(|c| c.is_ascii_digit()).collect();
            let mut exp10: i64 = 0;
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                let neg = chars.get(j) == Some(&'-');
                if chars.get(j) == Some(&'-') || chars.get(j) == Some(&'+') {
                    j += 1;
                }
                let ds: String = chars[j..].iter().take_while(|c| c.is_ascii_digit()).collect();
                if !ds.is_empty() {
                    exp10 = ds
                        .parse::<i64>()
                        .map_err(|_| ParseError { message: "exponent too large".into(), position: pos })?;
                    if neg {
                        exp10 = -exp10;
                    }
                    i = j + ds.len();
                }
            }
            let digits = format!("{}{}", if int.is_empty() { "0" } else { &int }, frac);
            let mantissa: BigInt = digits.parse().expect("digits");
            let scale = exp10 - frac.len() as i64;
            if scale.abs() > 10_000 {
                return Err(ParseError { message: "number exponent out of range".into(), position: pos });
            }
            let ten = BigInt::from(10);
            let q = if scale >= 0 {
                Rational::from_integer(mantissa * num_traits::pow(ten, scale as usize))
            } else {
                Rational::new(mantissa, num_traits::pow(ten, (-scale) as usize))
            };
            out.push((Tok::Num(q), pos));
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push((Tok::Name(chars[start..i].iter().collect()), pos));
        } else if "+-*/^".contains(c) {
            out.push((Tok::Op(c), pos));
            i += 1;
        } else if c == '(' {
            out.push((Tok::LParen, pos));
            i += 1;
        } else if c == ')' {
            out.push((Tok::RParen, pos));
            i += 1;
        } else {
            return Err(ParseError { message: format!("unexpected character '{c}'"), position: pos });
        }
    }
    Ok(out)
}

struct Parser {
    toks: Vec<(Tok, usize)>,
    i: usize,
    end: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.i).map(|t| &t.0)
    }
    fn pos(&self) -> usize {
        self.toks.get(self.i).map_or(self.end, |t| t.1)
    }
    fn expr(&mut self) -> Result<Expr, ParseError> {
        let mut lhs = self.term()?;
        while let Some(Tok::Op(c @ ('+' | '-'))) = self.peek().cloned() {
            self.i += 1;
            let rhs = self.term()?;
            lhs = if c == '+' {
                Expr::Add(Box::new(lhs), Box::new(rhs))
            } else {
                Expr::Sub(Box::new(lhs), Box::new(rhs))
            };
        }
        Ok(lhs)
    }
    fn term(&mut self) -> Result<Expr, ParseError> {
        let mut lhs = self.unary()?;
        while let Some(Tok::Op(c @ ('*' | '/'))) = self.peek().cloned() {
            self.i += 1;
            let pos = self.pos();
            let rhs = self.unary()?;
            lhs = if c == '*' {
                Expr::Mul(Box::new(lhs), Box::new(rhs))
            } else {
                Expr::Div(Box::new(lhs), Box::new(rhs), pos)
            };
        }
        Ok(lhs)
    }
    fn unary(&mut self) -> Result<Expr, ParseError> {
        match self.peek() {
            Some(Tok::Op('-')) => {
                self.i += 1;
                Ok(Expr::Neg(Box::new(self.unary()?)))
            }
            Some(Tok::Op('+')) => {
                self.i += 1;
                self.unary()
            }
            _ => self.power(),
        }
    }
    fn power(&mut self) -> Result<Expr, ParseError> {
        let base = self.atom()?;
        if let Some(Tok::Op('^')) = self.peek() {
            self.i += 1;
            let pos = self.pos();
            let e = self.exponent()?;
            return Ok(Expr::Pow(Box::new(base), e, pos));
        }
        Ok(base)
    }
    fn exponent(&mut self) -> Result<i64, ParseError> {
        let pos = self.pos();
        let bad = || ParseError { message: "the exponent after '^' must be an integer".into(), position: pos };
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
                let v: i64 = q.numer().try_into().map_err(|_| bad())?;
                self.i += 1;
                v
            }
            _ => return Err(bad()),
        };
        if paren {
            if self.peek() != Some(&Tok::RParen) {
                return Err(ParseError { message: "unbalanced parentheses: missing ')'".into(), position: self.pos() });
            }
            self.i += 1;
        }
        Ok(if neg { -v } else { v })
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
                    self.i += 1;
                    let arg = self.expr()?;
                    if self.peek() != Some(&Tok::RParen) {
                        return Err(ParseError {
                            message: "unbalanced parentheses: missing ')'".into(),
                            position: self.pos(),
                        });
                    }
                    self.i += 1;
                    return Ok(Expr::Call(n, Box::new(arg), pos));
                }
                Ok(Expr::Name(n, pos))
            }
            Some(Tok::LParen) => {
                self.i += 1;
                let e = self.expr()?;
                if self.peek() != Some(&Tok::RParen) {
                    return Err(ParseError {
                        message: format!("unbalanced parentheses: '(' at position {pos} is not closed"),
                        position: self.pos(),
                    });
                }
                self.i += 1;
                Ok(e)
            }
            Some(Tok::RParen) => {
                Err(ParseError { message: "unbalanced parentheses: unexpected ')'".into(), position: pos })
            }
            Some(Tok::Op(c)) => Err(ParseError { message: format!("unexpected '{c}'"), position: pos }),
            None => Err(ParseError { message: "unexpected end of input".into(), position: pos }),
        }
    }
}

/// Parses `src` into an expression tree.
pub fn parse_expr(src: &str) -> Result<Expr, ParseError> {
    let toks = lex(src)?;
    let end = src.chars().count() + 1;
    if toks.is_empty() {
        return Err(ParseError { message: "empty expression".into(), position: 1 });
    }
    let mut p = Parser { toks, i: 0, end };
    let e = p.expr()?;
    match p.peek() {
        None => Ok(e),
        Some(Tok::RParen) => {
            Err(ParseError { message: "unbalanced parentheses: unexpected ')'".into(), position: p.pos() })
        }
        Some(_) => Err(ParseError { message: "expected an operator".into(), position: p.pos() }),
    }
}

/// How an evaluator treats a call `f(x)`: `None` for an unknown function, else its value or a
/// message.
pub type CallFn<'a, F> = dyn Fn(&str, &F) -> Option<Result<F, String>> + 'a;

impl Expr {
    /// Evaluates in a field `F`: names map through `name`, calls through `call` (which returns
    /// `None` for an unknown function).
    pub fn eval<F: Field>(&self, name: &dyn Fn(&str) -> F, call: &CallFn<'_, F>) -> Result<F, ParseError> {
        Ok(match self {
            Expr::Number(q) => F::from_rational(q),
            Expr::Name(n, _) => name(n),
            Expr::Neg(a) => a.eval(name, call)?.neg(),
            Expr::Add(a, b) => a.eval(name, call)?.add(&b.eval(name, call)?),
            Expr::Sub(a, b) => a.eval(name, call)?.sub(&b.eval(name, call)?),
            Expr::Mul(a, b) => a.eval(name, call)?.mul(&b.eval(name, call)?),
            Expr::Div(a, b, pos) => {
                let d = b.eval(name, call)?;
                a.eval(name, call)?.div(&d).ok_or(ParseError { message: "division by zero".into(), position: *pos })?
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
                match call(f, &a) {
                    Some(r) => r.map_err(|m| ParseError { message: m, position: *pos })?,
                    None => return Err(ParseError { message: format!("unknown function '{f}'"), position: *pos }),
                }
            }
        })
    }
}

impl std::str::FromStr for RationalFunction {
    type Err = ParseError;
    /// Parses the plain syntax; functions are not allowed in rational expressions.
    fn from_str(src: &str) -> Result<Self, ParseError> {
        let e = parse_expr(src)?;
        e.eval(&|n| RationalFunction::var(n), &|_, _| None)
    }
}
