//! `twistcar reduce` and `twistcar expand`.

use crate::CliError;
use clap::{Args, ValueEnum};
use std::collections::HashMap;
use std::io::Write;
use twistcar_algebra::{
    map_on_all_cores, rational_function_latex, EpsSeries, PoissonSeries, Rate, Rational, RationalFunction, Ring,
};
use twistcar_model::{table_json, table_latex, table_markdown, table_text, ReducedEquations};
use twistcar_perturb::{
    at_point, series_latex, series_terms, series_text, AngleExpansion, Configuration, Linearization, OperatingAngle,
    Problem, Series, Solution, TorqueMode,
};

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum TableFormat {
    Text,
    Latex,
    Markdown,
    Json,
}

/// Flags of `twistcar reduce`.
#[derive(Args, Debug)]
pub struct ReduceArgs {
    /// Output format.
    #[arg(long, value_enum, default_value_t = TableFormat::Text)]
    format: TableFormat,
    /// The vehicle: a shipped model (twistcar, twistcar-inertia, twistcar-dissipative, sleigh-oscillator, sleigh-drag, snakeboard, wheeled-snake) or a model
    /// file (docs/models.md) [default: twistcar, the shipped models/twistcar.toml].
    #[arg(long, value_name = "NAME|PATH")]
    model: Option<String>,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum InputKind {
    /// φ(t) = φ0 + ε sin t.
    Angle,
    /// τ(t) = ε sin t.
    Torque,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModeArg {
    /// Transient-free particular solution at each order (the paper's convention).
    Steady,
    /// The solution with the initial conditions, transients c·t^j·e^{μt}·trig(nt) included (rates
    /// irrational at a point: exact in Q(sqrt(D)), JSON sqrt_discriminant; complex: written as
    /// e^{σt}·cos(ωt), e^{σt}·sin(ωt), JSON complex_rates and real_forms).
    Full,
}

impl ModeArg {
    /// The engine's mode.
    pub(crate) fn torque_mode(self) -> TorqueMode {
        match self {
            Self::Steady => TorqueMode::Steady,
            Self::Full => TorqueMode::Full,
        }
    }
}

/// `--phi0`: the driven shape's operating angle.
pub type Phi0 = OperatingAngle;

/// The help of every `--phi0` that takes any operating angle.
pub(crate) const PHI0_HELP: &str = "Operating angle of the (first) shape: 0 (the twistcar), pi (the roller racer), or \
    any angle whose cosine and sine are rational: pi/2, -pi/2, atan2(Y, X) (e.g. atan2(4, 3)). Away from 0 and pi \
    the locked vehicle turns: the model file's general reduction expands about that circular motion (from vx(0) = vx0)";

/// Reads `--phi0` (see [`OperatingAngle::parse`]).
pub(crate) fn phi0_value(text: &str) -> Result<Phi0, String> {
    if text.trim() == SYMBOLIC {
        return Err("a symbolic operating angle is expanded by `twistcar expand --phi0 symbolic` (series in \
                    T0 = tan(phi0/2)), `twistcar codegen --phi0 symbolic` (coefficients taking T0) and `twistcar verify \
                    --phi0 symbolic` (at points naming T0); here give an exact angle: 0, pi, pi/2, -pi/2 or atan2(Y, X)"
            .into());
    }
    OperatingAngle::parse(text).map_err(|e| e.to_string())
}

/// `expand --phi0`: an exact operating angle, or `symbolic`: series in T0 = tan(phi0/2).
pub(crate) use twistcar_perturb::ExpansionAngle as ExpandAngle;

/// The `--phi0` value of a symbolic operating angle.
const SYMBOLIC: &str = twistcar_perturb::ExpansionAngle::SYMBOLIC;

/// Reads `expand --phi0`: [`phi0_value`], or `symbolic`.
pub(crate) fn expand_angle_value(text: &str) -> Result<ExpandAngle, String> {
    if text.trim() == SYMBOLIC {
        Ok(ExpandAngle::Symbolic)
    } else {
        OperatingAngle::parse(text).map(ExpandAngle::Exact).map_err(|e| e.to_string())
    }
}

pub(crate) const EXPAND_PHI0_HELP: &str =
    "Operating angle of the (first) shape: 0 (the twistcar), pi (the roller racer), any \
    angle whose cosine and sine are rational (pi/2, -pi/2, atan2(Y, X), e.g. atan2(4, 3)), or `symbolic`: the series \
    as exact functions of T0 = tan(phi0/2) (cos phi0 = (1 - T0^2)/(1 + T0^2), sin phi0 = 2 T0/(1 + T0^2); every angle \
    but pi, irrational ones too; --at may give T0). Away from 0 and pi the locked vehicle turns: the model file's \
    general reduction expands about that circular motion (from vx(0) = vx0)";

/// Flags of `twistcar expand`.
#[derive(Args, Debug)]
pub struct ExpandArgs {
    /// Which input is expanded.
    #[arg(long, value_enum, default_value_t = InputKind::Angle)]
    input: InputKind,
    /// Torque input only: which solution is kept at each order.
    #[arg(long, value_enum, default_value_t = ModeArg::Steady)]
    mode: ModeArg,
    #[arg(long, default_value = "0", value_parser = expand_angle_value, value_name = "ANGLE", allow_hyphen_values = true, help = EXPAND_PHI0_HELP)]
    phi0: ExpandAngle,
    #[arg(long, conflicts_with = "phi0", value_parser = crate::s0_arg::named_angle_value, value_name = "SHAPE=ANGLE",
          allow_hyphen_values = true, help = crate::s0_arg::S0_HELP)]
    s0: Option<crate::s0_arg::NamedAngle>,
    #[arg(long, default_value_t = 4, value_parser = crate::whole_number,
          help = order_ranges_help("Keep every term through ε^ORDER", Limits::Expansion(ExpansionKind::TorqueFull), true, ""))]
    order: usize,
    /// Output format. Text and JSON say where a symbolic result does not hold (`# conditions:`,
    /// `"conditions": [{"denominator_factor", "vanishes"}]`: the factors of its denominators that
    /// vanish inside the parameters' domains or at a speed 0, such as vx0 = 0 or alpha - beta = 0)
    /// and whether the series are the transient-free solution of a problem with transients
    /// (`# steady:`, `"transient_free": true`, and how: `"steady_convention"`: "settled", the
    /// motion a start from the base state settles into; "neutral_start", each order from the
    /// steady ones below, its neutral parts starting at 0 — docs/models.md, the steady convention).
    #[arg(long, value_enum, default_value_t = TableFormat::Text)]
    format: TableFormat,
    /// Evaluate the coefficients exactly at a parameter point, e.g. alpha=1/5,beta=1/2,v0=3 (the torque
    /// input is then expanded with exact constants: the full series to order 8 in seconds, where the
    /// symbolic one takes about 15 s at order 5). For a --model (or --gait) the point may leave names
    /// out: they stay symbolic (--at vx0=0 expands a damped model from rest in its parameters).
    #[arg(long, value_name = "alpha=P/Q,beta=P/Q,v0=P/Q")]
    at: Option<String>,
    /// The vehicle: a shipped model (twistcar, twistcar-inertia, twistcar-dissipative, sleigh-oscillator, sleigh-drag, snakeboard, wheeled-snake) or a model
    /// file (docs/models.md); angle or torque input on its first shape, or --gait on any shapes
    /// [default: twistcar, the shipped models/twistcar.toml].
    #[arg(long, value_name = "NAME|PATH")]
    model: Option<String>,
    /// The driven shape's motion s = s0 + eps*g(t), g any trig polynomial in t with exact
    /// coefficients: "phi = sin(t) + 1/3*sin(3*t)", "phi = cos(2*t)/2 - 0.25*sin(t)",
    /// "phi = sin(t)^3" [default: "SHAPE = sin(t)"]. Expanded through the general reduction, so a
    /// point names vx0 (the initial forward speed), also for the twistcar. Repeat it to drive
    /// several shapes, one gait each ("psi = sin(t)" "phi = cos(t)"); the first shape oscillates
    /// about --phi0, the others about 0, and shapes without a gait are held there.
    /// `@PATH` reads them from a file: one `SHAPE = G(t)` per line, `#` starting a comment.
    #[arg(long, value_name = "SHAPE = G(t)|@PATH")]
    gait: Vec<String>,
    /// With --input torque: a torque's waveform on a shape, tau = eps*g(t), in the --gait syntax
    /// ("phi = sin(t) + 1/3*sin(3*t)"; "phi = square(7)" is the square wave through harmonic 7,
    /// its truncation reported) [default: sin(t) on the first shape]. Repeat it for torques on
    /// several shapes, one each ("psi = cos(t)" "phi = sin(t)"); shapes without one are held at
    /// their operating angle. Expanded through the general reduction, so a point names vx0, also
    /// for the twistcar.
    /// `@PATH` reads them from a file: one `SHAPE = G(t)` per line, `#` starting a comment.
    #[arg(long, value_name = "SHAPE = G(t)|@PATH")]
    torque: Vec<String>,
    /// Initial values of the free velocities other than vx (vx(0) is vx0), and under --input torque
    /// of the shape's rate, each an exact polynomial in eps: "thetadot=eps/3" starts the sleigh
    /// turning at eps/3 (the simulation's --initial thetadot=<that number>). An eps^0 part moves
    /// the base state, which must stay a relative equilibrium (checked); the eps^k part is the
    /// start of order k. Expanded through the general reduction, so a point names vx0.
    #[arg(long, value_name = "NAME=POLY(eps),...", allow_hyphen_values = true)]
    initial: Option<String>,
}

