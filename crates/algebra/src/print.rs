//! Text and LaTeX printing. The text form is the parser's syntax, so parse(print(x)) = x.
//!
//! Polynomials print in descending graded order, except where ascending order avoids a leading
//! minus sign (`1 - alpha`, as the paper writes factors). Rational functions print as
//! constant · numerator factors / denominator factors, both factored as far as
//! [`display_factors`] goes.

use crate::display::shared_display_factors;
use crate::poly::Polynomial;
use crate::ratfun::RationalFunction;
use crate::ring::Rational;
use num_bigint::BigInt;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::borrow::Cow;
use std::fmt::{self, Write as _};

/// Term indices in print order.
fn ordered_terms(p: &Polynomial) -> Vec<usize> {
    let deg: Vec<u32> = p.terms.iter().map(|(e, _)| e.iter().sum()).collect();
    let mut order: Vec<usize> = (0..p.terms.len()).collect();
    // Stable sort keeps lex order within a degree.
    order.sort_by_key(|&i| std::cmp::Reverse(deg[i]));
    // Ascending order where that avoids a leading minus: `1 - alpha`, not `-alpha + 1`.
    if order.first().is_some_and(|&i| p.terms[i].1.is_negative()) && p.constant_term().is_positive() {
        order.sort_by_key(|&i| deg[i]);
    }
    order
}

/// How a polynomial is written: the plain syntax or LaTeX.
struct Style {
    /// A variable's printed name.
    name: fn(&str) -> Cow<'_, str>,
    /// Writes name^e (e ≥ 1) of a printed name.
    power: fn(&mut String, &str, u32),
    /// Writes |q|.
    number: fn(&mut String, &Rational),
    /// Between factors of a term.
    times: &'static str,
}

const TEXT: Style = Style { name: |v| Cow::Borrowed(v), power: text_power, number: text_magnitude, times: "*" };

const LATEX: Style =
    Style { name: |v| Cow::Owned(latex_variable(v)), power: latex_power_of, number: latex_magnitude, times: " " };

fn text_power(out: &mut String, v: &str, e: u32) {
    out.push_str(v);
    if e != 1 {
        out.push('^');
        out.push_str(itoa::Buffer::new().format(e));
    }
}

/// Appends |n| in decimal, through machine words where it fits (most coefficients do): that
/// spares num-bigint's digit buffer and the formatting machinery.
fn push_magnitude(out: &mut String, n: &BigInt) {
    match n.magnitude().to_u128() {
        Some(w) => out.push_str(itoa::Buffer::new().format(w)),
        None => {
            let _ = write!(out, "{}", n.magnitude());
        }
    }
}

fn text_magnitude(out: &mut String, q: &Rational) {
    push_magnitude(out, q.numer());
    if !q.denom().is_one() {
        out.push('/');
        push_magnitude(out, q.denom());
    }
}

fn latex_magnitude(out: &mut String, q: &Rational) {
    if q.denom().is_one() {
        push_magnitude(out, q.numer());
    } else {
        out.push_str("\\frac{");
        push_magnitude(out, q.numer());
        out.push_str("}{");
        push_magnitude(out, q.denom());
        out.push('}');
    }
}

fn render_polynomial(p: &Polynomial, style: &Style) -> String {
    if p.is_zero() {
        return "0".into();
    }
    let mut out = String::with_capacity(16 * p.terms.len());
    let names: Vec<Cow<'_, str>> = p.vars.iter().map(|v| (style.name)(v)).collect();
    for (i, k) in ordered_terms(p).into_iter().enumerate() {
        let (e, c) = &p.terms[k];
        let neg = c.is_negative();
        if i == 0 {
            if neg {
                out.push('-');
            }
        } else {
            out.push_str(if neg { " - " } else { " + " });
        }
        let unit = c.numer().magnitude().is_one() && c.denom().is_one();
        let mut first = true;
        if !unit || e.iter().all(|x| *x == 0) {
            (style.number)(&mut out, c);
            first = false;
        }
        for (v, &x) in names.iter().zip(e).filter(|(_, x)| **x > 0) {
            if !first {
                out.push_str(style.times);
            }
            (style.power)(&mut out, v, x);
            first = false;
        }
    }
    out
}

/// The polynomial in the parser's syntax.
pub fn polynomial_text(p: &Polynomial) -> String {
    render_polynomial(p, &TEXT)
}

