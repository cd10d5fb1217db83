//! `--s0 SHAPE=ANGLE`: the operating angle, naming the shape it belongs to (`--phi0 ANGLE` is
//! the same for the model's first shape, whatever its name, and stays as the short form).

use crate::expand_cmd::{expand_angle_value, ExpandAngle};
use crate::CliError;

/// The help of every `--s0`.
pub(crate) const S0_HELP: &str = "The operating angle, naming its shape: SHAPE=ANGLE, e.g. psi=pi/2 or \
    phi=symbolic (ANGLE as for --phi0). The shape must be the model's first (the others oscillate about 0); \
    --phi0 ANGLE is the same for the first shape whatever its name";

/// A parsed `--s0`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct NamedAngle {
    /// The shape named.
    pub shape: String,
    /// Its operating angle.
    pub angle: ExpandAngle,
}

/// Reads `--s0 SHAPE=ANGLE`.
pub(crate) fn named_angle_value(text: &str) -> Result<NamedAngle, String> {
    let (shape, angle) =
        text.split_once('=').ok_or_else(|| format!("give SHAPE=ANGLE, e.g. psi=pi/2 (got '{}')", text.trim()))?;
    let shape = shape.trim();
    if shape.is_empty() {
        return Err("give the shape's name before '=', e.g. psi=pi/2".into());
    }
    Ok(NamedAngle { shape: shape.to_string(), angle: expand_angle_value(angle)? })
}

/// The operating angle: `--s0`'s where given (clap refuses it beside `--phi0`), else `--phi0`'s.
pub(crate) fn operating_angle(phi0: ExpandAngle, s0: Option<&NamedAngle>) -> ExpandAngle {
    s0.map_or(phi0, |s| s.angle)
}

/// The exact operating angle of a command that takes no symbolic one (`gait`, `sweep`): `--s0`'s
/// where given, checked against the model's shapes, else `--phi0`'s.
pub(crate) fn exact_operating_angle(
    phi0: crate::expand_cmd::Phi0,
    s0: Option<&NamedAngle>,
    shapes: &[String],
) -> Result<crate::expand_cmd::Phi0, CliError> {
    check_shape(s0, shapes)?;
    match s0.map(|s| (s, s.angle)) {
        None => Ok(phi0),
        Some((_, ExpandAngle::Exact(a))) => Ok(a),
        Some((s, ExpandAngle::Symbolic)) => Err(CliError::usage(format!(
            "--s0 {}=symbolic: a symbolic operating angle is expanded by `twistcar expand`, `codegen` and `verify`; \
             here give an exact angle: 0, pi, pi/2, -pi/2 or atan2(Y, X)",
            s.shape
        ))),
    }
}

/// `--phi0 ANGLE` or `--s0 SHAPE=ANGLE`, an exact angle (the commands that take no symbolic one
/// and no other meaning for `--phi0`: `gait`, `geometry`).
#[derive(clap::Args, Debug)]
pub(crate) struct ExactAngleArgs {
    #[arg(long, default_value = "0", value_parser = crate::expand_cmd::phi0_value, value_name = "ANGLE", allow_hyphen_values = true,
          help = crate::expand_cmd::PHI0_HELP)]
    phi0: crate::expand_cmd::Phi0,
    #[arg(long, conflicts_with = "phi0", value_parser = named_angle_value, value_name = "SHAPE=ANGLE",
          allow_hyphen_values = true, help = S0_HELP)]
    s0: Option<NamedAngle>,
}

impl ExactAngleArgs {
    /// The operating angle of the first of `shapes` ([`exact_operating_angle`]).
    pub(crate) fn angle(&self, shapes: &[String]) -> Result<crate::expand_cmd::Phi0, CliError> {
        exact_operating_angle(self.phi0, self.s0.as_ref(), shapes)
    }
}

/// Checks that `--s0` names the model's first shape.
pub(crate) fn check_shape(s0: Option<&NamedAngle>, shapes: &[String]) -> Result<(), CliError> {
    match s0 {
        Some(s) if shapes.first() != Some(&s.shape) => {
            let why = if shapes.contains(&s.shape) {
                format!("only the first shape, {}, has an operating angle other than 0 here", shapes[0])
            } else {
                format!("the model's shapes are {}", shapes.join(", "))
            };
            Err(CliError::usage(format!("--s0 {}: {why}", s.shape)))
        }
        _ => Ok(()),
    }
}
