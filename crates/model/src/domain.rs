//! Where a model's parameters make physical sense: values outside are refused by name, so no
//! formula is ever evaluated where it means nothing (a division by a zero length, say).

use std::fmt;
use twistcar_algebra::Rational;

/// An interval of the real line, each end open or closed; `None` for an unbounded end.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterDomain {
    /// The parameter's name.
    pub name: String,
    /// Lower end and whether it belongs to the domain.
    pub lower: Option<(Rational, bool)>,
    /// Upper end and whether it belongs to the domain.
    pub upper: Option<(Rational, bool)>,
    /// What the parameter is, for the message (e.g. "alpha = l3 / (l1 + l2)").
    pub meaning: String,
}

impl ParameterDomain {
    /// Whether `q` lies in the domain.
    pub fn contains(&self, q: &Rational) -> bool {
        let above = self.lower.as_ref().is_none_or(|(l, closed)| if *closed { q >= l } else { q > l });
        let below = self.upper.as_ref().is_none_or(|(u, closed)| if *closed { q <= u } else { q < u });
        above && below
    }

    /// `Err` naming the parameter, its value and the domain, if `q` is outside.
    pub fn check(&self, q: &Rational) -> Result<(), OutsideDomain> {
        if self.contains(q) {
            Ok(())
        } else {
            Err(OutsideDomain(Box::new((self.clone(), q.clone()))))
        }
    }
}

/// A parameter value outside its domain: the domain and the value.
#[derive(Clone, Debug, PartialEq)]
pub struct OutsideDomain(pub Box<(ParameterDomain, Rational)>);

impl fmt::Display for OutsideDomain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (d, q) = &*self.0;
        write!(f, "{} = {q} is outside the model's domain: need {d} ({})", d.name, d.meaning)
    }
}

impl std::error::Error for OutsideDomain {}

/// Why a `[domains]` entry cannot be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DomainError {
    /// A bound is not a number (the bound, shortened).
    NotANumber(String),
    /// The text is not one of the interval forms (the text, shortened; the parameter).
    Malformed {
        /// The text.
        text: String,
        /// The parameter it is for.
        name: String,
    },
    /// The interval holds no value (the text, shortened).
    Empty(String),
}

impl fmt::Display for DomainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotANumber(s) => write!(f, "'{s}' is not a number"),
            Self::Malformed { text, name } => write!(
                f,
                "'{text}': write the interval as 'LOW < {name} < HIGH', '{name} > LOW' or '{name} < HIGH' (<= and >= for closed ends)"
            ),
            Self::Empty(text) => write!(f, "'{text}' holds no value"),
        }
    }
}

impl std::error::Error for DomainError {}

impl ParameterDomain {
    /// Reads a model file's `[domains]` entry for `name`: `"0 < alpha < 1"`, `"0 < beta <= 1"`,
    /// `"alpha > 0"`, `"mu >= 0"`, `"x < 2"` (bounds are rational numbers, `1/2` or `0.5`).
    pub fn parse(name: &str, text: &str) -> Result<Self, DomainError> {
        let bound = |s: &str| -> Result<Rational, DomainError> {
            let s = s.trim();
            let v = twistcar_algebra::parse_expr(s)
                .ok()
                .and_then(|e| e.to_rational_function(&twistcar_algebra::Limits::default()).ok())
                .and_then(|r| r.as_constant());
            v.ok_or_else(|| DomainError::NotANumber(short(s)))
        };
        // Split "a < name <= b" into its parts at each comparison.
        let mut parts: Vec<(String, &str)> = Vec::new();
        let mut rest = text;
        let mut op = "";
        while let Some(i) = rest.find(['<', '>']) {
            let closed = rest[i + 1..].starts_with('=');
            parts.push((rest[..i].trim().to_string(), op));
            op = match (&rest[i..i + 1], closed) {
                ("<", false) => "<",
                ("<", true) => "<=",
                (">", false) => ">",
                _ => ">=",
            };
            rest = &rest[i + if closed { 2 } else { 1 }..];
        }
        parts.push((rest.trim().to_string(), op));
        let wrong = || DomainError::Malformed { text: short(text), name: name.to_string() };
        let mut domain =
            Self { name: name.to_string(), lower: None, upper: None, meaning: "as the model file states".into() };
        match parts.as_slice() {
            [(l, ""), (n, o1), (u, o2)] if n == name && o1.starts_with('<') && o2.starts_with('<') => {
                domain.lower = Some((bound(l)?, *o1 == "<="));
                domain.upper = Some((bound(u)?, *o2 == "<="));
            }
            [(n, ""), (b, o)] if n == name => match *o {
                ">" | ">=" => domain.lower = Some((bound(b)?, *o == ">=")),
                _ => domain.upper = Some((bound(b)?, *o == "<=")),
            },
            [(b, ""), (n, o)] if n == name => match *o {
                "<" | "<=" => domain.lower = Some((bound(b)?, *o == "<=")),
                _ => domain.upper = Some((bound(b)?, *o == ">=")),
            },
            _ => return Err(wrong()),
        }
        if let (Some((l, lc)), Some((u, uc))) = (&domain.lower, &domain.upper) {
            if l > u || (l == u && !(*lc && *uc)) {
                return Err(DomainError::Empty(short(text)));
            }
        }
        Ok(domain)
    }