fn write(out: &mut dyn Write, text: &str) -> Result<(), CliError> {
    out.write_all(text.as_bytes()).map_err(|e| CliError::failed(e.to_string()))
}

/// The default vehicle's reduction: the shipped `models/twistcar.toml`, reduced.
pub(crate) fn reduced_twistcar() -> Result<ReducedEquations, CliError> {
    crate::model_arg::reduced(&crate::model_arg::load_model("twistcar")?)
}

/// `twistcar reduce`.
pub fn reduce_cmd(args: &ReduceArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let (r, b_note) = match &args.model {
        None => (reduced_twistcar()?, None),
        Some(m) => {
            let file = crate::model_arg::load_model(m)?;
            let sine_about_zero = ExpandAngle::Exact(OperatingAngle::ZERO);
            if twistcar_perturb::Route::of(&file, &[], sine_about_zero, &twistcar_perturb::InitialValues::none())
                == twistcar_perturb::Route::General
            {
                // Not of the paper's form: the general reduction, driven by the first shape, with
                // every shape moving where there are several (as gaits drive them).
                let g = if file.shapes.len() > 1 {
                    twistcar_model::reduce_general_moving(&file)
                } else {
                    twistcar_model::reduce_general(&file)
                }
                .map_err(|e| CliError::usage(e.to_string()))?;
                let text = match args.format {
                    TableFormat::Text => twistcar_model::general_text(&g),
                    TableFormat::Latex => twistcar_model::general_latex(&g),
                    TableFormat::Markdown => twistcar_model::general_markdown(&g),
                    TableFormat::Json => format!(
                        "{}\n",
                        serde_json::to_string_pretty(&twistcar_model::general_json(&g)).unwrap_or_default()
                    ),
                };
                return write(out, &text);
            }
            let note = match file.velocity_terms_used().1 {
                None => "velocity terms B: derived from the mass matrix",
                Some(true) => "velocity terms B: as given in the file, equal to those derived from the mass matrix",
                Some(false) => {
                    "velocity terms B: as given in the file, DIFFERENT from those derived from the mass matrix"
                }
            };
            (crate::model_arg::reduced(&file)?, Some(note))
        }
    };
    let text = match args.format {
        TableFormat::Text => table_text(&r) + &b_note.map(|n| format!("{n}\n")).unwrap_or_default(),
        TableFormat::Latex => table_latex(&r),
        TableFormat::Markdown => table_markdown(&r) + &b_note.map(|n| format!("\n{n}\n")).unwrap_or_default(),
        TableFormat::Json => {
            let mut doc = table_json(&r);
            if let Some(n) = b_note {
                doc["velocity_terms"] = serde_json::Value::String(n.trim_start_matches("velocity terms B: ").into());
            }
            format!("{}\n", serde_json::to_string_pretty(&doc).expect("json"))
        }
    };
    write(out, &text)
}

/// The paper's configuration at `--phi0` 0 or pi; `what` (the command or input) refused elsewhere.
pub(crate) fn configuration(p: Phi0, what: &str) -> Result<Configuration, CliError> {
    p.configuration().ok_or_else(|| {
        CliError::usage(format!(
            "--phi0 {p}: {what} about phi0 = 0 or pi only; other operating angles are expanded through a model \
             file's general reduction (twistcar expand --model twistcar --phi0 {p}, angle input)"
        ))
    })
}

/// The engine's cost class of a planned expansion ([`twistcar_perturb::Plan::kind`]).
pub(crate) use twistcar_perturb::ExpansionKind;

/// What an order is checked against: an expansion's kind, or the symbolic full torque series as
/// generated code (whose source, not its expansion, is the limit).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum Limits {
    /// An expansion of this kind.
    Expansion(ExpansionKind),
    /// The symbolic full torque series as generated code.
    TorqueFullCode,
    /// A symbolic expansion with two momentum variables as generated code.
    TwoMomentaCode,
}

impl From<ExpansionKind> for Limits {
    fn from(kind: ExpansionKind) -> Self {
        Self::Expansion(kind)
    }
}

