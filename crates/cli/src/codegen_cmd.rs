//! `twistcar codegen`: emit the coefficient functions, or check checked-in generated files.

use crate::expand_cmd::{ExpandAngle, ExpansionKind, InputKind, Limits, ModeArg, Phi0};
use crate::CliError;
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::PathBuf;
use twistcar_codegen::{generate, Input, Lang, ModelSource, Source, SOLUTIONS_COMMAND, SOLUTIONS_DIR};

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum LangArg {
    /// A std-only Rust module.
    Rust,
    /// A C99 header (needs <math.h>).
    C,
    /// A plain-Python module (floats or NumPy arrays).
    Python,
    /// A LaTeX coefficient table (amsmath).
    Latex,
    /// A Markdown coefficient table.
    Markdown,
}

/// Flags of `twistcar codegen`.
#[derive(Args, Debug)]
pub struct CodegenArgs {
    /// Regenerate (or with --check, compare) the modules checked into crates/solutions.
    #[arg(long, conflicts_with_all = ["lang", "input", "mode", "phi0", "s0", "order", "model", "at", "gait", "torque"])]
    solutions: bool,
    /// The vehicle: a shipped model (twistcar, twistcar-inertia, twistcar-dissipative,
    /// sleigh-oscillator, sleigh-drag, snakeboard, wheeled-snake) or a model file (docs/models.md). The module's arguments are the model's
    /// parameters and its initial speed (v0 for models of the paper's form, else vx0), except
    /// those --at fixes; it is named after the model, e.g. twistcar_inertia_angle.
    #[arg(long, value_name = "NAME|PATH")]
    model: Option<String>,
    /// With --model: values fixed before generating, NAME=P/Q,... (a damped model's base motion
    /// is rest: vx0=0).
    #[arg(long, value_name = "NAME=VALUE,...")]
    at: Option<String>,
    /// The driven shape's motion, the syntax of `expand --gait` ("phi = sin(t) + 1/3*sin(3*t)"):
    /// the module holds that gait's series (the twistcar's file unless --model is given; its
    /// speed argument is then vx0). Repeat it to drive several shapes, one gait each. The module
    /// is named ..._gait.
    /// `@PATH` reads them from a file: one `SHAPE = G(t)` per line, `#` starting a comment.
    #[arg(long, value_name = "SHAPE = G(t)|@PATH")]
    gait: Vec<String>,
    /// With --input torque: a torque's waveform on a shape, tau = eps*g(t), the syntax of
    /// `expand --torque`; repeat it for torques on several shapes (the shapes without one held).
    /// Through the general reduction (the twistcar's file unless --model is given; speed vx0);
    /// the module is named ..._torque_gait.
    /// `@PATH` reads them from a file: one `SHAPE = G(t)` per line, `#` starting a comment.
    #[arg(long, value_name = "SHAPE = G(t)|@PATH")]
    torque: Vec<String>,
    /// Output language.
    #[arg(long, value_enum)]
    lang: Option<LangArg>,
    /// Which expansion: the angle input or the torque input.
    #[arg(long, value_enum)]
    input: Option<InputKind>,
    /// Torque input only: the steady (transient-free) series, or the full series from rest whose
    /// terms carry exp((a mu1 + b mu2) t) [default: steady].
    #[arg(long, value_enum)]
    mode: Option<ModeArg>,
    #[arg(long, value_parser = crate::expand_cmd::expand_angle_value, value_name = "ANGLE", allow_hyphen_values = true, help = crate::expand_cmd::EXPAND_PHI0_HELP)]
    phi0: Option<ExpandAngle>,
    #[arg(long, conflicts_with = "phi0", value_parser = crate::s0_arg::named_angle_value, value_name = "SHAPE=ANGLE",
          allow_hyphen_values = true, help = crate::s0_arg::S0_HELP)]
    s0: Option<crate::s0_arg::NamedAngle>,
    #[arg(long, value_parser = crate::whole_number, help = crate::expand_cmd::order_ranges_help(
        "Expansion order",
        crate::expand_cmd::Limits::TorqueFullCode,
        false,
        "; a note on stderr says when an order will take long",
    ))]
    order: Option<usize>,
    /// Output directory (default: crates/solutions/src with --solutions, else the current directory).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Regenerate in memory and fail, naming each file, where a file in the output directory differs.
    #[arg(long)]
    check: bool,
}

