//! Table 1 as derived, snapshot-tested (text and LaTeX). A change here is a change in the
//! engine's derivation and must be reviewed, never accepted blindly.

use twistcar_model::{reduce, table_latex, table_text};

#[test]
fn table1_text() {
    insta::assert_snapshot!(table_text(&reduce(&twistcar_shipped::twistcar()).unwrap()));
}

#[test]
fn table1_latex() {
    insta::assert_snapshot!(table_latex(&reduce(&twistcar_shipped::twistcar()).unwrap()));
}