/// What finishes here for `kind`: the largest order allowed, the order above which a note says
/// it is slow, and that note (times measured on this 2-core machine, docs/performance.md).
fn order_limits(kind: Limits) -> (usize, usize, &'static str) {
    match kind {
        // Order 24 0.9-1.7 s, 30 4.5-5.2 s, 40 24-25 s (twenty-sixth session, the functions
        // multiplied by v as pieces and v² squared: order 40 51 s before, same sitting); thirty-fourth
        // session (fractions summed in one dense raised sum): 0.77 s, 2.3 s, 12.5 s.
        Limits::Expansion(ExpansionKind::Angle) => {
            (40, 24, "order 24 takes about 0.8 s to expand and print, order 30 about 2.5 s, order 40 about 12 s")
        }
        // Measured at alpha = 3/11, beta = 5/13, v0 = 7/4 (twenty-third session, in numbers over a base
        // of denominator integers): order 24 0.048 s, 36 0.17 s, 40 0.24 s end to end (0.08 s, 0.22 s,
        // 0.28 s by images modulo word primes before; docs/performance.md); thirty-fourth session 0.10 s
        // and 0.12 s.
        Limits::Expansion(ExpansionKind::AngleAtParameters) => {
            (40, 36, "at a parameter point order 36 takes about 0.1 s to expand and print, order 40 about 0.12 s")
        }
        // Order 6 1.5 s, 7 6.0 s, 8 18.8 s and 1.3 GB (twenty-fifth session, sums taken together and
        // w = p_u u + p_uv v kept from step to step: order 8 27 s before, same sitting); thirty-fourth
        // session (fractions summed in one dense raised sum): 0.82 s, 3.2 s, 8.3-8.5 s and 1.3 GB.
        Limits::Expansion(ExpansionKind::TorqueSteady) => (
            8,
            5,
            "order 6 takes about 0.8 s, order 7 about 3 s, order 8 about 8 s and 1.3 GB; \
             --at alpha=..,beta=..,v0=.. expands at a point in seconds",
        ),
        // Order 5 took 18-30 s and 1.6 GB end to end, order 6 2 min 17 s - 3 min and 4.9-5.1 GB (docs/performance-history.md,
        // twelfth and thirteenth sessions); thirty-fourth session (fractions summed in one dense raised
        // sum): 14.4-15.3 s and 1.9 GB, 60.5-61.5 s and 5.6 GB. Order 7 was not run: past 6, expanding at
        // a point is the way.
        Limits::Expansion(ExpansionKind::TorqueFull) => (
            6,
            4,
            "the symbolic full series takes about 15 s and 1.9 GB at order 5, about a minute and 5.6 GB at order 6; \
             --at alpha=..,beta=..,v0=.. expands at a point in seconds",
        ),
        // Its order-5 coefficients are 48 MB as JSON: too much source to compile.
        Limits::TorqueFullCode => (
            4,
            4,
            "the symbolic full series is 48 MB as JSON at order 5, too much source to compile; \
             expand --at alpha=..,beta=..,v0=.. gives it at a point",
        ),
        // Measured at alpha = 3/11, beta = 5/13, v0 = 7/4 (twenty-third session, in numbers over a base
        // of denominator integers; `python3 benches/slow_notes.py`): steady 0.04 s at order 10, 0.10 s
        // at 12; full 0.29 s at 8, 1.7 s at 10, 7.2 s at 12 (0.6 s, 1.5 s; 3 s, 19 s, 106 s before);
        // twenty-fifth session: full 1.27 s at 10, 5.3 s at 12 (w kept from step to step); thirty-first
        // session (the numbers on both cores): steady 0.04 s at 10, 0.06 s at 12; full 0.21 s at 8,
        // 0.66-0.81 s at 10, 3.7 s at 12.
        Limits::Expansion(ExpansionKind::TorqueAtPoint) => (
            12,
            8,
            "at a point the steady series takes about 0.04 s at order 10 and 0.06 s at 12, the full one about 0.2 s \
             at order 8, 0.8 s at 10 and 4 s at 12",
        ),
        // The sleigh's symbolic order 3 takes 0.8 s printed, order 4 about 3 s and 0.23 GB, order 5 71-82 s
        // and 2.4 GB (twenty-ninth session, sparse products summed slice by slice and exact division by
        // a heap of the divisor's terms: 8 min and 3.2 GB before; twenty-eighth session, θ's constants from the
        // momenta's equation: 16 min and 4.0 GB before that; twenty-fourth session, with five-variable monomials packed into machine words: 2.0 s,
        // 14.6 s and 0.4 GB before, and order 5 killed at 9 min 44 s and 24 GB); at a point order 8 takes
        // 0.03 s, order 12 0.21 s in numbers over a base of denominator integers
        // (`python3 benches/slow_notes.py`). Thirty-first session (the body velocities order by order
        // from the momenta's products): order 4 1.3-1.5 s, order 5 53-71 s (the same binary in two
        // sittings) and 2.6 GB; at a point order 12 0.11-0.13 s.
        Limits::Expansion(ExpansionKind::GeneralSymbolicTwoMomenta) => (
            5,
            3,
            "order 4 symbolic takes about 1.5 s for a vehicle with two momentum variables (order 3 under a second), \
             order 5 about a minute and 2.6 GB; --at NAME=VALUE,... (every parameter, and vx0) expands at a point \
             in under a second",
        ),
        // Its order-4 module is 15 MB of Rust (19 s to generate): too much source to compile.
        Limits::TwoMomentaCode => (
            3,
            2,
            "order 3 symbolic takes about 0.5 s through codegen for a vehicle with two momentum variables (its \
             order-4 module would be 15 MB of source); --at NAME=VALUE,... (every parameter, and vx0) generates the \
             module at a point",
        ),
        Limits::Expansion(ExpansionKind::GeneralTorqueSymbolic) => (
            4,
            3,
            "torque input symbolic in the parameters: the sleigh's order 3 takes about 0.6 s, order 4 about 10 s; \
             --at NAME=VALUE,... (every parameter, and vx0) expands at a point in seconds",
        ),
        // twistcar-inertia's torque (five parameters and v0): order 2 0.5 s (2.9 s before the conditions'
        // signs were taken in integers, twenty-second session), order 3 past 10 minutes (stopped; past 20
        // minutes with its right sides evaluated order by order, twenty-fifth session); the
        // sleigh with drag from rest: order 2 0.55 s, order 3 past 100 s (sixteenth session). Thirty-
        // fourth session, after the dense raised sum: twistcar-inertia's order 3 still past 200 s
        // (stopped by `timeout 200`, the cap lifted for the run).
        Limits::Expansion(ExpansionKind::GeneralTransientFreeSymbolic) => (
            2,
            2,
            "the transient-free series where the transients have no closed form (irrational or complex rates), \
             symbolic in the parameters: order 2 takes under a second, order 3 more than 3 minutes; --at \
             NAME=VALUE,... (every parameter) expands at a point in a second",
        ),
        // The sleigh at ib=1/12, mp=1/4, b=1/2, r=1/4, vx0=1 (twenty-third session, in numbers over a
        // base of denominator integers): order 6 0.10 s, 8 0.59 s, 10 3.2 s (0.2 s, 1.6 s, 11 s before);
        // the inertia twistcar in Q(sqrt(D)), p + q sqrt(D) with p, q such numbers: 0.46 s at 6, 3.0 s at 8
        // (1.5 s and 15.6 s with a GCD per operation, same sitting). Twenty-fifth session, the right
        // sides evaluated order by order (crate::relaxed in perturb): the sleigh 0.08 s, 0.36 s, 1.6 s;
        // Q(sqrt(D)) 0.31 s, 1.7 s. Thirty-second session, the relaxed evaluation level by level on the
        // cores: the sleigh 0.08 s, 0.23-0.25 s, 1.0-1.2 s (2.1 s the session's starting binary).
        Limits::Expansion(ExpansionKind::GeneralTorqueAtPoint) => (
            10,
            6,
            "torque input at a point: the sleigh's order 6 takes about 0.08 s, order 8 about 0.25 s, order 10 about \
             1 s; where the rates are irrational (the series in Q(sqrt(D))) the inertia twistcar's order 6 about \
             0.3 s, order 8 about 2 s",
        ),
        Limits::Expansion(ExpansionKind::SymbolicAngle) => (
            8,
            4,
            "about a symbolic angle the twistcar's order 6 takes about 0.6 s, order 8 about 3 s and 400 MB, symbolic \
             in every parameter; --at with T0 expands at a point",
        ),
    }
}

