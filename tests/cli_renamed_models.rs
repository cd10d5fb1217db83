//! End to end (issue 30): the engine knows no vehicle's names. Every shipped model with each
//! parameter and shape renamed (`alpha` -> `alpha_r`, `phi` -> `phi_r`) gives, name for name,
//! the results of the model as shipped: expansions at a point and symbolic (stability verdicts
//! included), reductions, simulations.

use std::path::PathBuf;

mod common;
use common::{ok, scratch, Scratch};

/// The shipped model's file with every parameter and shape renamed: its directory (removed when
/// dropped), its path, and the names.
fn renamed(model: &str) -> (Scratch, PathBuf, Vec<String>) {
    let text = std::fs::read_to_string(format!("{}/models/{model}.toml", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let list = |key: &str| -> Vec<String> {
        let line = text.lines().find(|l| l.starts_with(&format!("{key} = ["))).unwrap();
        let inside = &line[line.find('[').unwrap() + 1..line.find(']').unwrap()];
        inside.split(',').map(|n| n.trim().trim_matches('"').to_string()).collect()
    };
    let names: Vec<String> = list("parameters").into_iter().chain(list("shapes")).collect();
    let mut out = String::new();
    // Whole words only: `b` must not touch `beta`, `phi` must not touch `phidot` in prose.
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        if names.contains(word) {
            out.push_str(&format!("{word}_r"));
        } else {
            out.push_str(word);
        }
        word.clear();
    };
    for c in text.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
            out.push(c);
        }
    }
    flush(&mut word, &mut out);
    let dir = scratch("renamed");
    let path = dir.join(format!("{model}.toml"));
    std::fs::write(&path, out).unwrap();
    (dir, path, names)
}

/// `text` with every `NAME_r` of `names` back to `NAME` (and the renamed file's path to the
/// shipped model's name).
fn back(text: &str, names: &[String], path: &str, model: &str) -> String {
    let mut t = text.replace(path, model);
    for n in names {
        t = t.replace(&format!("{n}_r"), n);
    }
    t
}

/// The command's output for the shipped model and for the renamed one (names restored); `at`
/// is written with the shipped names and renamed for the copy.
fn same_under_renaming(model: &str, command: &[&str], at: Option<&str>) {
    let (_dir, path, names) = renamed(model);
    let p = path.to_str().unwrap();
    let run = |m: &str, point: Option<String>| {
        let mut args: Vec<String> = command.iter().map(|s| s.to_string()).collect();
        args.extend(["--model".to_string(), m.to_string()]);
        if let Some(point) = point {
            args.extend(["--at".to_string(), point]);
        }
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        ok(&refs)
    };
    let rename_point = |a: &str| {
        a.split(',')
            .map(|e| {
                let (n, v) = e.split_once('=').unwrap();
                if names.iter().any(|m| m == n) {
                    format!("{n}_r={v}")
                } else {
                    e.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join(",")
    };
    let shipped = run(model, at.map(String::from));
    let copy = run(p, at.map(rename_point));
    assert_eq!(back(&copy, &names, p, model), shipped, "{model}: {command:?}");
}

#[test]
fn the_twistcar_renamed_expands_and_judges_stability_alike() {
    same_under_renaming("twistcar", &["expand", "--input", "torque", "--order", "2"], None);
    same_under_renaming("twistcar", &["expand", "--input", "torque", "--order", "3"], Some("alpha=1/5,beta=1/2,v0=1"));
    same_under_renaming("twistcar", &["expand", "--input", "torque", "--phi0", "pi", "--order", "2"], None);
    same_under_renaming("twistcar", &["expand", "--order", "4", "--format", "json"], Some("alpha=3/10,beta=1/2,v0=1"));
    same_under_renaming("twistcar", &["reduce", "--format", "json"], None);
}

#[test]
fn the_other_shipped_models_renamed_give_the_same_results() {
    // JSON: the text header still calls a shape named phi "the steering angle" (its wording
    // for the paper's vehicle), and every other shape "the driven shape".
    same_under_renaming(
        "twistcar-inertia",
        &["expand", "--order", "3", "--format", "json"],
        Some("alpha=1/5,beta=1/2,ib=1/20,mu=1/10,jf=1/200,v0=1"),
    );
    same_under_renaming("twistcar-dissipative", &["expand", "--order", "2", "--format", "json"], Some("vx0=0"));
    same_under_renaming("sleigh-oscillator", &["expand", "--order", "3"], Some("ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=0"));
    same_under_renaming("sleigh-oscillator", &["reduce"], None);
    same_under_renaming("snakeboard", &["reduce"], None);
    // A principally kinematic vehicle: its connection, and a gait of both joints.
    same_under_renaming("wheeled-snake", &["reduce", "--format", "json"], None);
    // Three transient rates mu1, mu2, mu3 (the sleigh with drag, a torque from rest).
    same_under_renaming(
        "sleigh-drag",
        &["expand", "--input", "torque", "--mode", "full", "--order", "2", "--format", "json"],
        Some("ib=1/12,mp=1/4,b=1/2,r=1/4,cx=1/2,cw=5/2,c=1/5,vx0=0"),
    );
    same_under_renaming(
        "sleigh-oscillator",
        &["simulate", "--t-end", "2", "--format", "json", "--at-times", "1,2"],
        None,
    );
}

#[test]
fn a_model_file_point_outside_its_domains_is_refused() {
    common::refused(
        &["expand", "--model", "twistcar", "--order", "2", "--at", "alpha=2,beta=1/2,v0=1"],
        "alpha = 2 is outside the model's domain: need 0 < alpha < 1",
    );
    let (_dir, path, _) = renamed("twistcar");
    common::refused(
        &["expand", "--model", path.to_str().unwrap(), "--order", "2", "--at", "alpha_r=1,beta_r=1/2,v0=1"],
        "alpha_r = 1 is outside the model's domain: need 0 < alpha_r < 1",
    );
}
