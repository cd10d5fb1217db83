//! A gait: the driven shape's motion s(t) = s0 + ε g(t), g a finite trig polynomial in t with
//! exact coefficients (ω = 1 after nondimensionalization), written as on the command line:
//! `phi = sin(t) + 1/3*sin(3*t)`, `psi = cos(2*t)/2 - 0.25*sin(t)`, `phi = sin(t)^3`.
//!
//! Grammar: `NAME = SUM`; a sum of terms joined by `+`/`-`; a term is a product of factors joined
//! by `*` and `/` (a divisor must be a number); a factor is a number (integer or decimal, read as
//! an exact fraction), `sin(K*t)`, `cos(K*t)` (`t` for K = 1), `triangle(K)` (the triangle wave
//! through its odd harmonic K, [`triangle_series`]), `square(K)` (the square wave likewise,
//! [`square_series`]; for torques), or a parenthesized sum, with an optional
//! integer power `^E`. Limits keep every gait small: harmonics ≤ 1000, powers ≤ 16, 40
//! digits per number (also in what a product is bound to reach), 5·10⁵ term products in all, and 250,000 characters (enough for the
//! printed form of any gait these limits allow: 2001 terms of two 40-digit numbers, so every
//! accepted gait prints to text that is accepted again).

use std::fmt;
use twistcar_algebra::{rational, PoissonSeries, Rational, Ring};

/// Longest gait text accepted: the longest printed form of a gait the other limits allow.
pub const MAX_GAIT_TEXT: usize = 250_000;
/// Most term products one gait's products and powers may take: what bounds the parser's work
/// (a flat sum, however long, takes none).
pub const MAX_GAIT_TERM_PRODUCTS: usize = 500_000;
/// Highest harmonic a gait may reach (its own terms or the products it writes).
pub const MAX_GAIT_HARMONIC: u32 = 1000;

/// The motion of one driven shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Gait {
    /// The shape's name.
    pub shape: String,
    /// g(t): the shape is s0 + ε g(t).
    pub waveform: PoissonSeries<Rational>,
    /// The K of every `triangle(K)` the gait was written with: truncated Fourier series of
    /// the triangle wave, whose truncation [`triangle_truncation`] quantifies.
    pub triangles: Vec<u32>,
    /// The K of every `square(K)`, whose truncation [`square_truncation`] quantifies.
    pub squares: Vec<u32>,
}

/// Why a gait cannot be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GaitError(pub String);

impl fmt::Display for GaitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for GaitError {}

impl Gait {
    /// s = s0 + ε sin t, the engine's default input.
    pub fn sine(shape: &str) -> Self {
        Self { shape: shape.to_string(), waveform: PoissonSeries::sin(1), triangles: Vec::new(), squares: Vec::new() }
    }

    /// Reads `NAME = SUM`; `shapes` are the model's (the name must be one of them).
    pub fn parse(text: &str, shapes: &[String]) -> Result<Self, GaitError> {
        if text.len() > MAX_GAIT_TEXT {
            return Err(GaitError(format!("the gait is longer than {MAX_GAIT_TEXT} characters")));
        }
        let (name, sum) = text.split_once('=').ok_or_else(|| {
            GaitError(format!(
                "expected SHAPE = TRIG POLYNOMIAL IN t, e.g. \"{} = sin(t) + 1/3*sin(3*t)\"",
                shapes.first().map_or("phi", String::as_str)
            ))
        })?;
        let name = name.trim();
        if !shapes.iter().any(|s| s == name) {
            return Err(GaitError(format!(
                "'{name}' is not a shape of this model (its shapes: {})",
                shapes.join(", ")
            )));
        }
        let mut p = Parser { text: sum, at: 0, depth: 0, products: 0, triangles: Vec::new(), squares: Vec::new() };
        let waveform = p.sum()?;
        p.skip_space();
        if p.at < sum.len() {
            return Err(p.error("unexpected text"));
        }
        if waveform.is_zero() {
            return Err(GaitError(format!("the gait of {name} is identically zero: nothing moves")));
        }
        // Every accepted gait prints back in this syntax, whose numbers have at most 40 digits.
        let long =
            |c: &Rational| c.numer().to_string().trim_start_matches('-').len() > 40 || c.denom().to_string().len() > 40;
        if waveform.terms().any(|(_, c)| long(c)) {
            return Err(GaitError(
                "a coefficient of the gait has more than 40 digits (from its products or powers): write it smaller"
                    .into(),
            ));
        }
        Ok(Self { shape: name.to_string(), waveform, triangles: p.triangles, squares: p.squares })
    }

