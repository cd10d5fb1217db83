//! Table 1 as derived, snapshot-tested (text and LaTeX). A change here is a change in the
//! engine's derivation and must be reviewed, never accepted blindly.

use twistcar_model::{reduce, table_latex, table_text, BodyFrameModel};

#[test]
fn table1_text() {
    insta::assert_snapshot!(table_text(&reduce(&BodyFrameModel::twistcar()).unwrap()));
}

#[test]
fn table1_latex() {
    insta::assert_snapshot!(table_latex(&reduce(&BodyFrameModel::twistcar()).unwrap()));
}