    /// Sample values inside the domain, for sign checks over it: five interior points of a
    /// bounded interval, five at growing distances from the one end of a half-line, six on both
    /// sides of 0 for the whole line.
    pub fn samples(&self) -> Vec<Rational> {
        let q = |n: i64, d: i64| twistcar_algebra::rational(n, d);
        let steps = [q(1, 10), q(3, 10), q(1, 1), q(3, 1), q(10, 1)];
        match (&self.lower, &self.upper) {
            (Some((l, _)), Some((u, _))) => (1..=9).step_by(2).map(|k| l + (u - l) * q(k, 10)).collect(),
            (Some((l, _)), None) => steps.iter().map(|s| l + s).collect(),
            (None, Some((u, _))) => steps.iter().map(|s| u - s).collect(),
            (None, None) => [q(-10, 1), q(-1, 1), q(-1, 10), q(1, 10), q(1, 1), q(10, 1)].to_vec(),
        }
    }
}

/// Checks the values a point gives against the domains (names without a domain, and names
/// that are no parameter, are the caller's business).
pub fn check_point(
    domains: &[ParameterDomain],
    point: &std::collections::HashMap<String, Rational>,
) -> Result<(), OutsideDomain> {
    for d in domains {
        if let Some(q) = point.get(&d.name) {
            d.check(q)?;
        }
    }
    Ok(())
}

/// At most 60 characters of an input, for messages.
fn short(text: &str) -> String {
    if text.chars().count() > 60 {
        text.chars().take(57).collect::<String>() + "..."
    } else {
        text.to_string()
    }
}

impl fmt::Display for ParameterDomain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let l = self.lower.as_ref().map(|(l, c)| format!("{l} {} ", if *c { "<=" } else { "<" }));
        let u = self.upper.as_ref().map(|(u, c)| format!(" {} {u}", if *c { "<=" } else { "<" }));
        write!(f, "{}{}{}", l.unwrap_or_default(), self.name, u.unwrap_or_default())
    }
}

#[cfg(test)]
mod tests {
    use super::ParameterDomain;
    use twistcar_algebra::rational;

    #[test]
    fn intervals_read_as_written_and_print_back() {
        for (text, printed) in [
            ("0 < alpha < 1", "0 < alpha < 1"),
            ("0<alpha<=1", "0 < alpha <= 1"),
            ("alpha > 0", "0 < alpha"),
            ("alpha >= 1/2", "1/2 <= alpha"),
            ("alpha < 2", "alpha < 2"),
            ("0.5 <= alpha", "1/2 <= alpha"),
        ] {
            let d = ParameterDomain::parse("alpha", text).unwrap();
            assert_eq!(d.to_string(), printed, "{text}");
            assert_eq!(ParameterDomain::parse("alpha", &d.to_string()).unwrap(), d, "{text}");
        }
        let d = ParameterDomain::parse("beta", "0 < beta <= 1").unwrap();
        assert!(d.contains(&rational(1, 1)) && !d.contains(&rational(0, 1)) && !d.contains(&rational(3, 2)));
        assert_eq!(d.samples(), [1, 3, 5, 7, 9].map(|k| rational(k, 10)));
        assert!(ParameterDomain::parse("m", "m > 0").unwrap().samples().iter().all(|v| v > &rational(0, 1)));
    }

    #[test]
    fn what_is_no_interval_is_refused() {
        for (text, says) in [
            ("0 < beta < 1", "write the interval"),
            ("alpha", "write the interval"),
            ("1 < alpha < 0", "holds no value"),
            ("1 < alpha <= 1", "holds no value"),
            ("x < alpha < 1", "'x' is not a number"),
            ("0 < alpha > 1", "write the interval"),
        ] {
            let e = ParameterDomain::parse("alpha", text).unwrap_err().to_string();
            assert!(e.contains(says), "{text}: {e}");
        }
    }
}
