//! The language-neutral form of a generated module: coefficient functions as numerator
//! polynomials over shared denominator factors, and quantities as term lists.

use std::collections::BTreeSet;
use twistcar_algebra::{
    basis_rate_name, display_factors, polynomial_text, rational_to_f64, EpsSeries, PoissonSeries, Polynomial, Rate,
    Rational, RationalFunction, Trig,
};

/// A denominator factor shared by coefficients (computed once, checked for zero).
#[derive(Clone, Debug, PartialEq)]
pub struct Factor {
    /// The factor, primitive with a positive leading term.
    pub poly: Polynomial,
    /// The factor in the algebra's syntax, as the domain error names it.
    pub text: String,
}

/// One coefficient function c(α, β, v0) = numerator / Π factor^e.
#[derive(Clone, Debug, PartialEq)]
pub struct Coefficient {
    /// `{quantity}_eps{k}_t{j}_{cos|sin}{n}`.
    pub name: String,
    /// The exact coefficient.
    pub value: RationalFunction,
    /// The numerator's cofactor (what is left after its factors), with both rational units folded in.
    pub numerator: Polynomial,
    /// Numerator factors: (index into [`Module::factors`], exponent). Kept as factors rather
    /// than expanded, so that small values such as 1 − α near α = 1 lose no precision.
    pub num_factors: Vec<(usize, u32)>,
    /// Denominator factors: (index into [`Module::factors`], exponent), by index.
    pub factors: Vec<(usize, u32)>,
}

/// What an evaluation of some coefficients must compute first.
#[derive(Clone, Debug, Default)]
pub struct Needs {
    /// Parameter powers x^k, k ≥ 2.
    pub var_powers: BTreeSet<(String, u32)>,
    /// Factor values f_i.
    pub factors: BTreeSet<usize>,
    /// Factors that are denominators (checked for zero, inverted).
    pub inverted: BTreeSet<usize>,
    /// f_i^e, e ≥ 2.
    pub powers: BTreeSet<(usize, u32)>,
    /// f_i^(−e), e ≥ 2.
    pub inverse_powers: BTreeSet<(usize, u32)>,
}

impl Needs {
    /// The needs of evaluating `coefficients` of `m`.
    pub fn of<'a>(m: &Module, coefficients: impl IntoIterator<Item = &'a Coefficient>) -> Self {
        let mut n = Needs::default();
        for c in coefficients {
            horner_powers(&c.numerator, &m.parameters, &mut n.var_powers);
            for (i, e) in &c.num_factors {
                n.factors.insert(*i);
                if *e > 1 {
                    n.powers.insert((*i, *e));
                }
            }
            for (i, e) in &c.factors {
                n.factors.insert(*i);
                n.inverted.insert(*i);
                if *e > 1 {
                    n.inverse_powers.insert((*i, *e));
                }
            }
        }
        n
    }
}

/// The parameter powers a factor's own evaluation function needs.
pub fn factor_powers(p: &Polynomial, vars: &[String]) -> BTreeSet<(String, u32)> {
    let mut out = BTreeSet::new();
    if !compensated(p) {
        horner_powers(p, vars, &mut out);
    }
    out
}

/// Name of f_i^e (e ≥ 1).
pub fn power_name(i: usize, e: u32) -> String {
    if e == 1 {
        format!("f{i}")
    } else {
        format!("f{i}_{e}")
    }
}

/// Name of f_i^(−e) (e ≥ 1).
pub fn inverse_name(i: usize, e: u32) -> String {
    if e == 1 {
        format!("inv_f{i}")
    } else {
        format!("inv_f{i}_{e}")
    }
}

/// cofactor · Π f_i^e · Π f_j^(−e) as an expression (the cofactor in Horner form).
pub fn value_expr(c: &Coefficient, m: &Module, style: &Style) -> String {
    let num = horner(&c.numerator, &m.parameters, style);
    let mut parts: Vec<String> = Vec::new();
    let mut negate = false;
    match num.as_str() {
        "1.0" => {}
        "-1.0" => negate = true,
        _ => parts.push(paren(&num)),
    }
    parts.extend(c.num_factors.iter().map(|(i, e)| power_name(*i, *e)));
    parts.extend(c.factors.iter().map(|(i, e)| inverse_name(*i, *e)));
    if parts.is_empty() {
        parts.push("1.0".into());
    }
    let body = parts.join(" * ");
    if negate {
        format!("-{body}")
    } else {
        body
    }
}