/// A factor with its exponent, parenthesized when it is a sum.
fn factor_text(f: &Polynomial, e: u32) -> String {
    let base = polynomial_text(f);
    let base = if f.len() > 1 { format!("({base})") } else { base };
    if e == 1 {
        base
    } else if f.len() > 1 || !base.contains('^') {
        format!("{base}^{e}")
    } else {
        format!("({base})^{e}")
    }
}

/// Factored text of a polynomial part: (unit, list of factor texts). Monomials and sums that do
/// not factor print expanded.
fn factored(p: &Polynomial) -> (Rational, Vec<String>) {
    if p.len() <= 1 {
        // A single term: coefficient and variables.
        let Some((mono, c)) = p.terms().next() else { return (Rational::zero(), vec![]) };
        let fs = mono.iter().map(|(v, e)| if *e == 1 { v.to_string() } else { format!("{v}^{e}") }).collect();
        return (c.clone(), fs);
    }
    let found = shared_display_factors(p);
    let (c, fs) = &*found;
    (c.clone(), fs.iter().map(|(f, e)| factor_text(f, *e)).collect())
}

/// The rational function in the parser's syntax: a polynomial prints expanded; a fraction prints
/// as constant · numerator factors / (denominator constant · denominator factors).
pub fn rational_function_text(r: &RationalFunction) -> String {
    if r.is_polynomial() {
        return polynomial_text(r.numer());
    }
    let (cn, nf) = factored(r.numer());
    let (cd, df) = factored(r.denom());
    let k = cn / cd;
    let (p, q) = (k.numer().clone(), k.denom().clone());
    let mut out = String::new();
    if p.is_negative() {
        out.push('-');
    }
    let mut num_items: Vec<String> = Vec::new();
    if !p.abs().is_one() || nf.is_empty() {
        num_items.push(p.abs().to_string());
    }
    num_items.extend(nf);
    out.push_str(&num_items.join("*"));
    let mut den_items: Vec<String> = Vec::new();
    if !q.is_one() {
        den_items.push(q.to_string());
    }
    den_items.extend(df);
    if den_items.len() == 1 {
        out.push('/');
        out.push_str(&den_items[0]);
    } else {
        out.push_str("/(");
        out.push_str(&den_items.join("*"));
        out.push(')');
    }
    out
}

impl fmt::Display for Polynomial {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&polynomial_text(self))
    }
}

impl fmt::Display for RationalFunction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&rational_function_text(self))
    }
}

/// LaTeX for `name^e`: a power of cos φ is typeset `\cos^{e}{\phi}`, the unambiguous form.
fn latex_power(name: &str, e: u32) -> String {
    let mut out = String::new();
    latex_power_of(&mut out, &latex_variable(name), e);
    out
}

/// Writes `v^e` for a variable's LaTeX `v`, as [`latex_power`] typesets it.
fn latex_power_of(out: &mut String, v: &str, e: u32) {
    if e == 1 {
        out.push_str(v);
        return;
    }
    let mut digits = itoa::Buffer::new();
    let e = digits.format(e);
    for f in ["\\cos{", "\\sin{"] {
        if let Some(arg) = v.strip_prefix(f) {
            for piece in [&f[..f.len() - 1], "^{", e, "}{", arg] {
                out.push_str(piece);
            }
            return;
        }
    }
    for piece in [v, "^{", e, "}"] {
        out.push_str(piece);
    }
}

