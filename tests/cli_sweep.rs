//! End to end: `twistcar sweep` over a grid, from the generated series and from simulations.

mod common;
use common::{ok, refused, scratch};

fn table(csv: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = csv.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (header, lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect())
}

#[test]
fn a_sweep_of_the_series_agrees_with_a_sweep_of_simulations() {
    let grid = ["--alpha", "0.2,0.3", "--beta", "0.4:0.6:3", "--v0", "1", "--eps", "0.05", "--t", "0:6:7"];
    let (header, series) = table(&ok(&[&["sweep"][..], &grid].concat()));
    assert_eq!(header, ["alpha", "beta", "v0", "eps", "t", "vx", "vy", "theta", "phi"]);
    assert_eq!(series.len(), 2 * 3 * 7);
    let (_, runs) =
        table(&ok(&[&["sweep", "--source", "simulation", "--rtol", "1e-12", "--atol", "1e-13"][..], &grid].concat()));
    assert_eq!(runs.len(), series.len());
    for (s, r) in series.iter().zip(&runs) {
        assert_eq!(s[..5], r[..5], "same grid order");
        // Order eps^8 at eps = 0.05: what is left is the integrator's error and the omitted orders.
        for (k, name) in [(5, "vx"), (6, "vy"), (7, "theta"), (8, "phi")] {
            assert!((s[k] - r[k]).abs() < 1e-9, "{name} at {:?}: {} vs {}", &s[..5], s[k], r[k]);
        }
    }
    // Torque from rest through the full solution, at phi0 = 0.
    let (_, torque) = table(&ok(&["sweep", "--input", "torque", "--mode", "full", "--eps", "0.001", "--t", "0:4:5"]));
    let (_, simulated) = table(&ok(&[
        "sweep",
        "--source",
        "simulation",
        "--input",
        "torque",
        "--eps",
        "0.001",
        "--t",
        "0:4:5",
        "--rtol",
        "1e-12",
    ]));
    for (s, r) in torque.iter().zip(&simulated) {
        assert!((s[5] - r[5]).abs() < 1e-8 && (s[8] - r[8]).abs() < 1e-8, "{s:?} vs {r:?}");
    }
}

#[test]
fn json_and_file_output() {
    let dir = scratch("sweep");
    let path = dir.join("rows.json");
    ok(&["sweep", "--format", "json", "--eps", "0.1,0.2", "--t", "0:1:3", "--out", path.to_str().unwrap()]);
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(doc["source"], "series: twistcar_solutions::angle_tc");
    assert_eq!(doc["rows"].as_array().unwrap().len(), 6);
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left.len(), 1, "no temporary left behind: {left:?}");
}

#[test]
fn bad_sweeps_are_one_line_errors() {
    for (args, says) in [
        (vec!["sweep", "--alpha", "1.5"], "alpha = 1.5 is outside 0 < alpha < 1"),
        (vec!["sweep", "--alpha", "0:1:x"], "--alpha: 'x' is not a count of values"),
        (vec!["sweep", "--t", "-1"], "t = -1 is outside"),
        (vec!["sweep", "--input", "torque", "--phi0", "pi"], "use --source simulation"),
        (vec!["sweep", "--source", "simulation", "--input", "torque", "--mode", "steady"], "omit --mode"),
        (vec!["sweep", "--mode", "full"], "--mode applies to --input torque"),
        (vec!["sweep", "--eps", "0:1:100000", "--t", "0:1:100000"], "rows is more than"),
        (vec!["sweep", "--source", "simulation", "--rtol", "0"], "--rtol 0 is out of range"),
    ] {
        refused(&args, says);
    }
}

/// `--shard K/N` (issue 36): the shards' outputs concatenated in order are the whole sweep's,
/// byte for byte, for the default vehicle's series and a model's simulations; every point's rows
/// stay in one shard, and a shard with no point is empty.
#[test]
fn shards_concatenated_are_the_whole_sweep_byte_for_byte() {
    let sweeps: [&[&str]; 2] = [
        &["sweep", "--alpha", "0.1:0.4:7", "--beta", "0.5,0.7", "--eps", "0.1,0.2", "--t", "0:5:6"],
        &[
            "sweep",
            "--model",
            "sleigh-oscillator",
            "--source",
            "simulation",
            "--axis",
            "mp=0.1:0.5:5",
            "--eps",
            "0.1",
            "--t",
            "0:2:3",
        ],
    ];
    for base in sweeps {
        let whole = ok(base);
        for n in [2, 3, 5] {
            let mut joined = String::new();
            for k in 1..=n {
                let shard = format!("{k}/{n}");
                let part = ok(&base.iter().copied().chain(["--shard", &shard]).collect::<Vec<_>>());
                assert_eq!(part.starts_with("alpha,") || part.starts_with("ib,"), k == 1, "header in shard 1 only");
                joined.push_str(&part);
            }
            assert_eq!(joined, whole, "{base:?} in {n} shards");
        }
    }
    let empty = ok(&["sweep", "--alpha", "0.2", "--shard", "2/3"]);
    assert_eq!(empty, "", "one point, and shard 2 of 3 has none");
    refused(&["sweep", "--shard", "4/3"], "give K/N with 1 <= K <= N");
}
