//! Flat term lists (the JSON contract): one term per (ε power, t power, harmonic, trig).

use twistcar_algebra::{EpsSeries, PoissonSeries, Rate, Ring};

/// One term ε^eps · t^t · trig(harmonic · t) · e^{(rate₀ μ₁ + rate₁ μ₂) t} · coeff.
#[derive(Clone, Debug, PartialEq)]
pub struct Term<C> {
    /// Power of ε.
    pub eps: usize,
    /// Power of t.
    pub t: u32,
    /// Harmonic n of cos(n t) or sin(n t).
    pub harmonic: u32,
    /// "cos" or "sin".
    pub trig: &'static str,
    /// Multiples of the basis rates (0, 0 without exponential factor).
    pub rate: Rate,
    /// The coefficient.
    pub coeff: C,
}

/// The nonzero terms of a series, ordered by ε power then the Poisson key.
pub fn series_terms<C: Ring>(s: &EpsSeries<PoissonSeries<C>>) -> Vec<Term<C>> {
    let mut out = Vec::new();
    for (k, ts) in s.coefficients().iter().enumerate() {
        for (key, c) in ts.terms() {
            out.push(Term {
                eps: k,
                t: key.t_power,
                harmonic: key.harmonic,
                trig: key.trig.name(),
                rate: key.rate,
                coeff: c.clone(),
            });
        }
    }
    out
}

/// One line `name[k] = …` per nonzero ε^k coefficient (`name = 0` if there is none).
pub fn series_text<C: Ring + std::fmt::Display>(name: &str, s: &EpsSeries<PoissonSeries<C>>) -> String {
    let mut out = String::new();
    for (k, c) in s.coefficients().iter().enumerate() {
        if !c.is_empty() {
            out.push_str(&format!("{name}[{k}] = {c}\n"));
        }
    }
    if out.is_empty() {
        out = format!("{name} = 0\n");
    }
    out
}

/// LaTeX symbol of a quantity of the expansions (another name, e.g. a model's shape or momentum,
/// is typeset as a variable).
pub fn latex_name(n: &str) -> String {
    match n {
        "v" => "v".into(),
        "u" => "u".into(),
        "theta" => "\\theta".into(),
        "vx" => "v_x".into(),
        "vy" => "v_y".into(),
        "tau" => "\\tau".into(),
        "phi" => "(\\phi - \\phi_0)".into(),
        other => twistcar_algebra::latex_variable(other),
    }
}

/// `align*` rows `name_k(t) &= … \\` per nonzero coefficient; `coeff` renders coefficients.
pub fn series_latex<C: Ring>(name: &str, s: &EpsSeries<PoissonSeries<C>>, coeff: &dyn Fn(&C) -> String) -> String {
    let mut out = String::new();
    for (k, c) in s.coefficients().iter().enumerate() {
        if !c.is_empty() {
            out.push_str(&format!("{{{}}}_{{{k}}}(t) &= {} \\\\\n", latex_name(name), c.to_latex(coeff)));
        }
    }
    out
}

/// The name of basis rate i in real forms: σ for the conjugate pair's collapsed slot, μ_k else.
fn real_rate_name(pair: &crate::ComplexRates, latex: bool) -> impl Fn(usize) -> String + '_ {
    move |i| match (i == pair.first, latex) {
        (true, false) => "sigma".into(),
        (true, true) => "\\sigma".into(),
        (false, false) => twistcar_algebra::basis_rate_name(i),
        (false, true) => twistcar_algebra::basis_rate_latex(i),
    }
}

/// How a series in real forms is written: text (the parser's syntax) or LaTeX.
struct Notation<'a> {
    /// ω's name.
    omega: &'static str,
    /// The multiplication sign between factors and in arguments.
    times: &'static str,
    /// Before a function's name (`\\` in LaTeX).
    function: &'static str,
    /// t^j, j ≥ 2.
    t_power: fn(u32) -> String,
    /// The exponential of a rate.
    exp: &'a dyn Fn(twistcar_algebra::Rate) -> String,
    /// A coefficient's magnitude.
    coeff: &'a dyn Fn(&twistcar_algebra::Rational) -> String,
}