/// The `--order` help of `expand` and `codegen`: each input's range from [`order_limits`], the
/// full torque series' as `full` allows it, at a parameter point if `at_point`.
pub(crate) fn order_ranges_help(lead: &str, full: Limits, at_point: bool, tail: &str) -> String {
    let max = |kind: Limits| order_limits(kind).0;
    let point = if at_point {
        format!(", at a point with --at 1..={}", max(ExpansionKind::TorqueAtPoint.into()))
    } else {
        String::new()
    };
    format!(
        "{lead} (angle 1..={}; torque steady 1..={}, full 1..={}{point}{tail})",
        max(ExpansionKind::Angle.into()),
        max(ExpansionKind::TorqueSteady.into()),
        max(full),
    )
}

/// Checks `order` against what finishes here: the largest order allowed, and above a lower one
/// a note on stderr with the time measured on this 2-core machine (docs/performance.md).
pub(crate) fn check_order(kind: impl Into<Limits>, order: usize) -> Result<(), CliError> {
    let kind = kind.into();
    let (max, warn_above, estimate) = order_limits(kind);
    if !(1..=max).contains(&order) {
        let hint = match kind {
            Limits::Expansion(ExpansionKind::GeneralSymbolicTwoMomenta) | Limits::TwoMomentaCode => {
                " symbolically for this model (two momentum variables); expand at a point with --at for higher orders"
                    .to_string()
            }
            Limits::Expansion(ExpansionKind::TorqueFull) => {
                " (order 6 takes about a minute and 5.6 GB here, and order 7 has not been run; \
                 --at alpha=..,beta=..,v0=.. expands at a point in seconds)"
                    .to_string()
            }
            // Where the cap is the warning's threshold, the estimate describes the first order
            // refused: say it, and the way past it.
            _ if warn_above == max => format!(" ({estimate})"),
            _ => String::new(),
        };
        return Err(CliError::usage(format!(
            "--order {order} is out of range for this input: need 1 <= order <= {max}{hint}"
        )));
    }
    // Once per process: `analyze` expands about both operating angles, the same order twice.
    static SLOW_NOTE_SHOWN: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    if order > warn_above && !SLOW_NOTE_SHOWN.swap(true, std::sync::atomic::Ordering::Relaxed) {
        eprintln!("note: --order {order} is slow here: {estimate}");
    }
    Ok(())
}

/// The default vehicle's expansion under `input` about 0 or pi, symbolic, through the paper's
/// reduction (for the commands that report the paper's v, u view).
fn paper_expansion(
    input: twistcar_perturb::Input,
    phi0: Phi0,
    mode: ModeArg,
    order: usize,
) -> Result<Solution, CliError> {
    let mut problem = Problem::new(crate::model_arg::load_model("twistcar")?, input, order);
    problem.operating_angle = configuration(phi0, "the paper's reduction expands")?.into();
    problem.mode = mode.torque_mode();
    Ok(crate::problem_arg::expand_problem(&problem)?.solution)
}

/// The default vehicle's angle expansion (the paper's v, u view), with progress on a terminal.
pub(crate) fn angle_expansion(phi0: Phi0, order: usize) -> Result<AngleExpansion, CliError> {
    match paper_expansion(twistcar_perturb::Input::Angle, phi0, ModeArg::Steady, order)? {
        Solution::Angle(e) => Ok(*e),
        _ => Err(CliError::failed("the twistcar's file is not of the paper's form")),
    }
}