/// The oscillating factor cos(k ω t) or sin(k ω t) of a term in real forms (series whose
/// transient rates are complex, σ ± iω); k = 0 is none.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Oscillation {
    /// k, the multiple of ω (0: no factor).
    pub multiple: u32,
    /// cos or sin.
    pub trig: Trig,
}

impl Oscillation {
    /// No oscillating factor.
    pub const NONE: Oscillation = Oscillation { multiple: 0, trig: Trig::Cos };

    /// Whether there is a factor.
    pub fn is_some(&self) -> bool {
        self.multiple > 0
    }

    /// `_cos2omega`: its part of a coefficient's name (empty for none).
    fn suffix(&self) -> String {
        match self.multiple {
            0 => String::new(),
            1 => format!("_{}omega", self.trig.name()),
            k => format!("_{}{k}omega", self.trig.name()),
        }
    }
}

/// A factor e^{(a₁ μ1 + …) t} · osc(k ω t) that terms share: the evaluator computes it once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Exponential {
    /// The rate's multiples of the basis rates.
    pub rate: Rate,
    /// The oscillating factor, where the series are in real forms.
    pub oscillation: Oscillation,
}

impl Exponential {
    /// The factor's expression in an evaluator: `exp` and `cos`/`sin` applied as `call` writes
    /// them (`call("exp", "x")`), μ_i being coefficient values `c[mu[i]]`, ω `c[omega]`.
    pub fn expr(&self, mu: &[usize], omega: Option<usize>, call: &dyn Fn(&str, &str) -> String) -> String {
        let mut parts = Vec::new();
        if !self.rate.is_zero() {
            parts.push(call("exp", &format!("({}) * t", rate_expr(self.rate, mu))));
        }
        if let (true, Some(w)) = (self.oscillation.is_some(), omega) {
            let k = self.oscillation.multiple;
            let arg = if k == 1 { format!("c[{w}] * t") } else { format!("{k}.0 * c[{w}] * t") };
            parts.push(call(self.oscillation.trig.name(), &arg));
        }
        parts.join(" * ")
    }
}

/// One term coefficient · t^j · e^{(a μ1 + b μ2) t} · trig(n t) of the ε^k part of a quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Term {
    /// k of ε^k.
    pub eps: usize,
    /// j of t^j.
    pub t_power: u32,
    /// n of trig(n t).
    pub harmonic: u32,
    /// cos or sin.
    pub trig: Trig,
    /// The multiples of the basis rates in the exponential factor; zero when there is none.
    pub rate: Rate,
    /// The oscillating factor of a term in real forms ([`Oscillation::NONE`] elsewhere).
    pub oscillation: Oscillation,
    /// Index into [`Module::coefficients`].
    pub coefficient: usize,
}

impl Term {
    /// The product coefficient · t^j · trig(n t) · exponential in the evaluators' common
    /// syntax (`c`, `tp`, `cn`, `sn` arrays; `x{i}` the quantity's i-th exponential factor).
    pub fn product(&self, exponentials: &[Exponential]) -> String {
        let mut f = vec![format!("c[{}]", self.coefficient)];
        if self.t_power > 0 {
            f.push(format!("tp[{}]", self.t_power));
        }
        if self.harmonic > 0 {
            f.push(format!("{}[{}]", if self.trig == Trig::Cos { "cn" } else { "sn" }, self.harmonic));
        }
        if let Some(i) = exponentials.iter().position(|x| *x == self.exponential()) {
            f.push(format!("x{i}"));
        }
        f.join(" * ")
    }

    /// Its exponential (and oscillating) factor.
    pub fn exponential(&self) -> Exponential {
        Exponential { rate: self.rate, oscillation: self.oscillation }
    }
}

