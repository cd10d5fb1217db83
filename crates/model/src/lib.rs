//! # twistcar-model
//!
//! Models as symbolic data and their reduction. A [`BodyFrameModel`] holds the body-frame
//! constraint matrix W_b(φ), mass matrix M_b, velocity terms B_b(v_b) and forcing E of (5)–(7) as
//! expressions over the parameters and c = cos φ, s = sin φ; [`reduce`] derives, symbolically,
//! the determinant of the 6×6 matrix of (7), the permissible directions w_v, w_u, the reduced
//! equations (9)–(11) and the angle-input form (12) with τ eliminated.
//!
//! It owns: model data, functions of φ ([`ShapeFunction`], canonical modulo s² + c² = 1), the
//! reduction and Table 1. It must not know expansions, inputs, integration or code generation.
//! It knows no vehicle: the paper's twistcar is a model file like any other
//! (`models/twistcar.toml`, compiled in by `twistcar-shipped`); no formula of Table 1 is written
//! anywhere — every entry is derived.

#![warn(missing_docs)]
mod body;
mod domain;
mod file;
mod general;
mod general_table;
mod mass_check;
mod reduce;
mod shape;
mod table;

pub use body::{cross4, determinant, BodyFrameModel, InvalidEntry, VELOCITY};
pub use domain::{check_point, DomainError, OutsideDomain, ParameterDomain};
pub use file::{
    trig_names, EntryLimits, ModelFile, ModelFileError, UndeterminedTorque, WrittenEntries, ENTRY_LIMITS,
    MAX_MODEL_FILE,
};
pub use general::{
    momentum_name, reduce_general, reduce_general_moving, shape_names, GeneralReduction, GeneralReductionError,
};
pub use general_table::{display_names, general_json, general_latex, general_markdown, general_text};
pub use reduce::{reduce, ReducedEquations, ReductionError, PHIDDOT, PHIDOT, TAU, U, V};
pub use shape::{trig_reduce, trig_reduce_in, ShapeFunction, COS, SIN};
pub use table::{table_json, table_latex, table_markdown, table_text};
