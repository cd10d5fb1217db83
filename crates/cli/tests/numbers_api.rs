//! The crate's numbers-not-text entry points (`simulate_columns`, `sweep_rows`), which the Python
//! package's arrays come from: the same doubles, bit for bit, as the JSON and CSV the command
//! line writes for the same flags.

use twistcar_cli::{run, simulate_columns, sweep_rows};

fn printed(args: &[&str]) -> String {
    let mut out = Vec::new();
    run(std::iter::once("twistcar").chain(args.iter().copied()), &mut out).unwrap_or_else(|e| panic!("{}", e.message));
    String::from_utf8(out).unwrap()
}

/// The columns equal the CSV's numbers to the bit (Rust reads a shortest round-trip text back
/// exactly; serde_json's default reader may miss by an ulp, so the JSON's samples are checked
/// by count, its other parts whole), in the CSV's order.
fn columns_equal_the_printed_samples(args: &[&str]) {
    let table = simulate_columns(std::iter::once("twistcar").chain(args.iter().copied()))
        .unwrap_or_else(|e| panic!("{}", e.message));
    assert_eq!(table.values.len(), table.rows * table.names.len());
    let csv = printed(args);
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), table.names.join(","));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect()).collect();
    assert!(table.rows > 10 && table.rows == rows.len());
    for (c, name) in table.names.iter().enumerate() {
        for (r, row) in rows.iter().enumerate() {
            // The CSV writes -0 as 0.
            let value = table.values[c * table.rows + r];
            assert_eq!(if value == 0.0 { 0.0f64 } else { value }.to_bits(), row[c].to_bits(), "{name} at sample {r}");
        }
    }
    let json: serde_json::Value = serde_json::from_str(&printed(&[args, &["--format", "json"]].concat())).unwrap();
    assert_eq!(json["samples"].as_array().unwrap().len(), table.rows);
    let document: serde_json::Value = serde_json::from_str(&table.document).unwrap();
    assert_eq!(document["summary"], json["summary"]);
    assert_eq!(document["spec"], json["spec"]);
}

#[test]
fn a_model_simulations_columns_are_its_json_samples() {
    columns_equal_the_printed_samples(&[
        "simulate",
        "--model",
        "sleigh-oscillator",
        "--t-end",
        "5",
        "--amplitude",
        "0.3",
        "--dt",
        "0.25",
    ]);
}

#[test]
fn the_builtin_vehicles_columns_are_its_json_samples() {
    columns_equal_the_printed_samples(&["simulate", "--t-end", "5", "--l3", "0.6", "--dt", "0.25"]);
}

#[test]
fn sweep_rows_are_the_csvs_numbers() {
    let args = ["sweep", "--model", "sleigh-oscillator", "--axis", "mp=0.1:0.5:3", "--eps", "0.1,0.2", "--t", "0:5:6"];
    let (columns, bytes) =
        sweep_rows(std::iter::once("twistcar").chain(args)).unwrap_or_else(|e| panic!("{}", e.message));
    let csv = printed(&args);
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), columns.join(","));
    let expected: Vec<f64> = lines.flat_map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap())).collect();
    let got: Vec<f64> = bytes.chunks_exact(8).map(|b| f64::from_ne_bytes(b.try_into().unwrap())).collect();
    assert_eq!(got.len(), 3 * 2 * 6 * columns.len());
    assert_eq!(got, expected);
}

#[test]
fn the_entry_points_refuse_other_commands_and_out() {
    let refused = simulate_columns(["twistcar", "expand", "--order", "2"]).unwrap_err();
    assert_eq!((refused.code, refused.message.contains("simulate")), (2, true));
    let refused = simulate_columns(["twistcar", "simulate", "--out", "/tmp/x.csv"]).unwrap_err();
    assert!(refused.message.starts_with("--out"), "{}", refused.message);
    let refused = sweep_rows(["twistcar", "simulate"]).unwrap_err();
    assert_eq!(refused.code, 2);
    let bad = sweep_rows(["twistcar", "sweep", "--alpha", "2"]).unwrap_err();
    assert_eq!(bad.code, 2, "{}", bad.message);
}