/// `_exp_mu1`, `_exp_2mu1_mu2`, `_exp_neg1mu2`: the name suffix of a term with an exponential
/// factor, `name(i)` naming basis rate i.
fn rate_suffix(rate: Rate, name: &dyn Fn(usize) -> String) -> String {
    if rate.is_zero() {
        return String::new();
    }
    let parts: Vec<String> = rate
        .multiples()
        .iter()
        .enumerate()
        .filter_map(|(i, &a)| {
            let mu = name(i);
            match a {
                0 => None,
                1 => Some(mu),
                a if a < 0 => Some(format!("neg{}{mu}", -a)),
                a => Some(format!("{a}{mu}")),
            }
        })
        .collect();
    format!("_exp_{}", parts.join("_"))
}

/// A quantity's series.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// Its name in the evaluators (`vx`, `theta`, a shape's name).
    pub name: String,
    /// What the quantity is, for doc comments.
    pub description: String,
    /// The series in LaTeX, for doc comments.
    pub latex: String,
    /// Its terms, by order of ε.
    pub terms: Vec<Term>,
}

impl Quantity {
    /// The highest harmonic n of its terms.
    pub fn max_harmonic(&self) -> u32 {
        self.terms.iter().map(|t| t.harmonic).max().unwrap_or(0)
    }
    /// The highest power j of t of its terms.
    pub fn max_t_power(&self) -> u32 {
        self.terms.iter().map(|t| t.t_power).max().unwrap_or(0)
    }
    /// The highest order of ε of its terms.
    pub fn max_eps(&self) -> usize {
        self.terms.iter().map(|t| t.eps).max().unwrap_or(0)
    }
    /// The ε^k parts the evaluator's range check weighs, k = 0..=order: each part's variable
    /// (`e{k}`) or `None` where the quantity has no ε^k term. `None` as a whole where there is
    /// no check: an order below 2 (no estimate), or no term at the module's order (the last
    /// order's term is 0 there, so the series is never out of range by it).
    pub fn range_parts(&self, order: usize) -> Option<Vec<Option<String>>> {
        let present: BTreeSet<usize> = self.terms.iter().map(|t| t.eps).collect();
        if order < 2 || !present.contains(&order) {
            return None;
        }
        Some((0..=order).map(|k| present.contains(&k).then(|| format!("e{k}"))).collect())
    }
    /// The distinct exponential (and oscillating) factors, in first-use order: the evaluator
    /// computes e^{(a₁ μ1 + a₂ μ2 + …) t} · osc(k ω t) once for each.
    pub fn exponentials(&self) -> Vec<Exponential> {
        let mut out: Vec<Exponential> = Vec::new();
        for t in &self.terms {
            let x = t.exponential();
            if (!t.rate.is_zero() || t.oscillation.is_some()) && !out.contains(&x) {
                out.push(x);
            }
        }
        out
    }
}

/// (a₁ μ1 + a₂ μ2 + …) in the evaluators' common syntax, μ_i being coefficient values `c[..]`
/// (`mu[i]` the index of μ_{i+1}).
pub fn rate_expr(rate: Rate, mu: &[usize]) -> String {
    let mut parts = Vec::new();
    for (a, &i) in rate.multiples().iter().zip(mu) {
        match a {
            0 => {}
            1 => parts.push(format!("c[{i}]")),
            -1 => parts.push(format!("-c[{i}]")),
            a => parts.push(format!("{a}.0 * c[{i}]")),
        }
    }
    parts.join(" + ").replace("+ -", "- ")
}

/// Everything an emitter needs for one module.
#[derive(Clone, Debug, PartialEq)]
pub struct Module {
    /// File stem and module name, e.g. `angle_tc`.
    pub name: String,
    /// One line saying what the series are.
    pub title: String,
    /// The command that regenerates the file.
    pub command: String,
    /// The order N: every series is exact through ε^N.
    pub order: usize,
    /// The nominal steering angle φ0 (0 or π).
    pub phi0: Option<f64>,
    /// Parameter names in argument order.
    pub parameters: Vec<String>,
    /// The shared numerator and denominator factors.
    pub factors: Vec<Factor>,
    /// Every coefficient function (and μ1, μ2, … where there are transients).
    pub coefficients: Vec<Coefficient>,
    /// The series the evaluators sum.
    pub quantities: Vec<Quantity>,
    /// Where the series carry e^{(a₁ μ1 + a₂ μ2 + …) t}: the coefficients `mu1`, `mu2`, … (the
    /// eigenvalues), by basis slot (in real forms σ in the pair's first slot; its second slot,
    /// never multiplied, names σ's coefficient too).
    pub rate_coefficients: Option<Vec<usize>>,
    /// Where the series are in real forms: the coefficient ω, and the pair's slots.
    pub oscillating: Option<(usize, Oscillating)>,
    /// Constants among [`Module::parameters`] that are not arguments: each entry point defines
    /// them first ([`ModuleSpec::derived`]).
    pub derived: Vec<(String, f64, String)>,
}

