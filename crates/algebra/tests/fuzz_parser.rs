//! A proptest-driven fuzz harness for the expression parser and its guarded evaluation
//! (issue 14): random token soups, corrupted valid expressions and random well-formed trees.
//! Every input must give a value or an error — no panic, no stack overflow, no runaway — and
//! every value must print to text that parses back to itself.
//!
//! Cases per property: `FUZZ_CASES` (default 2000, what CI runs); docs/reliability.md records
//! a longer run. The checked-in corpus (`tests/corpus/expressions.txt`: the inputs that broke
//! the parser before) is replayed through the same check on every run.

use proptest::prelude::*;
use std::time::{Duration, Instant};
use twistcar_algebra::{parse_expr, Limits, RationalFunction};

fn cases() -> u32 {
    std::env::var("FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(2000)
}

const TOKENS: [&str; 34] = [
    "x",
    "y",
    "alpha",
    "beta",
    "v0",
    "_k",
    "(",
    "(",
    ")",
    ")",
    "+",
    "-",
    "-",
    "*",
    "/",
    "^",
    "^",
    "2",
    "3",
    "-3",
    "0",
    "1/2",
    "0.25",
    "1e3",
    "2.5e-2",
    " ",
    "sin(",
    "é",
    "inf",
    "NaN",
    "^(1/2)",
    "123456789012345678901234567890",
    "^40",
    ",",
];

/// Parses and evaluates under the default limits, checking the round trip of any value.
fn exercise(src: &str) -> Result<(), TestCaseError> {
    let start = Instant::now();
    let parsed = src.parse::<RationalFunction>();
    prop_assert!(start.elapsed() < Duration::from_secs(5), "{src:?} took {:?}", start.elapsed());
    match parsed {
        Ok(v) => {
            let text = v.to_string();
            let back: RationalFunction = text.parse().map_err(|e| TestCaseError::fail(format!("{text}: {e}")))?;
            prop_assert_eq!(back, v, "round trip of {:?}", src);
        }
        Err(e) => {
            prop_assert!(!e.message.is_empty());
            prop_assert!(e.position >= 1 && e.position <= src.chars().count() + 1, "{src:?}: position {}", e.position);
        }
    }
    Ok(())
}

/// The corpus's inputs: its lines that are not comments.
fn corpus(text: &str) -> Vec<&str> {
    text.lines().filter(|l| !l.starts_with('#')).collect()
}

#[test]
fn the_checked_in_corpus_replays() {
    let inputs = corpus(include_str!("corpus/expressions.txt"));
    assert!(inputs.len() >= 25, "the corpus lost its inputs: {}", inputs.len());
    for src in inputs {
        exercise(src).unwrap_or_else(|e| panic!("{src:?}: {e}"));
    }
}

/// A random well-formed expression of bounded size.
fn tree() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        prop::sample::select(vec!["x", "y", "alpha", "beta"]).prop_map(String::from),
        (-20i64..=20, 1i64..=9).prop_map(|(p, q)| format!("{p}/{q}")),
    ];
    leaf.prop_recursive(5, 40, 3, |inner| {
        prop_oneof![
            (inner.clone(), prop::sample::select(vec!["+", "-", "*", "/"]), inner.clone())
                .prop_map(|(a, op, b)| format!("({a}){op}({b})")),
            (inner.clone(), -4i64..=6).prop_map(|(a, n)| format!("({a})^({n})")),
            inner.prop_map(|a| format!("-({a})")),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn token_soup_never_crashes(tokens in prop::collection::vec(prop::sample::select(TOKENS.to_vec()), 0..80)) {
        exercise(&tokens.concat())?;
    }

    #[test]
    fn corrupted_expressions_never_crash(src in tree(), cut in any::<prop::sample::Index>(), insert in prop::sample::select(TOKENS.to_vec())) {
        let chars: Vec<char> = src.chars().collect();
        let at = cut.index(chars.len() + 1);
        let mut bad: String = chars[..at].iter().collect();
        bad.push_str(insert);
        bad.extend(chars[at..].iter().skip(1));
        exercise(&bad)?;
    }

    #[test]
    fn well_formed_trees_evaluate_or_are_refused_by_name(src in tree()) {
        let e = parse_expr(&src).map_err(|e| TestCaseError::fail(format!("{src}: {e}")))?;
        match e.to_rational_function(&Limits::default()) {
            Ok(_) => exercise(&src)?,
            // The only errors of a well-formed tree: a zero divisor, or a size refused by the limits.
            Err(err) => prop_assert!(err.message.contains("division by zero") || err.message.contains("too large"), "{src}: {err}"),
        }
    }

    #[test]
    fn deep_nesting_is_an_error_not_an_abort(depth in 150usize..20_000, minus in 0usize..60_000) {
        let src = format!("{}{}x{}", "-".repeat(minus), "(".repeat(depth), ")".repeat(depth));
        exercise(&src)?;
    }
}
