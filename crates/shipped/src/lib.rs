//! # twistcar-shipped
//!
//! The vehicles shipped with the engine, as data: the model files under `models/` compiled in by
//! name ([`SHIPPED`], [`text`], [`load`]), and the paper's twistcar in body-frame form
//! ([`twistcar`]) for what reproduces the paper (its paper-check, its figures, the checked-in
//! solutions and the default vehicle of the CLI).
//!
//! It owns the files' text only, and must not hold a formula: what a vehicle is lives in its
//! model file, read by `twistcar-model` as any user's file is. The engine crates are handed a
//! model; they do not reach in here for one.
//!
//! ```
//! let twistcar = twistcar_shipped::twistcar();
//! assert_eq!(twistcar.parameters, ["alpha", "beta"]);
//! assert!(twistcar_shipped::load("sleigh-oscillator").unwrap().is_ok());
//! assert!(twistcar_shipped::load("no-such-vehicle").is_none());
//! ```

#![warn(missing_docs)]

use twistcar_model::{BodyFrameModel, ModelFile, ModelFileError};

/// (name, TOML text) of each shipped model, the default vehicle first.
pub const SHIPPED: [(&str, &str); 7] = [
    ("twistcar", include_str!("../../../models/twistcar.toml")),
    ("twistcar-inertia", include_str!("../../../models/twistcar-inertia.toml")),
    ("twistcar-dissipative", include_str!("../../../models/twistcar-dissipative.toml")),
    ("sleigh-oscillator", include_str!("../../../models/sleigh-oscillator.toml")),
    ("sleigh-drag", include_str!("../../../models/sleigh-drag.toml")),
    ("snakeboard", include_str!("../../../models/snakeboard.toml")),
    ("wheeled-snake", include_str!("../../../models/wheeled-snake.toml")),
];

/// The names of the shipped models, in [`SHIPPED`]'s order.
pub fn names() -> impl Iterator<Item = &'static str> {
    SHIPPED.iter().map(|(name, _)| *name)
}

/// The TOML text of a shipped model.
pub fn text(name: &str) -> Option<&'static str> {
    SHIPPED.iter().find(|(n, _)| *n == name).map(|(_, text)| *text)
}

/// A shipped model parsed and checked (named by its short name), `None` for a name not shipped.
pub fn load(name: &str) -> Option<Result<ModelFile, ModelFileError>> {
    text(name).map(|text| ModelFile::parse(name, text))
}

/// The paper's twistcar (`models/twistcar.toml`) in body-frame form: unit point mass at **p**,
/// constraints (5), M_b = diag(1, 1, 0, 0), the steering torque on φ.
pub fn twistcar() -> BodyFrameModel {
    // Shipped text, checked by this crate's tests: a failure here is a bug, not bad input.
    let file = load("twistcar").and_then(Result::ok).expect("models/twistcar.toml parses");
    file.to_body_frame().expect("models/twistcar.toml is of the paper's form")
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_shipped_model_parses_and_the_twistcar_is_of_the_papers_form() {
        for name in super::names() {
            let file = super::load(name).unwrap().unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(file.name, name);
        }
        let twistcar = super::twistcar();
        assert_eq!((twistcar.name.as_str(), twistcar.domains.len()), ("twistcar", 2));
        assert_eq!(super::names().next(), Some("twistcar"), "the default vehicle first");
    }
}