impl Module {
    /// The entry points' arguments: [`Module::parameters`] without the derived constants.
    pub fn arguments(&self) -> Vec<&str> {
        self.parameters.iter().map(String::as_str).filter(|p| !self.derived.iter().any(|(d, _, _)| d == p)).collect()
    }
}

/// Why a series cannot be emitted.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CodegenError(pub String);

impl std::fmt::Display for CodegenError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CodegenError {}

/// What a module is built from: (name, description, series) per quantity.
pub struct ModuleSpec<'a> {
    /// File stem and module name.
    pub name: String,
    /// One line saying what the series are.
    pub title: String,
    /// The command that regenerates the file.
    pub command: String,
    /// The order N.
    pub order: usize,
    /// The operating angle of the driven shape (rad); `None` where it is symbolic (the
    /// coefficients then take T0 = tan(φ0/2) as an argument).
    pub phi0: Option<f64>,
    /// The coefficients' arguments, in order (every variable of a coefficient must be one).
    pub parameters: Vec<String>,
    /// (name, description, series) of each quantity, in output order.
    pub quantities: Vec<(&'a str, &'a str, SpecSeries<'a>)>,
    /// The rates μ1, μ2, … of the exponential factors, where the series have any.
    pub rates: Option<Vec<RationalFunction>>,
    /// Variables of the coefficients that are not arguments but constants the module computes
    /// once in each entry point: (name, value, what it is), as √D of series in Q(√D).
    pub derived: Vec<(String, f64, String)>,
    /// Where the series are in real forms (complex rates σ ± iω): the pair's slots. `rates` are
    /// then the collapsed ones (σ in the first slot), and ω a derived constant named `omega`.
    pub oscillating: Option<Oscillating>,
}

/// A quantity's series as a module is given it.
#[derive(Clone, Copy, Debug)]
pub enum SpecSeries<'a> {
    /// Poisson series with exponential factors of the basis rates.
    Poisson(&'a EpsSeries<PoissonSeries<RationalFunction>>),
    /// Real forms of series whose transient rates are complex.
    Real(&'a twistcar_perturb::RealSeries),
}

/// The conjugate pair of a module in real forms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Oscillating {
    /// The slot of σ (the pair's first basis rate).
    pub sigma: usize,
    /// The pair's second slot (its multiples are 0 in real forms).
    pub unused: usize,
}

/// Basis rate i's name (LaTeX where `latex`): σ for the collapsed slot of series in real forms.
pub fn rate_name(oscillating: Option<Oscillating>, i: usize, latex: bool) -> String {
    match (oscillating, latex) {
        (Some(o), false) if i == o.sigma => "sigma".into(),
        (Some(o), true) if i == o.sigma => "\\sigma".into(),
        (_, false) => basis_rate_name(i),
        (_, true) => twistcar_algebra::basis_rate_latex(i),
    }
}

/// The name of ω's derived constant and coefficient in modules of real forms.
pub const OMEGA: &str = "omega";

/// Each term of a quantity's series: (ε power, key, oscillation, coefficient).
fn spec_terms(series: SpecSeries<'_>) -> Vec<(usize, twistcar_algebra::PoissonKey, Oscillation, RationalFunction)> {
    match series {
        SpecSeries::Poisson(s) => s
            .coefficients()
            .iter()
            .enumerate()
            .flat_map(|(k, ts)| ts.terms().map(move |(key, c)| (k, *key, Oscillation::NONE, c.clone())))
            .collect(),
        SpecSeries::Real(s) => s
            .orders
            .iter()
            .enumerate()
            .flat_map(|(k, terms)| {
                terms.iter().map(move |t| {
                    let mut c = RationalFunction::constant(t.coeff.clone());
                    if t.times_omega {
                        c = twistcar_algebra::Ring::mul(&c, &RationalFunction::var(OMEGA));
                    }
                    (k, t.key, Oscillation { multiple: t.oscillation, trig: t.oscillation_trig }, c)
                })
            })
            .collect(),
    }
}