    /// Whether this is ε sin t.
    pub fn is_sine(&self) -> bool {
        self.waveform == PoissonSeries::sin(1)
    }

    /// The constant part of g and its harmonics as (amplitude, multiple, phase) with
    /// a sin(nt) + b cos(nt) = R sin(nt + ψ), R = √(a² + b²), ψ = atan2(b, a), for a simulator.
    pub fn harmonics(&self) -> (f64, Vec<(f64, u32, f64)>) {
        let f = twistcar_algebra::rational_to_f64;
        let mut by_n: std::collections::BTreeMap<u32, (f64, f64)> = Default::default();
        let mut offset = 0.0;
        for (key, c) in self.waveform.terms() {
            if key.harmonic == 0 {
                offset += f(c);
            } else {
                let e = by_n.entry(key.harmonic).or_default();
                match key.trig {
                    twistcar_algebra::Trig::Sin => e.0 += f(c),
                    twistcar_algebra::Trig::Cos => e.1 += f(c),
                }
            }
        }
        (offset, by_n.into_iter().map(|(n, (a, b))| (a.hypot(b), n, b.atan2(a))).collect())
    }
}

impl fmt::Display for Gait {
    /// `phi = sin(t) + 1/3*sin(3*t)`: the `--gait` syntax, which [`Gait::parse`] reads back.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}", self.shape, waveform_text(&self.waveform))
    }
}

/// g(t) in the `--gait` syntax, terms by harmonic, sine before cosine.
pub fn waveform_text(g: &PoissonSeries<Rational>) -> String {
    let mut terms: Vec<(u32, u8, Rational)> = g
        .terms()
        .map(|(k, c)| (k.harmonic, if k.trig == twistcar_algebra::Trig::Sin { 0 } else { 1 }, c.clone()))
        .collect();
    terms.sort_by_key(|t| (t.0, t.1));
    let mut out = String::new();
    for (n, trig, c) in terms {
        let base = match (n, trig) {
            (0, _) => String::new(),
            (1, 0) => "sin(t)".into(),
            (1, _) => "cos(t)".into(),
            (n, 0) => format!("sin({n}*t)"),
            (n, _) => format!("cos({n}*t)"),
        };
        let negative = c < rational(0, 1);
        let a = if negative { -c.clone() } else { c.clone() };
        let body = match (base.is_empty(), a == rational(1, 1)) {
            (true, _) => a.to_string(),
            (false, true) => base,
            (false, false) => format!("{a}*{base}"),
        };
        match (out.is_empty(), negative) {
            (true, false) => out.push_str(&body),
            (true, true) => out.push_str(&format!("-{body}")),
            (false, false) => out.push_str(&format!(" + {body}")),
            (false, true) => out.push_str(&format!(" - {body}")),
        }
    }
    out
}

/// The triangle wave in phase with sin t, scaled so that its first harmonic is sin t, through
/// harmonic K: Σ_{k odd ≤ K} (−1)^((k−1)/2) sin(kt)/k² (the whole series is (π²/8) tri(t), tri
/// of unit peak, so its peak is π²/8 and a prescribed peak A is ε = 8A/π²).
pub fn triangle_series(k: u32) -> PoissonSeries<Rational> {
    let mut out = PoissonSeries::zero();
    for n in (1..=k).step_by(2) {
        let sign = if (n / 2) % 2 == 0 { 1 } else { -1 };
        out = out.add(&PoissonSeries::sin(n).map(|c| c * rational(sign, i64::from(n) * i64::from(n))));
    }
    out
}

/// What truncating the triangle wave at harmonic K leaves out, per unit ε: the largest
/// deviation Σ_{k odd > K} 1/k² (at the peaks) and the mean squared rate deviation
/// ½ Σ_{k odd > K} 1/k², both below their bounds 1/(2K) and 1/(4K); and the fraction of the
/// whole wave's ⟨ġ²⟩ = π²/16 that the truncation keeps.
pub fn triangle_truncation(k: u32) -> (f64, f64, f64) {
    let kept: f64 = (1..=k).step_by(2).map(|n| 1.0 / f64::from(n * n)).sum();
    let whole = std::f64::consts::PI.powi(2) / 8.0;
    (whole - kept, 0.5 * (whole - kept), kept / whole)
}

