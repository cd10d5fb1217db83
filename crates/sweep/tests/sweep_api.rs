//! The sweep as a library: its series rows are the generated module's values, its simulation
//! rows converge to them as the series' order predicts, and the result does not depend on how
//! many threads ran it.

use twistcar_numeric::IntegratorOptions;
use twistcar_perturb::Configuration;
use twistcar_sweep::{
    sweep, Axis, CsvWriter, Grid, JsonWriter, RowWriter, SimulatedInput, Solution, Source, SweepError,
};

fn grid(eps: Vec<f64>) -> Grid {
    Grid {
        alpha: Axis::list(vec![0.2, 0.3]),
        beta: Axis::list(vec![0.5]),
        v0: Axis::list(vec![0.5, 1.0]),
        eps: Axis::list(eps),
        t: Axis::range(0.0, 8.0, 9).unwrap(),
    }
}

#[test]
fn series_rows_are_the_generated_modules_values() {
    let rows = sweep(&Source::Series(Solution::AngleTwistcar), &grid(vec![0.1]), &|_, _| {}).unwrap();
    assert_eq!(rows.len(), 2 * 2 * 9);
    for r in &rows {
        let c = twistcar_solutions::angle_tc::coefficients(r.alpha, r.beta, r.v0).unwrap();
        assert_eq!(
            [r.vx, r.vy, r.theta, r.phi],
            [c.vx(r.eps, r.t), c.vy(r.eps, r.t), c.theta(r.eps, r.t), c.phi(r.eps, r.t)]
        );
    }
    let rows = sweep(&Source::Series(Solution::TorqueFull), &grid(vec![0.01]), &|_, _| {}).unwrap();
    let r = rows[5];
    let c = twistcar_solutions::torque_full_tc::coefficients(r.alpha, r.beta, r.v0).unwrap();
    assert_eq!(r.vx, c.vx(r.eps, r.t));
}

#[test]
fn simulations_converge_to_the_series_at_their_order() {
    // Angle input, series through eps^8: the error of the sweep's series against its
    // simulations falls faster than eps^8 between eps = 0.2 and 0.1 (odd orders of v_x vanish).
    let options = IntegratorOptions { rtol: 1e-12, atol: 1e-14, ..Default::default() };
    let simulated = Source::Simulation { input: SimulatedInput::Angle(Configuration::Twistcar), options };
    let g = grid(vec![0.2, 0.1]);
    let series = sweep(&Source::Series(Solution::AngleTwistcar), &g, &|_, _| {}).unwrap();
    let runs = sweep(&simulated, &g, &|_, _| {}).unwrap();
    let worst = |eps: f64| {
        series
            .iter()
            .zip(&runs)
            .filter(|(s, _)| s.eps == eps)
            .map(|(s, r)| {
                assert_eq!((s.alpha, s.beta, s.v0, s.t), (r.alpha, r.beta, r.v0, r.t));
                (s.vx - r.vx).abs().max((s.theta - r.theta).abs())
            })
            .fold(0.0, f64::max)
    };
    let (big, small) = (worst(0.2), worst(0.1));
    assert!(small < 1e-6, "{small}");
    assert!((big / small).log2() > 7.5, "errors {big} and {small}: slope {}", (big / small).log2());
}

#[test]
fn one_thread_and_all_cores_give_the_same_rows_and_progress_counts_every_unit() {
    let source = Source::Series(Solution::AngleRollerRacer);
    let g = grid(vec![0.05, 0.1, 0.2]);
    let seen = std::sync::Mutex::new(Vec::new());
    let all = sweep(&source, &g, &|done, total| {
        assert_eq!(total, 4 * 3 * 9, "a series' progress counts rows");
        seen.lock().unwrap().push(done);
    })
    .unwrap();
    assert_eq!(seen.into_inner().unwrap().last(), Some(&all.len()), "the last call says every row is done");
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let one = pool.install(|| sweep(&source, &g, &|_, _| {}).unwrap());
    assert_eq!(all, one);
}

#[test]
fn writers_give_csv_and_json_that_read_back() {
    let rows = sweep(&Source::Series(Solution::AngleTwistcar), &grid(vec![0.1]), &|_, _| {}).unwrap();
    let mut csv = Vec::new();
    let mut w = CsvWriter::new(&mut csv).unwrap();
    w.rows(&rows[..10]).unwrap();
    w.rows(&rows[10..]).unwrap();
    w.finish().unwrap();
    let text = String::from_utf8(csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "alpha,beta,v0,eps,t,vx,vy,theta,phi");
    assert_eq!(lines.len(), rows.len() + 1);
    let back: Vec<f64> = lines[7].split(',').map(|x| x.parse().unwrap()).collect();
    let r = rows[6];
    assert_eq!(back, vec![r.alpha, r.beta, r.v0, r.eps, r.t, r.vx, r.vy, r.theta, r.phi], "shortest round-trip text");
    let mut json = Vec::new();
    let mut w = JsonWriter::new(&mut json, "a \"quoted\" source").unwrap();
    w.rows(&rows[..3]).unwrap();
    w.rows(&[]).unwrap();
    w.rows(&rows[3..]).unwrap();
    w.finish().unwrap();
    let doc: serde_json::Value = serde_json::from_slice(&json).unwrap();
    assert_eq!(doc["rows"].as_array().unwrap().len(), rows.len());
    assert_eq!(doc["rows"][6][5].as_f64(), Some(r.vx));
    assert_eq!(doc["columns"][8], "phi");
}

#[test]
fn bad_grids_are_refused_with_the_reason() {
    let mut g = grid(vec![0.1]);
    g.alpha = Axis::list(vec![1.5]);
    let e = sweep(&Source::Series(Solution::AngleTwistcar), &g, &|_, _| {}).unwrap_err();
    assert!(matches!(&e, SweepError::Grid(m) if m.contains("alpha = 1.5")), "{e}");
    let mut g = grid(vec![0.1]);
    g.t = Axis::list(vec![]);
    assert!(sweep(&Source::Series(Solution::AngleTwistcar), &g, &|_, _| {}).is_err());
}