/// The terms of one order, signs between them, in `n`'s notation.
fn real_terms_line(terms: &[crate::RealTerm], n: &Notation<'_>) -> String {
    let mut line = String::new();
    for (i, term) in terms.iter().enumerate() {
        let key = term.key;
        let mut factors: Vec<String> = Vec::new();
        if term.times_omega {
            factors.push(n.omega.into());
        }
        match key.t_power {
            0 => {}
            1 => factors.push("t".into()),
            j => factors.push((n.t_power)(j)),
        }
        let multiple = |k: u32, of: &str| if k == 1 { of.to_string() } else { format!("{k}{}{of}", n.times) };
        if key.harmonic > 0 {
            factors.push(format!("{}{}({})", n.function, key.trig.name(), multiple(key.harmonic, "t")));
        }
        if key.has_rate() {
            factors.push((n.exp)(key.rate));
        }
        if term.oscillation > 0 {
            let arg = multiple(term.oscillation, &format!("{}{}t", n.omega, n.times));
            factors.push(format!("{}{}({arg})", n.function, term.oscillation_trig.name()));
        }
        let neg = term.coeff < twistcar_algebra::Rational::from_integer(0.into());
        let body = (n.coeff)(&if neg { -term.coeff.clone() } else { term.coeff.clone() });
        line.push_str(match (i, neg) {
            (0, true) => "-",
            (0, false) => "",
            (_, true) => " - ",
            (_, false) => " + ",
        });
        line.push_str(&match (factors.is_empty(), body.as_str()) {
            (true, _) => body,
            (false, "1") => factors.join(n.times),
            (false, _) => format!("{body}{}{}", n.times, factors.join(n.times)),
        });
    }
    line
}

/// One line `name[k] = …` per nonzero ε^k coefficient of a series in real forms, in the text
/// syntax of [`series_text`] with the factors exp(a*sigma*t) and cos(k*omega*t), sin(k*omega*t)
/// (`name = 0` if there is none).
pub fn real_series_text(name: &str, s: &crate::RealSeries, pair: &crate::ComplexRates) -> String {
    let rate_name = real_rate_name(pair, false);
    let exp = |rate| {
        let r = twistcar_algebra::rate_text(rate, &rate_name, "*");
        if r.contains(['+', '-']) {
            format!("exp(({r})*t)")
        } else {
            format!("exp({r}*t)")
        }
    };
    let notation = Notation {
        omega: "omega",
        times: "*",
        function: "",
        t_power: |j| format!("t^{j}"),
        exp: &exp,
        coeff: &|q| q.to_string(),
    };
    let mut out = String::new();
    for (k, terms) in s.orders.iter().enumerate().filter(|(_, terms)| !terms.is_empty()) {
        out.push_str(&format!("{name}[{k}] = {}\n", real_terms_line(terms, &notation)));
    }
    if out.is_empty() {
        out = format!("{name} = 0\n");
    }
    out
}

/// `align*` rows `name_k(t) &= … \\` of a series in real forms; `coeff` renders its rational
/// coefficients (a sign first where negative).
pub fn real_series_latex(
    name: &str,
    s: &crate::RealSeries,
    pair: &crate::ComplexRates,
    coeff: &dyn Fn(&twistcar_algebra::Rational) -> String,
) -> String {
    real_series_latex_named(name, s, &real_rate_name(pair, true), coeff)
}

/// [`real_series_latex`] with `rate_name` giving basis rate i's LaTeX.
pub fn real_series_latex_named(
    name: &str,
    s: &crate::RealSeries,
    rate_name: &dyn Fn(usize) -> String,
    coeff: &dyn Fn(&twistcar_algebra::Rational) -> String,
) -> String {
    let exp = |rate| format!("e^{{{} t}}", twistcar_algebra::rate_text(rate, rate_name, " "));
    let notation =
        Notation { omega: "\\omega", times: " ", function: "\\", t_power: |j| format!("t^{{{j}}}"), exp: &exp, coeff };
    let mut out = String::new();
    for (k, terms) in s.orders.iter().enumerate().filter(|(_, terms)| !terms.is_empty()) {
        let line = real_terms_line(terms, &notation);
        out.push_str(&format!("{{{}}}_{{{k}}}(t) &= {line} \\\\\n", latex_name(name)));
    }
    out
}
