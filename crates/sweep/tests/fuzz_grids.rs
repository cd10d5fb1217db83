//! Fuzzing the grid (issue 31): random axis texts (`--alpha`, `--eps`, `--t`, `--axis` values,
//! `--shard`) from fragments that have broken parsers before — huge counts, signs, exponents,
//! `inf`, empty lists — must give a grid or an error, never a panic, an abort allocating the
//! axis, or a hang; every grid that passes its checks sweeps to exactly its rows, and its
//! shards in order are the whole sweep.
//!
//! Cases per property: `FUZZ_CASES` (default 2000, what CI runs, seeded by `.ci/run`).

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use std::time::{Duration, Instant};
use twistcar_sweep::{sweep, sweep_shard_into, Axis, Grid, PointEvaluator, Shard, Source, SourceError, TableCsv};

fn cases() -> u32 {
    std::env::var("FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(2000)
}

/// Numbers as a user might write them, hostile ones among them.
fn number() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "0",
        "0.1",
        "1",
        "2.5",
        "20",
        "0.05",
        "10",
        "0.3",
        "5",
        "1e6",
        "-1",
        "1e300",
        "-1e300",
        "1e-320",
        "-0",
        "inf",
        "nan",
        "1e400",
        " 3 ",
        "10.000001",
    ])
}

/// Counts, huge ones among them.
fn count() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec!["0", "1", "2", "7", "100", "1000000000000", "18446744073709551616", "-3", "2.5", ""])
}

/// An axis text: a value, a list, a range, or fragments of them in any order.
fn axis_text() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => number().prop_map(String::from),
        2 => prop::collection::vec(number(), 0..5).prop_map(|v| v.join(",")),
        2 => (number(), number(), count()).prop_map(|(a, b, n)| format!("{a}:{b}:{n}")),
        1 => prop::collection::vec(prop_oneof![number(), count(), prop::sample::select(vec![":", ",", "e", "."])], 0..8)
            .prop_map(|parts| parts.concat()),
    ]
}

/// x = Σ_k (p_0 + ... ) eps^k t^k / k! through eps^3: finite wherever the grid's checks pass.
fn series(p: &[f64]) -> Result<PointEvaluator, SourceError> {
    let s: f64 = p.iter().sum();
    Ok(Box::new(move |e, t| {
        let x = e * t.min(1e3);
        vec![s + x + x * x / 2.0 + x * x * x / 6.0]
    }))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn random_axes_give_a_grid_or_an_error_and_a_grid_sweeps_to_its_rows(
        named in prop::collection::vec(axis_text(), 0..3),
        eps in axis_text(),
        t in axis_text(),
        shard in (1usize..5, 1usize..5),
    ) {
        exercise(&named, &eps, &t, shard)?;
    }

    #[test]
    fn random_shard_texts_parse_or_are_refused(text in prop::collection::vec(
        prop::sample::select(vec!["0", "1", "3", "8", "/", " ", "-1", "99999999999999999999", "a", ""]), 0..5,
    )) {
        let text = text.concat();
        if let Ok(s) = Shard::parse(&text) {
            prop_assert!(1 <= s.index && s.index <= s.count, "{text}: {s:?}");
            let cut = s.points(1000);
            prop_assert!(cut.start <= cut.end && cut.end <= 1000);
        }
    }
}

/// A grid or an error, quickly; a grid that passes its checks sweeps to exactly its rows, and
/// the shards of a cut, in order, are the whole table.
fn exercise(named: &[String], eps: &str, t: &str, shard: (usize, usize)) -> Result<(), TestCaseError> {
    let start = Instant::now();
    let parsed: Result<Vec<Axis>, _> = named.iter().map(|s| Axis::parse(s)).collect();
    let (Ok(axes), Ok(eps), Ok(t)) = (parsed, Axis::parse(eps), Axis::parse(t)) else {
        return Ok(());
    };
    let grid = Grid { axes: axes.into_iter().enumerate().map(|(i, a)| (format!("p{i}"), a)).collect(), eps, t };
    if grid.check().is_err() || grid.rows() > 20_000 {
        prop_assert!(start.elapsed() < Duration::from_secs(2), "checks took {:?}", start.elapsed());
        return Ok(());
    }
    let source = Source::Truncated { at: &series, order: 3 };
    let rows = sweep(&grid, source, &|_, _| {}).map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert_eq!(rows.len(), grid.rows());
    prop_assert!(rows.iter().all(|r| r.len() == grid.axes.len() + 3 && r.iter().all(|v| v.is_finite())));
    // The shards of a cut, in order, are the whole table.
    let (index, count) = (shard.0.min(shard.1), shard.1);
    let mut whole = Vec::new();
    for k in 1..=count {
        let mut csv = Vec::new();
        sweep_shard_into(&grid, Shard { index: k, count }, source, &|_, _| {}, &mut TableCsv::continuing(&mut csv))
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        whole.extend(csv);
    }
    let lines = String::from_utf8(whole).unwrap().lines().count();
    prop_assert_eq!(lines, grid.rows(), "shard {}/{} of {} rows", index, count, grid.rows());
    prop_assert!(start.elapsed() < Duration::from_secs(2), "took {:?}", start.elapsed());
    Ok(())
}

/// The checked-in corpus (`tests/corpus/grids.txt`: grids that aborted or were refused badly
/// before) through the same check, on every run, cut into 2 and 3 shards.
#[test]
fn the_checked_in_corpus_replays() {
    let lines: Vec<&str> = include_str!("corpus/grids.txt").lines().filter(|l| !l.starts_with('#')).collect();
    assert!(lines.len() >= 10, "the corpus lost its grids: {}", lines.len());
    for line in lines {
        let fields: Vec<String> = line.split(';').map(|f| f.trim().to_string()).collect();
        for shard in [(1, 2), (2, 3)] {
            exercise(&fields[2..], &fields[0], &fields[1], shard).unwrap_or_else(|e| panic!("{line:?}: {e}"));
        }
    }
}

/// The strategy reaches the sweep: more than 1 case in 20 is a grid that passes its checks
/// (about 1 in 10, from a fixed seed), so the sweep property is not vacuous.
#[test]
fn the_fuzzer_reaches_the_sweep() {
    let runner_cases = 400;
    use proptest::test_runner::{RngAlgorithm, TestRng, TestRunner};
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(ProptestConfig { cases: runner_cases, ..Default::default() }, rng);
    let mut passing = 0;
    let strategy = (prop::collection::vec(axis_text(), 0..3), axis_text(), axis_text());
    for _ in 0..runner_cases {
        let (named, eps, t) = strategy.new_tree(&mut runner).unwrap().current();
        let parsed: Result<Vec<Axis>, _> = named.iter().map(|s| Axis::parse(s)).collect();
        if let (Ok(axes), Ok(eps), Ok(t)) = (parsed, Axis::parse(&eps), Axis::parse(&t)) {
            let grid = Grid { axes: axes.into_iter().map(|a| ("p".to_string(), a)).collect(), eps, t };
            passing += usize::from(grid.check().is_ok() && grid.rows() <= 20_000);
        }
    }
    assert!(passing * 20 > runner_cases as usize, "{passing} of {runner_cases} grids pass their checks");
}