/// crates/solutions/src of the twistcar workspace that holds the current directory (found by
/// walking up to a Cargo.toml beside crates/solutions), or a refusal: never the tree the binary
/// was built in, which may be another clone, or gone.
fn solutions_dir() -> Result<PathBuf, CliError> {
    let cwd =
        std::env::current_dir().map_err(|e| CliError::failed(format!("--solutions: no current directory: {e}")))?;
    let is_workspace = |dir: &std::path::Path| {
        let manifest = dir.join("crates/solutions/Cargo.toml");
        dir.join("Cargo.toml").is_file()
            && dir.join(SOLUTIONS_DIR).is_dir()
            && twistcar_files::read_input(&manifest, 1 << 16).is_ok_and(|t| t.contains("name = \"twistcar-solutions\""))
    };
    match cwd.ancestors().find(|d| is_workspace(d)) {
        Some(root) => Ok(root.join(SOLUTIONS_DIR)),
        None => Err(CliError::usage(format!(
            "--solutions: {} is not inside a twistcar workspace (no crates/solutions above it); \
             run it from a clone of the repository or give --out DIR",
            cwd.display()
        ))),
    }
}

fn lang(l: LangArg) -> Lang {
    match l {
        LangArg::Rust => Lang::Rust,
        LangArg::C => Lang::C,
        LangArg::Python => Lang::Python,
        LangArg::Latex => Lang::Latex,
        LangArg::Markdown => Lang::Markdown,
    }
}

/// `twistcar codegen`.
pub fn codegen(args: &CodegenArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let failed = |e: &dyn std::fmt::Display| CliError::failed(e.to_string());
    let (files, dir) = if args.solutions {
        let dir = match &args.out {
            Some(d) => d.clone(),
            None => solutions_dir()?,
        };
        (twistcar_codegen::solutions(&crate::expand_cmd::reduced_twistcar()?).map_err(|e| failed(&e))?, dir)
    } else {
        let l = args.lang.ok_or_else(|| {
            CliError::usage("--lang is required (rust, c, python, latex, markdown), or give --solutions")
        })?;
        let input = args.input.unwrap_or(InputKind::Angle);
        let phi0 = args.phi0.or(args.s0.as_ref().map(|s| s.angle)).unwrap_or(ExpandAngle::Exact(Phi0::ZERO));
        let order = args.order.unwrap_or(4);
        let waveform_given = !args.gait.is_empty() || !args.torque.is_empty();
        if args.at.is_some() && args.model.is_none() && !waveform_given && phi0.is_straight() {
            return Err(CliError::usage(
                "--at fixes values of a model's module: give --model (or --gait, or a --phi0 other than 0 and pi)",
            ));
        }
        // A gait, or an operating angle other than 0 and pi, takes a model file (the twistcar's by default).
        if let Some(m) = crate::gait_arg::model_for(args.model.as_deref(), waveform_given || !phi0.is_straight()) {
            let dir = args.out.clone().unwrap_or_else(|| PathBuf::from("."));
            let file = model_module(args, m, lang(l), input, phi0, order, &dir)?;
            return finish(args, &[file], &dir, out);
        }
        let (limits, kind) = match (input, args.mode) {
            (InputKind::Angle, None) => (Limits::Expansion(ExpansionKind::Angle), Input::Angle),
            (InputKind::Angle, Some(_)) => {
                return Err(CliError::usage(
                    "--mode applies to --input torque only (the angle input has no transients)",
                ))
            }
            (InputKind::Torque, None | Some(ModeArg::Steady)) => {
                (Limits::Expansion(ExpansionKind::TorqueSteady), Input::TorqueSteady)
            }
            (InputKind::Torque, Some(ModeArg::Full)) => (Limits::TorqueFullCode, Input::TorqueFull),
        };
        // The built-in twistcar's one shape is phi.
        crate::s0_arg::check_shape(args.s0.as_ref(), &["phi".to_string()])?;
        let configuration = crate::expand_cmd::configuration(phi0.exact(), "codegen emits series")?;
        let dir = args.out.clone().unwrap_or_else(|| PathBuf::from("."));
        crate::expand_cmd::check_order(limits, order)?;
        let command = format!(
            "twistcar codegen --lang {} --input {}{} --phi0 {} --order {order} --out {}",
            lang(l).name(),
            if input == InputKind::Angle { "angle" } else { "torque" },
            if kind == Input::TorqueFull { " --mode full" } else { "" },
            configuration.phi0_name(),
            dir.display()
        );
        let source = Source { input: kind, configuration, order };
        let twistcar = crate::expand_cmd::reduced_twistcar()?;
        (vec![generate(lang(l), &twistcar, &source, &command).map_err(|e| failed(&e))?], dir)
    };
    finish(args, &files, &dir, out)
}