/// The coefficient `name` = c, its numerator and denominator split into shared factors.
fn split_coefficient(name: String, c: &RationalFunction, factors: &mut Vec<Factor>) -> Coefficient {
    let mut register = |parts: Vec<(Polynomial, u32)>| -> Vec<(usize, u32)> {
        let mut fs = Vec::new();
        for (p, e) in parts {
            let i = match factors.iter().position(|f| f.poly == p) {
                Some(i) => i,
                None => {
                    factors.push(Factor { text: polynomial_text(&p), poly: p });
                    factors.len() - 1
                }
            };
            fs.push((i, e));
        }
        fs.sort();
        fs
    };
    let (unit, parts) = display_factors(c.denom());
    let fs = register(parts);
    // The numerator's factors join the shared list too; the cofactor is the rational unit.
    let (nunit, nparts) = display_factors(c.numer());
    let num_fs = register(nparts);
    Coefficient {
        name,
        value: c.clone(),
        numerator: Polynomial::constant(nunit / unit),
        num_factors: num_fs,
        factors: fs,
    }
}

impl Module {
    /// Builds the module: one coefficient per nonzero term, denominators split into shared factors.
    pub fn new(spec: ModuleSpec) -> Result<Self, CodegenError> {
        let parameters = spec.parameters;
        for name in parameters.iter().map(String::as_str).chain(spec.quantities.iter().map(|q| q.0)) {
            crate::identifiers::check(name, &parameters)?;
        }
        let mut factors: Vec<Factor> = Vec::new();
        let mut coefficients = Vec::new();
        let mut quantities = Vec::new();
        let slot_name = |i: usize| rate_name(spec.oscillating, i, false);
        for (qname, description, series) in spec.quantities {
            let mut terms = Vec::new();
            for (k, key, oscillation, c) in spec_terms(series) {
                if key.has_rate() && spec.rates.is_none() {
                    return Err(CodegenError(format!(
                        "{qname} has transient terms exp(mu t) but the module was given no rates mu1, mu2, ..."
                    )));
                }
                for v in c.variables() {
                    if v == twistcar_perturb::SQRT_D && !parameters.contains(&v) {
                        return Err(CodegenError(format!(
                            "{qname}: the series hold {v} = sqrt(D) (the transient rates are irrational at this \
                             point): generated modules do not evaluate it yet; `expand` gives these series \
                             exactly, `verify` checks them, and a point with rational rates generates"
                        )));
                    }
                    if !parameters.contains(&v) {
                        return Err(CodegenError(format!("{qname}: unexpected variable {v} in a coefficient")));
                    }
                }
                let name = format!(
                    "{qname}_eps{k}_t{}_{}{}{}{}",
                    key.t_power,
                    key.trig.name(),
                    key.harmonic,
                    rate_suffix(key.rate, &slot_name),
                    oscillation.suffix()
                );
                terms.push(Term {
                    eps: k,
                    t_power: key.t_power,
                    harmonic: key.harmonic,
                    trig: key.trig,
                    rate: key.rate,
                    oscillation,
                    coefficient: coefficients.len(),
                });
                coefficients.push(split_coefficient(name, &c, &mut factors));
            }
            let latex = match series {
                SpecSeries::Poisson(s) => {
                    twistcar_perturb::series_latex(qname, s, &|c| twistcar_algebra::rational_function_latex(c))
                }
                SpecSeries::Real(s) => {
                    let rational = |q: &Rational| {
                        twistcar_algebra::rational_function_latex(&RationalFunction::constant(q.clone()))
                    };
                    let latex_rate = |i: usize| rate_name(spec.oscillating, i, true);
                    twistcar_perturb::real_series_latex_named(qname, s, &latex_rate, &rational)
                }
            };
            quantities.push(Quantity { name: qname.to_string(), description: description.to_string(), latex, terms });
        }
        let any_rate = quantities.iter().any(|q: &Quantity| !q.exponentials().is_empty());
        let rate_coefficients = match (&spec.rates, any_rate) {
            (Some(mu), true) => {
                let mut slots = Vec::new();
                for (k, m) in mu.iter().enumerate() {
                    match spec.oscillating {
                        // The pair's second slot is never multiplied: it names σ's coefficient.
                        Some(o) if k == o.unused => slots.push(slots.get(o.sigma).copied().unwrap_or(0)),
                        _ => {
                            slots.push(coefficients.len());
                            coefficients.push(split_coefficient(slot_name(k), m, &mut factors));
                        }
                    }
                }
                Some(slots)
            }
            _ => None,
        };
        let oscillating = match spec.oscillating {
            Some(o) => {
                coefficients.push(split_coefficient(OMEGA.into(), &RationalFunction::var(OMEGA), &mut factors));
                Some((coefficients.len() - 1, o))
            }
            None => None,
        };
        Ok(Self {
            name: spec.name,
            title: comment_safe(&spec.title),
            command: comment_safe(&spec.command),
            order: spec.order,
            phi0: spec.phi0,
            parameters,
            factors,
            coefficients,
            quantities,
            rate_coefficients,
            oscillating,
            derived: spec.derived,
        })
    }
}