/// LaTeX for a variable name: Greek letters by name, trailing digits and `_x` as subscripts.
pub fn latex_variable(name: &str) -> String {
    // cos_phi, sin_phi: the function of the variable, cos φ.
    for f in ["cos", "sin"] {
        if let Some(arg) = name.strip_prefix(f).and_then(|r| r.strip_prefix('_')).filter(|a| !a.is_empty()) {
            return format!("\\{f}{{{}}}", latex_variable(arg));
        }
    }
    // phidot, phiddot: time derivatives, φ̇ and φ̈.
    for (suffix, accent) in [("ddot", "ddot"), ("dot", "dot")] {
        if let Some(stem) = name.strip_suffix(suffix).filter(|s| !s.is_empty() && !s.ends_with('_')) {
            return format!("\\{accent}{{{}}}", latex_variable(stem));
        }
    }
    const GREEK: [&str; 24] = [
        "alpha",
        "beta",
        "gamma",
        "delta",
        "epsilon",
        "zeta",
        "eta",
        "theta",
        "iota",
        "kappa",
        "lambda",
        "mu",
        "nu",
        "xi",
        "pi",
        "rho",
        "sigma",
        "tau",
        "upsilon",
        "phi",
        "chi",
        "psi",
        "omega",
        "varepsilon",
    ];
    let (stem, sub) = match name.find('_') {
        Some(i) => (&name[..i], Some(name[i + 1..].to_string())),
        None => {
            let digits = name.len() - name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
            if digits > 0 && digits < name.len() {
                (&name[..name.len() - digits], Some(name[name.len() - digits..].to_string()))
            } else {
                (name, None)
            }
        }
    };
    let stem = if stem == "eps" {
        "\\varepsilon".to_string()
    } else if let Some(radicand) = stem.strip_prefix("sqrt").filter(|r| !r.is_empty()) {
        // The root of a named quantity: sqrtD is the square root of D.
        format!("\\sqrt{{{radicand}}}")
    } else if GREEK.contains(&stem) {
        format!("\\{stem}")
    } else if stem.len() > 1 {
        format!("\\mathrm{{{stem}}}")
    } else {
        stem.to_string()
    };
    match sub {
        Some(s) => format!("{stem}_{{{s}}}"),
        None => stem,
    }
}

/// The polynomial in LaTeX.
pub fn polynomial_latex(p: &Polynomial) -> String {
    render_polynomial(p, &LATEX)
}

fn latex_factors(p: &Polynomial) -> (Rational, Vec<String>) {
    if p.len() <= 1 {
        let Some((mono, c)) = p.terms().next() else { return (Rational::zero(), vec![]) };
        let fs = mono.iter().map(|(v, e)| latex_power(v, *e)).collect();
        return (c.clone(), fs);
    }
    let found = shared_display_factors(p);
    let (c, fs) = &*found;
    let items = fs
        .iter()
        .map(|(f, e)| {
            let body = polynomial_latex(f);
            let body = if f.len() > 1 { format!("\\left({body}\\right)") } else { body };
            if *e == 1 {
                body
            } else {
                format!("{body}^{{{e}}}")
            }
        })
        .collect();
    (c.clone(), items)
}

/// The rational function in LaTeX (`\frac{…}{…}` when there is a denominator).
pub fn rational_function_latex(r: &RationalFunction) -> String {
    if r.is_zero() {
        return "0".into();
    }
    if r.is_polynomial() {
        return polynomial_latex(&r.numer().clone());
    }
    let (cn, nf) = latex_factors(r.numer());
    let (cd, df) = latex_factors(r.denom());
    let k = cn / cd;
    let sign = if k.is_negative() { "-" } else { "" };
    let (p, q) = (k.numer().abs(), k.denom().clone());
    let mut num: Vec<String> = Vec::new();
    if !p.is_one() || nf.is_empty() {
        num.push(p.to_string());
    }
    num.extend(nf);
    let mut den: Vec<String> = Vec::new();
    if !q.is_one() {
        den.push(q.to_string());
    }
    den.extend(df);
    if den.is_empty() {
        return format!("{sign}{}", num.join(" "));
    }
    // A lone sum as the whole denominator needs no parentheses inside \frac.
    if den.len() == 1 {
        if let Some(inner) = den[0].strip_prefix("\\left(").and_then(|d| d.strip_suffix("\\right)")) {
            den[0] = inner.to_string();
        }
    }
    format!("{sign}\\frac{{{}}}{{{}}}", num.join(" "), den.join(" "))
}

#[cfg(test)]
mod tests {
    use super::latex_power;

    #[test]
    fn powers_of_cos_and_sin_put_the_exponent_on_the_function() {
        assert_eq!(latex_power("cos_phi", 2), "\\cos^{2}{\\phi}");
        assert_eq!(latex_power("sin_psi", 3), "\\sin^{3}{\\psi}");
        assert_eq!(latex_power("cos_phi", 1), "\\cos{\\phi}");
        assert_eq!(latex_power("phidot", 2), "\\dot{\\phi}^{2}");
        assert_eq!(latex_power("alpha", 4), "\\alpha^{4}");
    }
}
