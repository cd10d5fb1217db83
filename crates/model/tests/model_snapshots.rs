//! The reduced equations of every shipped model, snapshot-tested: a change is a change in the
//! engine's derivation (or in a model file) and must be reviewed, never accepted blindly.

use twistcar_model::{general_text, reduce, reduce_general, reduce_general_moving, table_text, ModelFile};

fn model(name: &str) -> ModelFile {
    let path = format!("{}/../../models/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    ModelFile::parse(name, &std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn twistcar_inertia_table() {
    insta::assert_snapshot!(table_text(&reduce(&model("twistcar-inertia").to_body_frame().unwrap()).unwrap()));
}

#[test]
fn twistcar_dissipative_general_reduction() {
    insta::assert_snapshot!(general_text(&reduce_general(&model("twistcar-dissipative")).unwrap()));
}

#[test]
fn sleigh_oscillator_general_reduction() {
    insta::assert_snapshot!(general_text(&reduce_general(&model("sleigh-oscillator")).unwrap()));
}

#[test]
fn snakeboard_general_reduction_with_both_shapes_moving() {
    insta::assert_snapshot!(general_text(&reduce_general_moving(&model("snakeboard")).unwrap()));
}

#[test]
fn wheeled_snake_general_reduction_with_both_shapes_moving() {
    // Principally kinematic: no momentum variables; the body lines are its local connection.
    insta::assert_snapshot!(general_text(&reduce_general_moving(&model("wheeled-snake")).unwrap()));
}