/// Text that can stand inside a comment or docstring of every target language: a model's
/// description or a file path is user text, and a newline, `*/` or `"""` in it would end the
/// comment early (a backslash, an escape in a Python docstring).
fn comment_safe(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                ' '
            } else if c == '\\' {
                '/'
            } else {
                c
            }
        })
        .collect::<String>()
        .replace("*/", "* /")
        .replace("\"\"\"", "'''")
}

/// The argument standing for tan(φ0/2) in a module about a symbolic operating angle.
pub const SYMBOLIC_ARGUMENT: &str = twistcar_perturb::HALF_ANGLE_TANGENT;

/// The operating angle φ0 as a literal: `0.0`, the language's π (`pi`), or the shortest decimal
/// that reads back as the same double (an angle such as atan2(4, 3)). A symbolic angle has none.
pub fn phi0_literal(phi0: f64, pi: &str) -> String {
    if phi0 == 0.0 {
        "0.0".into()
    } else if phi0 == std::f64::consts::PI {
        pi.into()
    } else {
        format!("{phi0:?}")
    }
}

/// Full-precision f64 text of a rational (shortest representation that round-trips).
pub fn float_literal(q: &Rational) -> String {
    let x = rational_to_f64(q);
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// How an emitter writes products and powers of parameters.
pub struct Style {
    /// Name of x^k for k ≥ 2 (precomputed).
    pub power: fn(&str, u32) -> String,
    /// A double-double constant from an f64 literal.
    pub dd_constant: fn(&str) -> String,
    /// One compensated Horner step acc · x + a on double-double values.
    pub dd_step: fn(&str, &str, &str) -> String,
    /// The step acc · x for a zero coefficient: dd_step with a = 0, bit for bit, without the sum.
    pub dd_mul: fn(&str, &str) -> String,
    /// The f64 value of a double-double.
    pub dd_value: fn(&str) -> String,
}

/// Factors with more terms than this are evaluated by compensated Horner.
const COMPENSATE_ABOVE: usize = 2;

/// Whether a factor is evaluated by [`horner_compensated`] (else by [`horner`]).
pub fn compensated(p: &Polynomial) -> bool {
    p.len() > COMPENSATE_ABOVE
}

/// A factor's value: plain Horner for short ones, compensated Horner for the others, whose
/// values come out of cancellations that plain Horner would get wrong by the condition number.
pub fn factor_expr(p: &Polynomial, vars: &[String], style: &Style) -> String {
    if compensated(p) {
        horner_compensated(p, vars, style)
    } else {
        horner(p, vars, style)
    }
}

/// Compensated dense multivariate Horner (Graillat, Langlois and Louvet 2005, with Dekker's
/// error-free product): as accurate as Horner in twice the working precision, then rounded.
/// The factors' coefficients are integers, exact in f64 below 2⁵³.
pub fn horner_compensated(p: &Polynomial, vars: &[String], style: &Style) -> String {
    (style.dd_value)(&dd_rec(p, vars, style))
}

fn dd_rec(p: &Polynomial, vars: &[String], style: &Style) -> String {
    if p.is_zero() {
        return (style.dd_constant)("0.0");
    }
    let Some((x, rest)) = vars.split_first() else {
        return (style.dd_constant)(&float_literal(&p.as_constant().expect("constant after all variables")));
    };
    if p.degree_in(x) == 0 {
        return dd_rec(p, rest, style);
    }
    let cs = p.coefficients_in(x);
    let mut acc = dd_rec(cs.last().expect("nonzero"), rest, style);
    for c in cs.iter().rev().skip(1) {
        acc = if c.is_zero() { (style.dd_mul)(&acc, x) } else { (style.dd_step)(&acc, x, &dd_rec(c, rest, style)) };
    }
    acc
}

/// Multivariate Horner form of `p` in `vars` (in that nesting order) as an expression string.
pub fn horner(p: &Polynomial, vars: &[String], style: &Style) -> String {
    if p.is_zero() {
        return "0.0".into();
    }
    let Some((x, rest)) = vars.split_first() else {
        return float_literal(&p.as_constant().expect("constant after all variables"));
    };
    if p.degree_in(x) == 0 {
        return horner(p, rest, style);
    }
    let cs = p.coefficients_in(x);
    let pow = |k: u32| if k == 1 { x.clone() } else { (style.power)(x, k) };
    let nonzero: Vec<usize> = (0..cs.len()).filter(|&k| !cs[k].is_zero()).collect();
    // From the top: acc = c_top; then acc = c_e + x^(prev − e) · acc.
    let top = *nonzero.last().expect("nonzero");
    let mut acc = horner(&cs[top], rest, style);
    let mut prev = top;
    for &e in nonzero.iter().rev().skip(1) {
        let c = horner(&cs[e], rest, style);
        acc = add(&c, &mul(&pow((prev - e) as u32), &acc));
        prev = e;
    }
    if prev > 0 {
        acc = mul(&pow(prev as u32), &acc);
    }
    acc
}

/// a · b with the unit literals folded (b may be a sum).
fn mul(a: &str, b: &str) -> String {
    match b {
        "1.0" => a.to_string(),
        "-1.0" => format!("-{a}"),
        _ => match b.strip_prefix('-') {
            Some(rest) if !has_top_level_sum(rest) => format!("-{a} * {rest}"),
            _ => format!("{a} * {}", paren(b)),
        },
    }
}

/// a + b, written a - b′ when b is a negated product.
fn add(a: &str, b: &str) -> String {
    let a = if has_top_level_sum(a) { format!("({a})") } else { a.to_string() };
    match b.strip_prefix('-') {
        Some(rest) if !has_top_level_sum(rest) => format!("{a} - {rest}"),
        _ => format!("{a} + {b}"),
    }
}

/// Whether `e` has a + or − outside parentheses (not counting a leading sign or an exponent's).
pub(crate) fn has_top_level_sum(e: &str) -> bool {
    let bytes = e.as_bytes();
    let mut depth = 0i32;
    for (i, &ch) in bytes.iter().enumerate() {
        match ch {
            b'(' => depth += 1,
            b')' => depth -= 1,
            b'+' | b'-' if depth == 0 && i > 0 && !matches!(bytes[i - 1], b'e' | b'E') => return true,
            _ => {}
        }
    }
    false
}

/// The powers x^k, k ≥ 2, that [`horner`] uses for `p`.
pub fn horner_powers(p: &Polynomial, vars: &[String], out: &mut BTreeSet<(String, u32)>) {
    let Some((x, rest)) = vars.split_first() else { return };
    if p.is_zero() {
        return;
    }
    if p.degree_in(x) == 0 {
        return horner_powers(p, rest, out);
    }
    let cs = p.coefficients_in(x);
    let nonzero: Vec<usize> = (0..cs.len()).filter(|&k| !cs[k].is_zero()).collect();
    let mut prev = *nonzero.last().expect("nonzero");
    horner_powers(&cs[prev], rest, out);
    for &e in nonzero.iter().rev().skip(1) {
        horner_powers(&cs[e], rest, out);
        if prev - e >= 2 {
            out.insert((x.clone(), (prev - e) as u32));
        }
        prev = e;
    }
    if prev >= 2 {
        out.insert((x.clone(), prev as u32));
    }
}

/// Parenthesizes a sum or a negated term so it can be a factor.
pub(crate) fn paren(e: &str) -> String {
    if has_top_level_sum(e) || e.starts_with('-') {
        format!("({e})")
    } else {
        e.to_string()
    }
}