/// A model's module: its expansion with the model's parameters as the arguments.
fn model_module(
    args: &CodegenArgs,
    model: &str,
    l: Lang,
    input: InputKind,
    operating_angle: ExpandAngle,
    order: usize,
    dir: &std::path::Path,
) -> Result<twistcar_codegen::GeneratedFile, CliError> {
    let torque = input == InputKind::Torque;
    if torque && !args.gait.is_empty() {
        return Err(CliError::usage("--gait is a shape motion: it applies to --input angle"));
    }
    if !torque && !args.torque.is_empty() {
        return Err(CliError::usage("--torque is the torque input's waveform: give --input torque"));
    }
    let file = crate::model_arg::load_model(model)?;
    crate::s0_arg::check_shape(args.s0.as_ref(), &file.shapes)?;
    let gaits = crate::gait_arg::parse_gaits(&args.gait, &file.shapes)?;
    let torques = crate::gait_arg::parse_torques(&args.torque, &file.shapes)?;
    let mut source = ModelSource {
        model: &file,
        operating_angle,
        order,
        full: args.mode == Some(ModeArg::Full),
        point: Default::default(),
        gaits: gaits.clone(),
        torque,
        torques: torques.clone(),
    };
    let speed = source.speed_name();
    if let Some(a) = &args.at {
        let symbolic = (operating_angle == ExpandAngle::Symbolic).then_some(twistcar_perturb::HALF_ANGLE_TANGENT);
        // The paper's reduction also takes the forward speed vx0 (converted once to its v0).
        let forward = (speed == twistcar_perturb::V0).then_some(twistcar_perturb::VX0);
        let names: Vec<&str> =
            file.parameters.iter().map(String::as_str).chain([speed]).chain(symbolic).chain(forward).collect();
        source.point = crate::point::model_point("at", a, &names, &file)?;
    }
    if source.paper_form() && source.full && !torque {
        return Err(CliError::usage(format!(
            "--mode full: {} has no damping, so its angle-input series have no transients (omit --mode)",
            file.name
        )));
    }
    let whole = file.parameters.iter().all(|p| source.point.contains_key(p));
    let two_momenta = !source.paper_form() && twistcar_model::reduce_general(&file).is_ok_and(|r| r.free.len() > 1);
    crate::expand_cmd::check_order(
        match (torque, source.paper_form(), whole) {
            (true, true, _) if source.full => Limits::TorqueFullCode,
            (true, true, _) => Limits::Expansion(ExpansionKind::TorqueSteady),
            (true, false, true) => Limits::Expansion(ExpansionKind::GeneralTorqueAtPoint),
            (true, false, false) => Limits::Expansion(ExpansionKind::GeneralTorqueSymbolic),
            (false, _, _)
                if operating_angle == ExpandAngle::Symbolic
                    && !source.point.contains_key(twistcar_perturb::HALF_ANGLE_TANGENT) =>
            {
                Limits::Expansion(ExpansionKind::SymbolicAngle)
            }
            (false, _, false) if two_momenta => Limits::TwoMomentaCode,
            (false, _, _) => Limits::Expansion(ExpansionKind::Angle),
        },
        order,
    )?;
    let mut command = format!(
        "twistcar codegen --model {model} --lang {}{} --phi0 {} --order {order}",
        l.name(),
        if torque { " --input torque" } else { "" },
        // atan2(4, 3) holds a space and parentheses: quoted so that the command runs as printed.
        match operating_angle {
            ExpandAngle::Exact(a) if !a.is_straight() => format!("\"{a}\""),
            a => a.to_string(),
        }
    );
    if source.full {
        command.push_str(" --mode full");
    }
    if let Some(a) = &args.at {
        command.push_str(&format!(" --at {a}"));
    }
    for g in &gaits {
        command.push_str(&format!(" --gait \"{g}\""));
    }
    for g in &torques {
        command.push_str(&format!(" --torque \"{g}\""));
    }
    command.push_str(&format!(" --out {}", dir.display()));
    let module = source.module(&command).map_err(|e| CliError::usage(e.to_string()))?;
    Ok(twistcar_codegen::emit(l, &module))
}

/// Writes the files, or with --check compares them.
fn finish(
    args: &CodegenArgs,
    files: &[twistcar_codegen::GeneratedFile],
    dir: &std::path::Path,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let failed = |e: &dyn std::fmt::Display| CliError::failed(e.to_string());
    if args.check {
        let drift = twistcar_codegen::check(dir, files);
        if !drift.is_empty() {
            let hint = if args.solutions { format!("; regenerate with `{SOLUTIONS_COMMAND}`") } else { String::new() };
            return Err(CliError::failed(format!("{}{hint}", drift.join("; "))));
        }
        let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
        return writeln!(out, "up to date: {} in {}", names.join(", "), dir.display()).map_err(|e| failed(&e));
    }
    let mut unchanged = Vec::new();
    for f in files {
        let (path, changed) = twistcar_codegen::write_atomic(dir, f).map_err(CliError::write)?;
        if changed {
            writeln!(out, "wrote {} ({} bytes)", path.display(), f.contents.len()).map_err(|e| failed(&e))?;
        } else {
            unchanged.push(f.name.as_str());
        }
    }
    if !unchanged.is_empty() {
        writeln!(out, "unchanged (left untouched): {} in {}", unchanged.join(", "), dir.display())
            .map_err(|e| failed(&e))?;
    }
    Ok(())
}
