//! `--at NAME=VALUE,...`: exact parameter points, with every malformed, empty, duplicate or
//! unknown entry refused by name (a typo must not silently leave a parameter symbolic).

use crate::CliError;
use std::collections::HashMap;
use twistcar_algebra::{input_window, Rational, RationalFunction};
use twistcar_perturb::InitialValues;

/// Splits `NAME=VALUE,...` into trimmed (name, value) pairs, refusing an empty list, empty or
/// nameless entries, entries without '=' and repeated names; `example` shows an entry.
fn entries<'t>(flag: &str, text: &'t str, example: &str) -> Result<Vec<(&'t str, &'t str)>, CliError> {
    if text.trim().is_empty() {
        return Err(CliError::usage(format!("{flag} is empty: give NAME=VALUE entries, e.g. {example}")));
    }
    let mut out: Vec<(&str, &str)> = Vec::new();
    for (k, raw) in text.split(',').enumerate() {
        let item = raw.trim();
        if item.is_empty() {
            return Err(CliError::usage(format!("{flag}: entry {} is empty (a stray comma?)", k + 1)));
        }
        let (name, value) = item.split_once('=').ok_or_else(|| {
            CliError::usage(format!("{flag}: '{}' must be NAME=VALUE, e.g. {example}", input_window(item, 1, 40)))
        })?;
        let (name, value) = (name.trim(), value.trim());
        if name.is_empty() {
            return Err(CliError::usage(format!("{flag}: entry {} has no name before '='", k + 1)));
        }
        if out.iter().any(|(n, _)| *n == name) {
            return Err(CliError::usage(format!("{flag}: {name} is given twice")));
        }
        out.push((name, value));
    }
    Ok(out)
}

/// An entry's value as an exact expression, a syntax error shown where it is.
fn expression(flag: &str, name: &str, value: &str) -> Result<RationalFunction, CliError> {
    value.parse().map_err(|e: twistcar_algebra::ParseError| {
        CliError::usage(format!("{flag}: value of {name}: {e} in \"{}\"", input_window(value, e.position, 40)))
    })
}

/// The most decimal digits a point's value may have in its numerator and denominator together:
/// exact arithmetic with `1/10^10000` ran 10 s at order 2 and grows with every order; no
/// physical parameter needs more.
const MAX_POINT_DIGITS: u64 = 300;

/// Refuses a value whose exact arithmetic would run away ([`MAX_POINT_DIGITS`]).
fn check_size(flag: &str, name: &str, q: &Rational) -> Result<(), CliError> {
    // Digits from bits: log10(2) = 0.30103.
    let bits = q.numer().bits() + q.denom().bits();
    let digits = (bits as f64 * std::f64::consts::LOG10_2).ceil() as u64;
    if digits > MAX_POINT_DIGITS {
        return Err(CliError::usage(format!(
            "{flag}: value of {name} has about {digits} digits (numerator and denominator): at most \
             {MAX_POINT_DIGITS}, since exact arithmetic with it would run away"
        )));
    }
    Ok(())
}

/// [`parse_point`] for a model: the values must also lie in the model's `[domains]`.
pub(crate) fn model_point(
    flag: &str,
    text: &str,
    allowed: &[&str],
    model: &twistcar_model::ModelFile,
) -> Result<HashMap<String, Rational>, CliError> {
    let point = parse_point(flag, text, allowed)?;
    twistcar_model::check_point(&model.domains, &point).map_err(|e| CliError::usage(format!("--{flag}: {e}")))?;
    Ok(point)
}

/// Parses `name=p/q,name=p/q` into exact values; `allowed` lists the names the command knows
/// (with what they are, for the message).
pub(crate) fn parse_point(flag: &str, text: &str, allowed: &[&str]) -> Result<HashMap<String, Rational>, CliError> {
    let flag = format!("--{flag}");
    let mut out = HashMap::new();
    for (name, value) in entries(&flag, text, "alpha=1/5")? {
        if !allowed.contains(&name) {
            return Err(CliError::usage(format!(
                "{flag}: unknown name '{}' (known here: {})",
                input_window(name, 1, 40),
                allowed.join(", ")
            )));
        }
        let q = expression(&flag, name, value)?.as_constant().ok_or_else(|| {
            CliError::usage(format!(
                "{flag}: value of {name} must be a number like 1/5, got '{}'",
                input_window(value, 1, 40)
            ))
        })?;
        check_size(&flag, name, &q)?;
        out.insert(name.to_string(), q);
    }
    Ok(out)
}

