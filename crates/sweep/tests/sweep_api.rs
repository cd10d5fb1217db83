//! The sweep as a library: rows are what the source gives, in grid order, whatever the number
//! of threads; the writers' CSV and JSON read back to the same numbers; bad grids and failing
//! sources stop the sweep with the reason (the source's error kept as its source).

use twistcar_sweep::{
    sweep, Axis, Grid, PointEvaluator, Source, SourceError, SweepError, TableCsv, TableJson, TableWriter,
};

fn grid(eps: Vec<f64>) -> Grid {
    Grid {
        axes: vec![("a".into(), Axis::list(vec![0.2, 0.3])), ("k".into(), Axis::list(vec![0.5, 1.0]))],
        eps: Axis::list(eps),
        t: Axis::range(0.0, 8.0, 9).unwrap(),
    }
}

/// x = k t + eps sin(a t), y = eps^2 cos t: a closed form of the point.
fn series(p: &[f64]) -> Result<PointEvaluator, SourceError> {
    let (a, k) = (p[0], p[1]);
    Ok(Box::new(move |e, t| vec![k * t + e * (a * t).sin(), e * e * t.cos()]))
}

#[test]
fn series_rows_are_the_points_values_then_eps_t_and_the_sources_values() {
    let rows = sweep(&grid(vec![0.1]), Source::Series(&series), &|_, _| {}).unwrap();
    assert_eq!(rows.len(), 2 * 2 * 9);
    for r in &rows {
        let (a, k, e, t) = (r[0], r[1], r[2], r[3]);
        assert_eq!(r[4..], [k * t + e * (a * t).sin(), e * e * t.cos()]);
    }
    // The first axis slowest, t fastest.
    assert_eq!(rows[9][..4], [0.2, 1.0, 0.1, 0.0]);
    assert_eq!(rows[18][..4], [0.3, 0.5, 0.1, 0.0]);
}

#[test]
fn one_thread_and_all_cores_give_the_same_rows_and_progress_counts_every_unit() {
    let g = grid(vec![0.05, 0.1, 0.2]);
    let seen = std::sync::Mutex::new(Vec::new());
    let all = sweep(&g, Source::Series(&series), &|done, total| {
        assert_eq!(total, 4 * 3 * 9, "a series' progress counts rows");
        seen.lock().unwrap().push(done);
    })
    .unwrap();
    assert_eq!(seen.into_inner().unwrap().last(), Some(&all.len()), "the last call says every row is done");
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let one = pool.install(|| sweep(&g, Source::Series(&series), &|_, _| {}).unwrap());
    assert_eq!(all, one);
    // Runs: one per (point, eps), their samples in time order.
    let run = |p: &[f64], e: f64, times: &[f64]| -> Result<Vec<Vec<f64>>, SourceError> {
        Ok(times.iter().map(|&t| vec![p[1] * t + e * (p[0] * t).sin(), e * e * t.cos()]).collect())
    };
    let runs = sweep(&g, Source::Simulation(&run), &|_, total| assert_eq!(total, 12, "runs")).unwrap();
    assert_eq!(runs, all, "a run sampled at every t gives the rows a closed form gives");
}

#[test]
fn writers_give_csv_and_json_that_read_back() {
    let g = grid(vec![0.1]);
    let rows = sweep(&g, Source::Series(&series), &|_, _| {}).unwrap();
    let columns = g.columns(&["x".into(), "y".into()]);
    let mut csv = Vec::new();
    let mut w = TableCsv::new(&mut csv, &columns).unwrap();
    w.rows(&rows[..10]).unwrap();
    w.rows(&rows[10..]).unwrap();
    w.finish().unwrap();
    let text = String::from_utf8(csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "a,k,eps,t,x,y");
    assert_eq!(lines.len(), rows.len() + 1);
    let back: Vec<f64> = lines[7].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(back, rows[6], "shortest round-trip text");
    let mut json = Vec::new();
    let mut w = TableJson::new(&mut json, "a \"quoted\" source", &columns).unwrap();
    w.rows(&rows[..3]).unwrap();
    w.rows(&[]).unwrap();
    w.rows(&rows[3..]).unwrap();
    w.finish().unwrap();
    let doc: serde_json::Value = serde_json::from_slice(&json).unwrap();
    assert_eq!(doc["rows"].as_array().unwrap().len(), rows.len());
    assert_eq!(doc["rows"][6][4].as_f64(), Some(rows[6][4]));
    assert_eq!(doc["columns"][5], "y");
    assert_eq!(doc["source"], "a 'quoted' source");
}

#[test]
fn bad_grids_and_failing_sources_are_refused_with_the_reason() {
    let mut g = grid(vec![0.1]);
    g.t = Axis::list(vec![-1.0]);
    let e = sweep(&g, Source::Series(&series), &|_, _| {}).unwrap_err();
    assert!(matches!(&e, SweepError::Grid(m) if m.0.contains("t = -1")), "{e}");
    let mut g = grid(vec![0.1]);
    g.axes[1].1 = Axis::list(vec![]);
    assert_eq!(sweep(&g, Source::Series(&series), &|_, _| {}).unwrap_err().to_string(), "k: no values");
    // A point the source cannot evaluate names the point; its error is the sweep error's source.
    let partial = |p: &[f64]| -> Result<PointEvaluator, SourceError> {
        if p[1] > 0.7 {
            Err(format!("k = {} is too large", p[1]).into())
        } else {
            series(p)
        }
    };
    let e = sweep(&grid(vec![0.1]), Source::Series(&partial), &|_, _| {}).unwrap_err();
    assert_eq!(e.to_string(), "at a=0.2, k=1: k = 1 is too large");
    assert_eq!(std::error::Error::source(&e).unwrap().to_string(), "k = 1 is too large");
}