/// The square wave in phase with sin t, scaled so that its first harmonic is sin t, through
/// harmonic K: Σ_{k odd ≤ K} sin(kt)/k (the whole series is (π/4) sq(t), sq of unit height, so
/// a prescribed height A is ε = 4A/π).
pub fn square_series(k: u32) -> PoissonSeries<Rational> {
    let mut out = PoissonSeries::zero();
    for n in (1..=k).step_by(2) {
        out = out.add(&PoissonSeries::sin(n).map(|c| c * rational(1, i64::from(n))));
    }
    out
}

/// What truncating the square wave at harmonic K leaves out, per unit ε: the mean squared
/// deviation ½ Σ_{k odd > K} 1/k² (below 1/(4K)) and the fraction of the whole wave's
/// ⟨g²⟩ = π²/16 that the truncation keeps. There is no pointwise bound: next to each jump every
/// truncation overshoots by about 9% of the jump (Gibbs), so the series of a square-wave torque
/// hold in the mean (the motion integrates the torque), not at the jumps of τ itself.
pub fn square_truncation(k: u32) -> (f64, f64) {
    let kept: f64 = (1..=k).step_by(2).map(|n| 1.0 / f64::from(n * n)).sum();
    let whole = std::f64::consts::PI.powi(2) / 8.0;
    (0.5 * (whole - kept), kept / whole)
}

struct Parser<'a> {
    text: &'a str,
    at: usize,
    depth: usize,
    /// Term products taken so far (bounded by [`MAX_GAIT_TERM_PRODUCTS`]).
    products: usize,
    triangles: Vec<u32>,
    squares: Vec<u32>,
}

/// The bits a product's coefficient denominators may be bound to reach (twice the 40 digits a
/// gait's numbers may have; the result is held to 40 digits after).
const MAX_DENOMINATOR_BITS: u64 = 266;

/// Deepest parenthesis nesting (each level is a few stack frames).
const MAX_GAIT_NESTING: usize = 64;