/// Parses `--initial NAME=VALUE,...`, each VALUE an exact polynomial in eps (`thetadot=eps/3`,
/// `psidot=1/2*eps - eps^2`): the free velocities' initial values as the expansion takes them,
/// with each value's text as read (for the output). The names are checked by the engine, which
/// knows the model's free velocities.
pub(crate) fn parse_initial(text: &str) -> Result<(InitialValues, Vec<(String, String)>), CliError> {
    let flag = "--initial";
    let mut values = InitialValues::none();
    let mut texts: Vec<(String, String)> = Vec::new();
    for (name, value) in entries(flag, text, "thetadot=eps/3")? {
        let r = expression(flag, name, value)?;
        let not_polynomial = || {
            CliError::usage(format!(
                "{flag}: value of {name} must be a polynomial in eps with exact coefficients, like eps/3 or \
                 1/2*eps - eps^2, got '{}'",
                input_window(value, 1, 40)
            ))
        };
        let den = r.denom().as_constant().ok_or_else(not_polynomial)?;
        if r.variables().iter().any(|v| v != EPS) {
            return Err(not_polynomial());
        }
        let coefficients: Vec<Rational> = r
            .numer()
            .coefficients_in(EPS)
            .iter()
            .map(|c| c.as_constant().map(|q| q / den.clone()).ok_or_else(not_polynomial))
            .collect::<Result<_, _>>()?;
        values.set(name, coefficients);
        texts.push((name.to_string(), r.to_string()));
    }
    Ok((values, texts))
}

/// The amplitude's name in `--initial` values.
const EPS: &str = "eps";

#[cfg(test)]
mod tests {
    use super::parse_point;
    use proptest::prelude::*;

    const NAMES: [&str; 3] = ["alpha", "beta", "v0"];

    #[test]
    fn entries_are_checked_one_by_one() {
        let p = parse_point("at", "alpha=1/5, beta = 0.5", &NAMES).unwrap();
        assert_eq!(p["beta"].to_string(), "1/2");
        for (text, says) in [
            ("", "is empty"),
            ("alpha=1/5,", "entry 2 is empty"),
            ("alpha", "must be NAME=VALUE"),
            ("=1", "has no name"),
            ("gamma=1", "unknown name 'gamma'"),
            ("alpha=1,alpha=2", "given twice"),
            ("alpha=beta", "must be a number"),
            ("alpha=1/0", "division by zero"),
        ] {
            let e = parse_point("at", text, &NAMES).unwrap_err();
            assert!(e.message.contains(says), "{text:?}: {}", e.message);
            assert_eq!(e.code, 2);
        }
    }

    #[test]
    fn initial_values_are_polynomials_in_eps() {
        let (v, texts) = super::parse_initial("thetadot=eps/3, psidot = 1/2 - 0.25*eps^2").unwrap();
        assert_eq!(v.coefficient("thetadot", 1).to_string(), "1/3");
        assert_eq!(v.coefficient("thetadot", 0).to_string(), "0");
        assert_eq!(v.coefficient("psidot", 0).to_string(), "1/2");
        assert_eq!(v.coefficient("psidot", 2).to_string(), "-1/4");
        assert_eq!(texts.len(), 2);
        for (text, says) in [
            ("", "is empty"),
            ("thetadot", "must be NAME=VALUE"),
            ("thetadot=eps,thetadot=0", "given twice"),
            ("thetadot=alpha*eps", "polynomial in eps"),
            ("thetadot=1/eps", "polynomial in eps"),
            ("thetadot=eps/(1+eps)", "polynomial in eps"),
            ("thetadot=sin(eps)", "thetadot"),
            ("thetadot=eps/0", "division by zero"),
        ] {
            let e = super::parse_initial(text).unwrap_err();
            assert!(e.message.contains(says), "{text:?}: {}", e.message);
            assert_eq!(e.code, 2);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: std::env::var("FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(2000),
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// The `--at` parser on random lists never panics and names the flag in every error.
        #[test]
        fn random_lists_give_a_point_or_a_flag_error(parts in prop::collection::vec(
            prop::sample::select(vec!["alpha", "beta", "v0", "gamma", "=", "==", ",", " ", "1/5", "-3", "0.5", "(", ")", "x^2", "1e400", "é", "inf"]),
            0..30,
        )) {
            exercise(&parts.concat())?;
        }
    }

    /// A point with known names only, or an error naming `--at` (exit code 2), quoting little.
    fn exercise(text: &str) -> Result<(), TestCaseError> {
        match parse_point("at", text, &NAMES) {
            Ok(p) => prop_assert!(p.keys().all(|k| NAMES.contains(&k.as_str()))),
            Err(e) => {
                prop_assert!(e.message.starts_with("--at") && e.code == 2 && e.message.len() < 400, "{}", e.message)
            }
        }
        Ok(())
    }

    /// The checked-in corpus (`tests/corpus/at_points.txt`: lists refused badly or that ran away
    /// before) through the same check, on every run.
    #[test]
    fn the_checked_in_corpus_replays() {
        let lists: Vec<&str> =
            include_str!("../tests/corpus/at_points.txt").lines().filter(|l| !l.starts_with('#')).collect();
        assert!(lists.len() >= 12, "the corpus lost its lists: {}", lists.len());
        for text in lists {
            exercise(text).unwrap_or_else(|e| panic!("{:?}: {e}", &text[..text.len().min(60)]));
        }
    }
}