/// Either expansion, as the printers need it.
struct Computed<'a> {
    /// The model's name (the twistcar by default).
    model: &'a str,
    /// The (first) driven shape's name.
    shape: &'a str,
    /// The driven shape's operating angle.
    operating_angle: ExpandAngle,
    order: usize,
    quantities: Vec<(String, &'a Series)>,
    torque: Option<(&'a Linearization, TorqueMode)>,
    /// What a point must name (for the message when --at leaves one out).
    point_names: &'a [String],
    /// The point leaves parameters out: the series stay symbolic in them (already evaluated at the rest).
    partial_point: bool,
    /// A model's transients: the basis rates mu1, mu2, ... of their exp(mu t) factors.
    basis_rates: Option<&'a [RationalFunction]>,
    /// The driven shapes' motions, where they are not the first shape's eps sin t.
    gaits: &'a [twistcar_perturb::Gait],
    /// The general reduction under torque input, and which solution is kept.
    general_torque: Option<TorqueMode>,
    /// The torques' waveforms, where they are not sin t on the first shape.
    torque_gaits: &'a [twistcar_perturb::Gait],
    /// The general reduction's momentum variables (named in the JSON).
    momenta: Option<&'a [String]>,
    /// The initial values given (name, polynomial in eps).
    initial: &'a [(String, String)],
    /// How the steady series of a problem with transients left them out (said in the header and
    /// the JSON); `None` where nothing was left out.
    transient_free: Option<twistcar_perturb::SteadyConvention>,
    /// The model's parameter domains (where a symbolic result's denominators may vanish).
    domains: &'a [twistcar_model::ParameterDomain],
    /// Where the series are exact in Q(√D) (irrational rates at a point): D.
    sqrt_of: Option<&'a Rational>,
    /// Where the rates are complex at the point: the series in real forms.
    real_forms: Option<&'a twistcar_perturb::RealForms>,
}

/// Either symbolic coefficients or their exact values at a point.
enum Evaluated {
    Symbolic(Vec<(String, EpsSeries<PoissonSeries<RationalFunction>>)>),
    AtPoint(Vec<(String, EpsSeries<PoissonSeries<Rational>>)>),
}

fn at_error(err: twistcar_algebra::AlgebraError) -> CliError {
    match err {
        twistcar_algebra::AlgebraError::MissingValue { variable } => CliError::usage(format!(
            "--at: no value for {variable} (give alpha, beta and v0, e.g. alpha=1/5,beta=1/2,v0=1)"
        )),
        other => CliError::usage(format!("--at: {other}")),
    }
}

fn evaluate(e: &Computed, at: &Option<HashMap<String, Rational>>) -> Result<Evaluated, CliError> {
    let missing =
        |err: twistcar_algebra::AlgebraError| match err {
            twistcar_algebra::AlgebraError::MissingValue { variable } if e.model != "twistcar" => CliError::usage(
                format!("--at: no value for {variable} (a point of {} names {})", e.model, e.point_names.join(", ")),
            ),
            other => at_error(other),
        };
    match at {
        None => Ok(Evaluated::Symbolic(e.quantities.iter().map(|(n, s)| (n.clone(), (*s).clone())).collect())),
        Some(point) if e.partial_point => {
            let mut out = Vec::new();
            for (n, s) in &e.quantities {
                let coeffs = s
                    .coefficients()
                    .iter()
                    .map(|ts| ts.try_map(|c: &RationalFunction| c.partial_eval(point)))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(at_error)?;
                out.push((n.clone(), EpsSeries::new(coeffs, s.order())));
            }
            Ok(Evaluated::Symbolic(out))
        }
        Some(point) => {
            let mut out = Vec::new();
            for (n, s) in &e.quantities {
                out.push((n.clone(), at_point(s, point).map_err(missing)?));
            }
            Ok(Evaluated::AtPoint(out))
        }
    }
}

/// The eigenvalues as text (symbolic, or exact values at the point).
fn eigenvalue_texts(l: &Linearization, at: &Option<HashMap<String, Rational>>) -> Result<[String; 2], CliError> {
    let mut out = [String::new(), String::new()];
    for (slot, lam) in out.iter_mut().zip(&l.eigenvalues) {
        *slot = match at {
            None => lam.to_string(),
            Some(p) => lam.eval_rational(p).map_err(at_error)?.to_string(),
        };
    }
    Ok(out)
}

fn exp_rate_text(rate: Rate, l: &Linearization, at: &Option<HashMap<String, Rational>>) -> Result<String, CliError> {
    let value = twistcar_algebra::rate_value(rate, &l.eigenvalues);
    Ok(match at {
        None => value.to_string(),
        Some(p) => value.eval_rational(p).map_err(at_error)?.to_string(),
    })
}

/// a1 mu1 + a2 mu2 + ... of a model's basis rates (exact at the point, if given).
fn basis_rate_text(
    rate: Rate,
    mu: &[RationalFunction],
    at: &Option<HashMap<String, Rational>>,
) -> Result<String, CliError> {
    let value = twistcar_algebra::rate_value(rate, mu);
    Ok(match at {
        None => value.to_string(),
        Some(p) => value.partial_eval(p).map_err(at_error)?.to_string(),
    })
}

/// `twistcar expand`.
pub fn expand_cmd(args: &ExpandArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let built = crate::problem_arg::build_problem(&crate::problem_arg::ProblemFlags {
        model: args.model.as_deref(),
        input: args.input,
        mode: args.mode,
        operating_angle: crate::s0_arg::operating_angle(args.phi0, args.s0.as_ref()),
        s0: args.s0.as_ref(),
        order: args.order,
        at: args.at.as_deref(),
        gait: &args.gait,
        torque: &args.torque,
        initial: args.initial.as_deref(),
    })?;
    let problem = &built.problem;
    let e = crate::problem_arg::expand_problem(problem)?;
    let real_forms = e.real_forms().map_err(crate::problem_arg::problem_error)?;
    let point_names = problem.point_names();
    let (gaits, torque_gaits): (&[twistcar_perturb::Gait], &[twistcar_perturb::Gait]) = match problem.input {
        twistcar_perturb::Input::Angle => (&problem.waveforms, &[]),
        twistcar_perturb::Input::Torque => (&[], &problem.waveforms),
    };
    let operating_angle = match &e.solution {
        Solution::Angle(a) => OperatingAngle::from(a.configuration).into(),
        Solution::Torque(t) => OperatingAngle::from(t.configuration).into(),
        Solution::General(_) => problem.operating_angle,
    };
    let computed = Computed {
        model: &problem.model.name,
        shape: &problem.model.shapes[0],
        operating_angle,
        order: e.order(),
        quantities: e.quantities(),
        torque: e.linearization(),
        point_names: &point_names,
        partial_point: e.partial,
        basis_rates: e.basis_rates(),
        gaits,
        general_torque: e.general_torque(),
        torque_gaits,
        momenta: e.momenta(),
        initial: &built.initial_texts,
        transient_free: e.steady_convention(),
        domains: &problem.model.domains,
        sqrt_of: e.sqrt_of(),
        real_forms: real_forms.as_ref(),
    };
    let text = render(&computed, args.format, &e.point)?;
    write(out, &text)
}

fn render(e: &Computed, format: TableFormat, at: &Option<HashMap<String, Rational>>) -> Result<String, CliError> {
    let values = evaluate(e, at)?;
    let _prepared = if let Evaluated::Symbolic(list) = &values {
        Some(twistcar_algebra::prepare_display_factors(
            list.iter().flat_map(|(_, s)| s.coefficients().iter().flat_map(|p| p.terms().map(|(_, c)| c))),
        ))
    } else {
        None
    };
    let rat_latex = |q: &Rational| rational_function_latex(&RationalFunction::constant(q.clone()));
    let conditions = match &values {
        Evaluated::Symbolic(list) => twistcar_perturb::conditions(
            list.iter().flat_map(|(_, s)| s.coefficients().iter().flat_map(|p| p.terms().map(|(_, c)| c))),
            e.domains,
            &[twistcar_perturb::V0, twistcar_perturb::VX0, twistcar_perturb::HALF_ANGLE_TANGENT],
        ),
        Evaluated::AtPoint(_) => Vec::new(),
    };
    let full = matches!(e.torque, Some((_, TorqueMode::Full)));
    Ok(match format {
        TableFormat::Json => {
            let mut series = serde_json::Map::new();
            let rate_of = |r: Rate| -> Result<Option<String>, CliError> {
                match (e.torque, e.basis_rates) {
                    (Some((l, TorqueMode::Full)), _) => exp_rate_text(r, l, at).map(Some),
                    (None, Some(mu)) if !r.is_zero() => basis_rate_text(r, mu, at).map(Some),
                    _ => Ok(None),
                }
            };
            // The quantities format on all cores (their coefficients' factors are prepared).
            let formatted = match &values {
                Evaluated::Symbolic(list) => {
                    map_on_all_cores(list, |(n, s)| Ok((n.clone(), terms_json(s, |c| c.to_string(), &rate_of)?)))
                }
                Evaluated::AtPoint(list) => {
                    map_on_all_cores(list, |(n, s)| Ok((n.clone(), terms_json(s, |c| c.to_string(), &rate_of)?)))
                }
            };
            for quantity in formatted {
                let (n, terms): (String, serde_json::Value) = quantity?;
                series.insert(n, terms);
            }
            let at_json = at.as_ref().map(|p| {
                let mut keys: Vec<&String> = p.keys().collect();
                keys.sort();
                serde_json::Value::Object(
                    keys.into_iter().map(|k| (k.clone(), serde_json::Value::String(p[k].to_string()))).collect(),
                )
            });
            let mut doc = serde_json::json!({
                "model": e.model,
                "input": if e.torque.is_some() || e.general_torque.is_some() { "torque" } else { "angle" },
                "phi0": e.operating_angle.to_string(),
                "order": e.order,
                "at": at_json,
            });
            if e.operating_angle == ExpandAngle::Symbolic {
                doc["phi0_symbol"] = serde_json::json!({
                    "name": twistcar_perturb::HALF_ANGLE_TANGENT,
                    "meaning": "tan(phi0/2): cos(phi0) = (1 - T0^2)/(1 + T0^2), sin(phi0) = 2*T0/(1 + T0^2)",
                });
            }
            if !e.gaits.is_empty() {
                doc["gait"] = serde_json::Value::Object(
                    e.gaits
                        .iter()
                        .map(|g| (g.shape.clone(), serde_json::json!(twistcar_perturb::waveform_text(&g.waveform))))
                        .collect(),
                );
            }
            let truncation: Vec<serde_json::Value> =
                e.gaits.iter().chain(e.torque_gaits).flat_map(|g| truncation_json(g, e.gaits.len() > 1)).collect();
            if !truncation.is_empty() {
                doc["truncation"] = serde_json::Value::Array(truncation);
            }
            if let Some(mode) = e.general_torque {
                doc["mode"] = serde_json::json!(mode.name());
            }
            if !e.torque_gaits.is_empty() {
                doc["torque"] = serde_json::Value::Object(
                    e.torque_gaits
                        .iter()
                        .map(|g| (g.shape.clone(), serde_json::json!(twistcar_perturb::waveform_text(&g.waveform))))
                        .collect(),
                );
            }
            if let Some((l, mode)) = e.torque {
                doc["mode"] = serde_json::json!(mode.name());
                doc["linearization"] = linearization_json(l, at)?;
            }
            if let Some(m) = e.momenta {
                doc["momenta"] = serde_json::json!(m);
            }
            match (e.sqrt_of, e.real_forms) {
                (Some(d), None) => {
                    doc["sqrt_discriminant"] = serde_json::json!({
                        "symbol": twistcar_perturb::SQRT_D,
                        "square": d.to_string(),
                        "value": twistcar_algebra::rational_to_f64(&twistcar_perturb::sqrt_within(d, 120)),
                        "meaning": SQRT_D_MEANING,
                    });
                }
                (Some(d), Some(forms)) => {
                    let pair = &forms.rates;
                    let minus_d = -d.clone();
                    doc["sqrt_discriminant"] = serde_json::json!({
                        "symbol": twistcar_perturb::SQRT_D,
                        "square": d.to_string(),
                        "imaginary": twistcar_algebra::rational_to_f64(&twistcar_perturb::sqrt_within(&minus_d, 120)),
                        "meaning": SQRT_D_COMPLEX_MEANING,
                    });
                    doc["complex_rates"] = serde_json::json!({
                        "pair": [
                            twistcar_algebra::basis_rate_name(pair.first),
                            twistcar_algebra::basis_rate_name(pair.second),
                        ],
                        "sigma": pair.sigma.to_string(),
                        "omega": pair.omega_expression(),
                        "omega_value": pair.omega(),
                        "meaning": complex_rates_text(pair),
                    });
                    doc["real_forms"] = real_forms_json(forms);
                }
                _ => {}
            }
            if !e.initial.is_empty() {
                doc["initial"] = serde_json::Value::Object(
                    e.initial.iter().map(|(n, v)| (n.clone(), serde_json::json!(v))).collect(),
                );
            }
            if let Some(convention) = e.transient_free {
                doc["transient_free"] = serde_json::json!(true);
                doc["steady_convention"] = serde_json::json!(match convention {
                    twistcar_perturb::SteadyConvention::Settled => "settled",
                    twistcar_perturb::SteadyConvention::NeutralStart => "neutral_start",
                });
            }
            doc["conditions"] = serde_json::Value::Array(
                conditions
                    .iter()
                    .map(|c| serde_json::json!({"denominator_factor": c.factor, "vanishes": c.vanishes}))
                    .collect(),
            );
            doc["series"] = serde_json::Value::Object(series);
            format!("{}\n", serde_json::to_string_pretty(&doc).expect("json"))
        }
        TableFormat::Text => {
            let mut t = match e.torque {
                None => {
                    let first = e.shape;
                    let s0 = match e.operating_angle {
                        ExpandAngle::Symbolic => format!("{first}0"),
                        exact => exact.to_string(),
                    };
                    let mut h = match (e.gaits, e.general_torque) {
                        (_, Some(mode)) => {
                            (if e.torque_gaits.len() <= 1 && e.torque_gaits.iter().all(|g| g.shape == first) {
                                format!(
                                "# {}, torque tau = eps*{} on the shape about {first} = {}, {} solution, through eps^{}; x[k] is the coefficient of eps^k\n",
                                e.model,
                                e.torque_gaits.first().map_or("sin(t)".to_string(), |g| format!("({})", twistcar_perturb::waveform_text(&g.waveform))),
                                s0,
                                mode.name(),
                                e.order
                            )
                            } else {
                                let torques: Vec<String> = e
                                    .torque_gaits
                                    .iter()
                                    .map(|g| {
                                        let name = if g.shape == first {
                                            "tau".to_string()
                                        } else {
                                            format!("tau_{}", g.shape)
                                        };
                                        format!(
                                            "{name} = eps*({}) on {}",
                                            twistcar_perturb::waveform_text(&g.waveform),
                                            g.shape
                                        )
                                    })
                                    .collect();
                                format!(
                                    "# {}, torques {}, about {first} = {} and the other shapes' 0 (shapes without a torque held there), {} solution, through eps^{}; x[k] is the coefficient of eps^k\n",
                                    e.model,
                                    torques.join(", "),
                                    s0,
                                    mode.name(),
                                    e.order
                                )
                            }) + &e.torque_gaits.iter().map(truncation_lines).collect::<String>()
                        }
                        ([], None) => format!(
                            "# {}, {} = {} + eps*sin(t), through eps^{}; x[k] is the coefficient of eps^k\n",
                            e.model,
                            // The paper's wording for its phi (its outputs unchanged); other shapes by name.
                            if first == "phi" {
                                "steering angle phi".to_string()
                            } else {
                                format!("driven shape {first}")
                            },
                            s0,
                            e.order
                        ),
                        ([g], None) if g.shape == first => {
                            format!(
                            "# {}, driven shape {} = {} + eps*({}), through eps^{}; x[k] is the coefficient of eps^k\n",
                            e.model,
                            g.shape,
                            s0,
                            twistcar_perturb::waveform_text(&g.waveform),
                            e.order
                        ) + &truncation_lines(g)
                        }
                        (gaits, None) => {
                            let motions: Vec<String> = gaits
                                .iter()
                                .map(|g| {
                                    let s0 = if g.shape == first { s0.clone() } else { "0".into() };
                                    format!(
                                        "{} = {s0} + eps*({})",
                                        g.shape,
                                        twistcar_perturb::waveform_text(&g.waveform)
                                    )
                                })
                                .collect();
                            format!(
                                "# {}, driven shapes {} (the others held at their operating angle), through eps^{}; x[k] is the coefficient of eps^k\n",
                                e.model,
                                motions.join(", "),
                                e.order
                            ) + &gaits.iter().map(truncation_lines).collect::<String>()
                        }
                    };
                    if e.operating_angle == ExpandAngle::Symbolic {
                        h.push_str(&format!(
                            "# {first}0 is symbolic: the coefficients are functions of {t} = tan({first}0/2) \
                             (cos {first}0 = (1 - {t}^2)/(1 + {t}^2), sin {first}0 = 2*{t}/(1 + {t}^2)), {first} is \
                             {first} - {first}0; where sin {first}0 != 0 the locked vehicle turns and the series have no parity in eps\n",
                            t = twistcar_perturb::HALF_ANGLE_TANGENT
                        ));
                    } else if !e.operating_angle.is_straight() {
                        h.push_str(&format!(
                            "# {first}0 = {} is not 0 or pi: the locked vehicle may turn (a circle at speed vx0 where it steers), \
                             so the series have no parity in eps: odd orders of the mean motion need not vanish\n",
                            e.operating_angle
                        ));
                    }
                    if !e.initial.is_empty() {
                        let given: Vec<String> = e.initial.iter().map(|(n, v)| format!("{n}(0) = {v}")).collect();
                        h.push_str(&format!("# initial values: {}\n", given.join(", ")));
                    }
                    if let Some(mu) = e.basis_rates {
                        let named = (0..mu.len())
                            .map(|i| {
                                let basis = Rate::basis(i).ok_or_else(|| CliError::failed("too many basis rates"))?;
                                Ok(format!(
                                    "{} = {}",
                                    twistcar_algebra::basis_rate_name(i),
                                    basis_rate_text(basis, mu, at)?
                                ))
                            })
                            .collect::<Result<Vec<String>, CliError>>()?;
                        h.push_str(&format!(
                            "# exp(mu*t) factors are the transients from the base state: {}\n",
                            named.join(", ")
                        ));
                    }
                    match (e.sqrt_of, e.real_forms) {
                        (Some(d), None) => {
                            h.push_str(&format!("# {} = sqrt({d}): {SQRT_D_MEANING}\n", twistcar_perturb::SQRT_D))
                        }
                        (Some(d), Some(forms)) => h.push_str(&format!(
                            "# {} = sqrt({d}) (imaginary): {}\n",
                            twistcar_perturb::SQRT_D,
                            complex_rates_text(&forms.rates)
                        )),
                        _ => {}
                    }
                    h
                }
                Some((l, mode)) => {
                    let [m1, m2] = eigenvalue_texts(l, at)?;
                    let mut h = format!(
                        "# {}, steering torque tau = eps*sin(t) about phi0 = {}, {} solution, through eps^{}; x[k] is the coefficient of eps^k\n# linearization (27): eigenvalues mu1 = {m1}, mu2 = {m2}: {}\n",
                        e.model,
                        e.operating_angle,
                        mode.name(),
                        e.order,
                        l.verdict()
                    );
                    if l.is_unstable() {
                        h.push_str("# warning: a positive eigenvalue: phi0 is unstable, the series holds only on short times\n");
                    }
                    if full {
                        h.push_str("# exp(mu*t) factors are the transients, with mu1, mu2 as above\n");
                    }
                    h
                }
            };
            match e.transient_free {
                Some(twistcar_perturb::SteadyConvention::Settled) => t.push_str(
                    "# steady: the transient-free solution; the transients exp(mu*t) of a start from the base state \
                     are dropped (--mode full keeps them), so a simulation started there differs until they decay\n",
                ),
                Some(twistcar_perturb::SteadyConvention::NeutralStart) => t.push_str(
                    "# steady: the transient-free solution, each order solved from the steady ones below, its neutral \
                     parts (the speed, theta) starting at 0 at every order: a simulation started from its value at t = 0 \
                     follows it; one started at the base state (--mode full: the transients exp(mu*t) included) settles \
                     to it up to an offset of order eps^2 in the neutral parts\n",
                ),
                None => {}
            }
            if !conditions.is_empty() {
                let zeros: Vec<String> = conditions.iter().map(|c| format!("{} = 0", c.factor)).collect();
                t.push_str(&format!(
                    "# conditions: the coefficients divide by factors that vanish where {} (inside the parameters' \
                     domains or at a speed 0): the series do not hold there\n",
                    zeros.join(", ")
                ));
            }
            let formatted = match (&values, e.real_forms) {
                (_, Some(forms)) => forms
                    .quantities
                    .iter()
                    .map(|(n, s)| twistcar_perturb::real_series_text(n, s, &forms.rates))
                    .collect(),
                (Evaluated::Symbolic(list), None) => map_on_all_cores(list, |(n, s)| series_text(n, s)),
                (Evaluated::AtPoint(list), None) => map_on_all_cores(list, |(n, s)| series_text(n, s)),
            };
            formatted.iter().for_each(|q| t.push_str(q));
            t
        }
        TableFormat::Latex | TableFormat::Markdown => {
            let mut t = String::from("\\begin{align*}\n");
            if let Some((l, _)) = e.torque {
                let lam: Vec<String> = match at {
                    None => l.eigenvalues.iter().map(rational_function_latex).collect(),
                    Some(_) => {
                        eigenvalue_texts(l, at)?.iter().map(|x| rat_latex(&x.parse().expect("rational"))).collect()
                    }
                };
                t.push_str(&format!("\\mu_1 &= {}, \\quad \\mu_2 = {} \\\\\n", lam[0], lam[1]));
            }
            if let Some(d) = e.sqrt_of {
                t.push_str(&format!("D &= {} \\\\\n", rat_latex(d)));
            }
            if let Some(forms) = e.real_forms {
                let pair = &forms.rates;
                let (first, second) = pair.upper_and_lower();
                t.push_str(&format!(
                    "{} &= \\sigma + i \\omega, \\quad {} = \\sigma - i \\omega, \\quad \\sigma = {}, \\quad \\omega = {} \\sqrt{{-D}} \\\\\n",
                    twistcar_algebra::basis_rate_latex(first),
                    twistcar_algebra::basis_rate_latex(second),
                    rat_latex(&pair.sigma),
                    rat_latex(&pair.omega_multiple),
                ));
            }
            let formatted = match (&values, e.real_forms) {
                (_, Some(forms)) => forms
                    .quantities
                    .iter()
                    .map(|(n, s)| twistcar_perturb::real_series_latex(n, s, &forms.rates, &rat_latex))
                    .collect(),
                (Evaluated::Symbolic(list), None) => {
                    map_on_all_cores(list, |(n, s)| series_latex(n, s, &|c| rational_function_latex(c)))
                }
                (Evaluated::AtPoint(list), None) => map_on_all_cores(list, |(n, s)| series_latex(n, s, &rat_latex)),
            };
            formatted.iter().for_each(|q| t.push_str(q));
            t.push_str("\\end{align*}\n");
            if format == TableFormat::Markdown {
                t = format!("$$\n{t}$$\n");
            }
            t
        }
    })
}

/// What the symbol sqrtD is, where the rates are irrational at a point.
const SQRT_D_MEANING: &str = "the linearization's transient rates are irrational here, the roots of a \
     characteristic quadratic whose discriminant D is no square: the rates and coefficients are exact in \
     Q(sqrt(D)), written with sqrtD (terms in exp(mu1*t) and exp(mu2*t) are conjugate under sqrtD -> -sqrtD)";

/// What the symbol sqrtD is, where the rates are complex at a point.
const SQRT_D_COMPLEX_MEANING: &str = "the linearization's transient rates are complex here, the roots of a \
     characteristic quadratic whose discriminant D is negative: the rates and coefficients are exact in Q(sqrt(D)), \
     written with sqrtD = i*sqrt(-D) (terms in exp(mu1*t) and exp(mu2*t) are complex conjugates, their sums real: \
     real_forms writes them so)";

/// The complex pair in words: which rate is σ + iω, σ and ω, and how the series are written.
fn complex_rates_text(pair: &twistcar_perturb::ComplexRates) -> String {
    let (upper, lower) = pair.upper_and_lower();
    format!(
        "the transient rates are complex here: {} = sigma + i*omega, {} = sigma - i*omega with sigma = {} and omega = {} = {:.15}; \
         each conjugate pair of terms c*exp(mu*t) + conj(c)*exp(conj(mu)*t) is written in its real form with \
         exp(sigma*t)*cos(omega*t) and exp(sigma*t)*sin(omega*t) (exact: the coefficients are rational, times omega where written)",
        twistcar_algebra::basis_rate_name(upper),
        twistcar_algebra::basis_rate_name(lower),
        pair.sigma,
        pair.omega_expression(),
        pair.omega()
    )
}

/// The JSON `real_forms`: per quantity, its terms in real forms, in the `series` terms' fields
/// (`exp_rate` the real rate, a number) and the oscillating factor's.
fn real_forms_json(forms: &twistcar_perturb::RealForms) -> serde_json::Value {
    let pair = &forms.rates;
    let term_json = |k: usize, term: &twistcar_perturb::RealTerm| {
        let mut item = serde_json::json!({
            "coeff": term.coeff.to_string(),
            "eps": k,
            "harmonic": term.key.harmonic,
            "t": term.key.t_power,
            "trig": term.key.trig.name(),
            "oscillation": term.oscillation,
            "oscillation_trig": term.oscillation_trig.name(),
            "times_omega": term.times_omega,
        });
        if term.key.has_rate() {
            item["exp_rate"] = serde_json::json!(pair.real_rate(term.key.rate).to_string());
        }
        item
    };
    serde_json::Value::Object(
        forms
            .quantities
            .iter()
            .map(|(name, s)| {
                let terms =
                    s.orders.iter().enumerate().flat_map(|(k, terms)| terms.iter().map(move |t| term_json(k, t)));
                (name.clone(), serde_json::Value::Array(terms.collect()))
            })
            .collect(),
    )
}

/// What each `triangle(K)` and `square(K)` of a gait leaves out of its wave, as header lines.
fn truncation_lines(g: &twistcar_perturb::Gait) -> String {
    let triangles = g.triangles.iter().map(|&k| {
        let (peak, rate, kept) = twistcar_perturb::triangle_truncation(k);
        format!(
            "# triangle({k}) is the triangle wave through harmonic {k}: it leaves out at most {peak:.3e}*eps of the \
             angle (at the peaks) and {rate:.3e}*eps^2 of <(ds/dt)^2>, keeping {:.2}% of the wave's mean squared rate\n",
            100.0 * kept
        )
    });
    let squares = g.squares.iter().map(|&k| {
        let (mean_square, kept) = twistcar_perturb::square_truncation(k);
        format!(
            "# square({k}) is the square wave through harmonic {k}: it leaves out {mean_square:.3e}*eps^2 of <g^2>, \
             keeping {:.2}% of the wave's mean square; next to each jump every truncation overshoots by about 9% of \
             the jump (Gibbs)\n",
            100.0 * kept
        )
    });
    triangles.chain(squares).collect()
}

/// The JSON `truncation` items of a gait's `triangle(K)` and `square(K)` (with the shape's name
/// where several shapes are driven).
fn truncation_json(g: &twistcar_perturb::Gait, name_shape: bool) -> Vec<serde_json::Value> {
    let triangles = g.triangles.iter().map(|&k| {
        let (peak, rate, kept) = twistcar_perturb::triangle_truncation(k);
        serde_json::json!({"triangle": k, "max_deviation": peak, "mean_square_rate_deviation": rate,
            "rate_power_kept": kept})
    });
    let squares = g.squares.iter().map(|&k| {
        let (mean_square, kept) = twistcar_perturb::square_truncation(k);
        serde_json::json!({"square": k, "mean_square_deviation": mean_square, "power_kept": kept})
    });
    triangles
        .chain(squares)
        .map(|mut item| {
            if name_shape {
                item["shape"] = serde_json::json!(g.shape);
            }
            item
        })
        .collect()
}

fn linearization_json(
    l: &Linearization,
    at: &Option<HashMap<String, Rational>>,
) -> Result<serde_json::Value, CliError> {
    let text = |r: &RationalFunction| -> Result<String, CliError> {
        Ok(match at {
            None => r.to_string(),
            Some(p) => r.eval_rational(p).map_err(at_error)?.to_string(),
        })
    };
    let mut matrix = Vec::new();
    for row in &l.matrix {
        matrix.push(row.iter().map(&text).collect::<Result<Vec<_>, _>>()?);
    }
    let forcing = l.forcing.iter().map(&text).collect::<Result<Vec<_>, _>>()?;
    Ok(serde_json::json!({
        "variables": ["v", "u", "phi"],
        "matrix": matrix,
        "forcing_sin_t": forcing,
        "eigenvalues": eigenvalue_texts(l, at)?,
        "stability": l.verdict(),
    }))
}

fn terms_json<C: Ring>(
    s: &EpsSeries<PoissonSeries<C>>,
    coeff: impl Fn(&C) -> String,
    rate: &dyn Fn(Rate) -> Result<Option<String>, CliError>,
) -> Result<serde_json::Value, CliError> {
    let mut out = Vec::new();
    for t in series_terms(s) {
        let mut v = serde_json::json!({"eps": t.eps, "t": t.t, "harmonic": t.harmonic, "trig": t.trig, "coeff": coeff(&t.coeff)});
        if let Some(r) = rate(t.rate)? {
            v["exp_rate"] = serde_json::Value::String(r);
        }
        out.push(v);
    }
    Ok(serde_json::Value::Array(out))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_full_series_expands_to_order_6_and_its_code_stops_at_4() {
        assert!(check_order(ExpansionKind::TorqueFull, 6).is_ok());
        let refused = format!("{:?}", check_order(ExpansionKind::TorqueFull, 7).unwrap_err());
        assert!(refused.contains("--at alpha=..,beta=..,v0=.. expands at a point"), "{refused}");
        assert!(check_order(Limits::TorqueFullCode, 4).is_ok());
        assert!(check_order(Limits::TorqueFullCode, 5).is_err());
    }
}