impl Parser<'_> {
    fn error(&self, what: &str) -> GaitError {
        let rest: String = self.text[self.at..].chars().take(20).collect();
        GaitError(format!("{what} at character {} of the gait's right side (\"{rest}\")", self.at + 1))
    }

    fn skip_space(&mut self) {
        while self.text[self.at..].starts_with(char::is_whitespace) {
            self.at += self.text[self.at..].chars().next().map_or(1, char::len_utf8);
        }
    }

    fn eat(&mut self, s: &str) -> bool {
        self.skip_space();
        if self.text[self.at..].starts_with(s) {
            self.at += s.len();
            true
        } else {
            false
        }
    }

    fn sum(&mut self) -> Result<PoissonSeries<Rational>, GaitError> {
        let mut acc = if self.eat("-") { self.product()?.neg() } else { self.product()? };
        loop {
            // In place: a long flat sum (a printed gait) is read in linear time.
            let negate = if self.eat("+") {
                false
            } else if self.eat("-") {
                true
            } else {
                return Ok(acc);
            };
            for (key, c) in self.product()?.terms() {
                acc.add_term(*key, if negate { -c.clone() } else { c.clone() });
            }
        }
    }

    /// Counts `a.len() * b.len()` term products against the gait's budget, and refuses a product
    /// whose coefficients could outgrow the digit limit before it is formed: each coefficient of
    /// a·b is a sum of at most 2·min(|a|, |b|) products a_i b_j / 2, so its denominator has at
    /// most one bit more than that many times the bits of the largest denominators of a and b (sums of fractions
    /// with unlike denominators are what made `triangle(499)*triangle(499)` take 6 s).
    fn spend(&mut self, a: &PoissonSeries<Rational>, b: &PoissonSeries<Rational>) -> Result<(), GaitError> {
        // ⌊log₂⌋ of the largest denominator: 0 for integers, whose sums stay integers.
        let bits = |s: &PoissonSeries<Rational>| s.terms().map(|(_, c)| c.denom().bits() - 1).max().unwrap_or(0);
        let reach = 2 * (a.len().min(b.len()) as u64) * (bits(a) + bits(b)) + 1;
        if reach > MAX_DENOMINATOR_BITS {
            return Err(self.error(
                "a product's coefficients would have more than 40 digits (sums of fractions with unlike denominators): \
                 write it smaller",
            ));
        }
        self.products = self.products.saturating_add(a.len().saturating_mul(b.len()));
        if self.products > MAX_GAIT_TERM_PRODUCTS {
            return Err(self.error(&format!(
                "the gait's products and powers take more than {MAX_GAIT_TERM_PRODUCTS} term products"
            )));
        }
        Ok(())
    }

    fn product(&mut self) -> Result<PoissonSeries<Rational>, GaitError> {
        let mut acc = self.power()?;
        loop {
            if self.eat("*") {
                let f = self.power()?;
                if acc.max_harmonic() + f.max_harmonic() > MAX_GAIT_HARMONIC {
                    return Err(self.error(&format!("a product reaches a harmonic above {MAX_GAIT_HARMONIC}")));
                }
                self.spend(&acc, &f)?;
                acc = acc.mul(&f);
            } else if self.eat("/") {
                let d = self.number()?;
                if d == rational(0, 1) {
                    return Err(self.error("division by zero"));
                }
                acc = acc.map(|c| c / d.clone());
            } else {
                return Ok(acc);
            }
        }
    }

    fn power(&mut self) -> Result<PoissonSeries<Rational>, GaitError> {
        let base = self.factor()?;
        if !self.eat("^") {
            return Ok(base);
        }
        let e = self.integer()?;
        if e > 16 || u64::from(base.max_harmonic()) * e > u64::from(MAX_GAIT_HARMONIC) {
            return Err(self.error("the power is too large (at most 16, and harmonics up to 1000)"));
        }
        let mut out = PoissonSeries::one();
        for _ in 0..e {
            self.spend(&out, &base)?;
            out = out.mul(&base);
        }
        Ok(out)
    }

    fn factor(&mut self) -> Result<PoissonSeries<Rational>, GaitError> {
        self.skip_space();
        if self.eat("(") {
            self.depth += 1;
            if self.depth > MAX_GAIT_NESTING {
                return Err(self.error(&format!("parentheses nest deeper than {MAX_GAIT_NESTING}")));
            }
            let s = self.sum()?;
            self.depth -= 1;
            if !self.eat(")") {
                return Err(self.error("expected ')'"));
            }
            return Ok(s);
        }
        for wave in ["triangle", "square"] {
            if self.eat(wave) {
                if !self.eat("(") {
                    return Err(self.error(&format!("expected {wave}(K) with an odd whole number K")));
                }
                let k = self.integer()?;
                if !self.eat(")") {
                    return Err(self.error(&format!("expected ')' closing {wave}(")));
                }
                if k % 2 == 0 || k > u64::from(MAX_GAIT_HARMONIC) {
                    return Err(self.error(&format!("{wave}(K) needs an odd K <= {MAX_GAIT_HARMONIC}, not {k}")));
                }
                let k = k as u32;
                return Ok(if wave == "triangle" {
                    self.triangles.push(k);
                    triangle_series(k)
                } else {
                    self.squares.push(k);
                    square_series(k)
                });
            }
        }
        for (name, sine) in [("sin", true), ("cos", false)] {
            if self.eat(name) {
                if !self.eat("(") {
                    return Err(self.error(&format!("expected '(' after {name}")));
                }
                let n = if self.eat("t") {
                    1
                } else {
                    self.skip_space();
                    if !self.text[self.at..].starts_with(|c: char| c.is_ascii_digit()) {
                        return Err(self.error(&format!("expected {name}(t) or {name}(K*t) with an integer K")));
                    }
                    let n = self.integer()?;
                    if !(self.eat("*") && self.eat("t")) {
                        return Err(self.error(&format!("expected {name}(K*t) with an integer K")));
                    }
                    n
                };
                if !self.eat(")") {
                    return Err(self.error(&format!("expected ')' closing {name}(")));
                }
                if n > u64::from(MAX_GAIT_HARMONIC) {
                    return Err(self.error(&format!("harmonic {n} is above {MAX_GAIT_HARMONIC}")));
                }
                let n = n as u32;
                return Ok(match (sine, n) {
                    (true, 0) => PoissonSeries::zero(),
                    (true, n) => PoissonSeries::sin(n),
                    (false, n) => PoissonSeries::cos(n),
                });
            }
        }
        let c = self.number()?;
        Ok(PoissonSeries::constant(c))
    }

    fn digits(&mut self) -> &str {
        let start = self.at;
        while self.text[self.at..].starts_with(|c: char| c.is_ascii_digit()) {
            self.at += 1;
        }
        &self.text[start..self.at]
    }

    fn integer(&mut self) -> Result<u64, GaitError> {
        self.skip_space();
        let d = self.digits().to_string();
        if d.is_empty() {
            return Err(self.error("expected a whole number"));
        }
        d.parse::<u64>().map_err(|_| self.error("the number is too large"))
    }

    fn number(&mut self) -> Result<Rational, GaitError> {
        self.skip_space();
        let whole = self.digits().to_string();
        let frac = if self.text[self.at..].starts_with('.') {
            self.at += 1;
            self.digits().to_string()
        } else {
            String::new()
        };
        if whole.is_empty() && frac.is_empty() {
            return Err(self.error("expected a number, sin(K*t), cos(K*t) or '('"));
        }
        if whole.len() + frac.len() > 40 {
            return Err(self.error("a number has more than 40 digits"));
        }
        let text = format!("{whole}{frac}/1{}", "0".repeat(frac.len()));
        text.parse::<Rational>().map_err(|_| self.error("not a number"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shapes() -> Vec<String> {
        vec!["phi".into()]
    }

    #[test]
    fn gaits_read_as_written_and_print_back() {
        let g = Gait::parse("phi = sin(t) + 1/3*sin(3*t)", &shapes()).unwrap();
        assert_eq!(g.to_string(), "phi = sin(t) + 1/3*sin(3*t)");
        assert_eq!(Gait::parse(&g.to_string(), &shapes()).unwrap(), g);
        let g = Gait::parse("phi=cos(2*t)/2 - 0.25*sin(t)", &shapes()).unwrap();
        assert_eq!(g.to_string(), "phi = -1/4*sin(t) + 1/2*cos(2*t)");
        // sin³t = (3 sin t − sin 3t)/4.
        let g = Gait::parse("phi = sin(t)^3", &shapes()).unwrap();
        assert_eq!(g.to_string(), "phi = 3/4*sin(t) - 1/4*sin(3*t)");
        assert!(Gait::parse("phi = sin(t)", &shapes()).unwrap().is_sine());
        let g = Gait::parse("phi = triangle(5)", &shapes()).unwrap();
        assert_eq!(g.to_string(), "phi = sin(t) - 1/9*sin(3*t) + 1/25*sin(5*t)");
        let (peak, _, kept) = triangle_truncation(5);
        assert!((peak - (std::f64::consts::PI.powi(2) / 8.0 - 1.0 - 1.0 / 9.0 - 1.0 / 25.0)).abs() < 1e-15);
        assert!(peak < 1.0 / 10.0, "below the bound 1/(2K)");
        assert!((kept - (1.0 - peak / (std::f64::consts::PI.powi(2) / 8.0))).abs() < 1e-15);
        // The square wave's truncation, against the mean square of (π/4) sign(sin t) − g₅ by
        // quadrature (the midpoint rule over one period; the jumps sit on cell edges).
        let g = Gait::parse("phi = square(5)", &shapes()).unwrap();
        assert_eq!(g.to_string(), "phi = sin(t) + 1/3*sin(3*t) + 1/5*sin(5*t)");
        assert_eq!((g.squares.clone(), g.triangles.clone()), (vec![5], vec![]));
        let cells = 200_000;
        let mean_square = (0..cells)
            .map(|i| {
                let t = (i as f64 + 0.5) * std::f64::consts::TAU / cells as f64;
                let d = std::f64::consts::FRAC_PI_4 * t.sin().signum()
                    - (t.sin() + (3.0 * t).sin() / 3.0 + (5.0 * t).sin() / 5.0);
                d * d
            })
            .sum::<f64>()
            / cells as f64;
        let (reported, kept) = square_truncation(5);
        assert!((reported - mean_square).abs() < 1e-6, "{reported} vs {mean_square}");
        assert!(reported < 1.0 / 20.0, "below the bound 1/(4K)");
        assert!((kept - (1.0 - reported / (std::f64::consts::PI.powi(2) / 16.0))).abs() < 1e-12);
        let (offset, h) = Gait::parse("phi = 1/2 + sin(t) + cos(t)", &shapes()).unwrap().harmonics();
        assert_eq!(offset, 0.5);
        assert_eq!(h.len(), 1);
        assert!((h[0].0 - 2f64.sqrt()).abs() < 1e-15 && (h[0].2 - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    }

    #[test]
    fn the_longest_printed_gaits_read_back() {
        // triangle(999) prints as 500 terms (about 20,000 characters, more than the old limit
        // of 2000 on what is read: found by the gait corpus), a flat sum read in linear time.
        for (text, longer_than) in
            [("phi = triangle(999)", 2000), ("phi = (sin(t)+sin(2*t)+sin(3*t)+sin(4*t))^16", 1000)]
        {
            let g = Gait::parse(text, &shapes()).unwrap();
            let printed = g.to_string();
            assert!(printed.len() > longer_than, "{text}: {} characters", printed.len());
            let start = std::time::Instant::now();
            assert_eq!(Gait::parse(&printed, &shapes()).unwrap().waveform, g.waveform, "{text}");
            assert!(start.elapsed().as_secs_f64() < 2.0, "{text}: {:?}", start.elapsed());
        }
    }

    #[test]
    fn bad_gaits_say_where_and_why() {
        for (text, why) in [
            ("sin(t)", "expected SHAPE ="),
            ("psi = sin(t)", "not a shape"),
            ("phi = sin(x)", "sin(K*t) with an integer K"),
            ("phi = sin(t", "closing sin("),
            ("phi = sin(t) +", "expected a number"),
            ("phi = sin(t) / 0", "division by zero"),
            ("phi = sin(1001*t)", "above 1000"),
            ("phi = sin(600*t)*sin(600*t)", "above 1000"),
            ("phi = sin(t)^17", "too large"),
            ("phi = (99999999999999999999*sin(t))^3", "more than 40 digits"),
            ("phi = triangle(4)", "odd K"),
            ("phi = square(2)", "square(K) needs an odd K"),
            ("phi = square(t)", "whole number"),
            ("phi = triangle(t)", "whole number"),
            ("phi = sin(t) - sin(t)", "identically zero"),
            ("phi = sin(t) sin(t)", "unexpected text"),
            ("phi = sin(99999999999999999999999*t)", "too large"),
        ] {
            let e = Gait::parse(text, &shapes()).unwrap_err().0;
            assert!(e.contains(why), "{text}: {e}");
        }
        assert!(Gait::parse(&"sin(t)+".repeat(40_000), &shapes()).unwrap_err().0.contains("longer than"));
        // Products are what costs: ten products of two 250-term sums are refused after eight,
        // and a product of two triangle waves before it is formed (it took 6 s to be refused).
        let wave = format!("({})", (1..=250).map(|k| format!("sin({k}*t)")).collect::<Vec<_>>().join("+"));
        let products = format!("phi = {}", vec![format!("{wave}*{wave}"); 10].join(" + "));
        let start = std::time::Instant::now();
        let e = Gait::parse(&products, &shapes()).unwrap_err().0;
        assert!(e.contains("term products"), "{e}");
        let triangles = Gait::parse("phi = triangle(499)*triangle(499)", &shapes()).unwrap_err().0;
        assert!(triangles.contains("unlike denominators"), "{triangles}");
        assert!(start.elapsed().as_secs_f64() < 10.0, "{:?}", start.elapsed());
        // A wave times one harmonic stays (each coefficient has at most two contributions).
        assert!(Gait::parse("phi = triangle(999)*sin(t)", &shapes()).is_ok());
        let deep = format!("phi = {}sin(t){}", "(".repeat(900), ")".repeat(900));
        assert!(Gait::parse(&deep, &shapes()).unwrap_err().0.contains("nest deeper"));
        // Whatever the bytes, an error and never a panic.
        for text in ["phi = é", "phi = sin(é)", "phi = 1.", "phi = .", "phi = sin( 2 * t )", "phi = ((sin(t))"] {
            let _ = Gait::parse(text, &shapes());
        }
    }
}
