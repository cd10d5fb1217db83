//! `twistcar geometry`: a principally kinematic vehicle's local connection, its constraint
//! curvature and a gait's displacement per cycle (twistcar-geometry), and sysplotter's pictures
//! of them over the plane of its two shapes (twistcar-figures).

use crate::expand_cmd::Phi0;
use crate::CliError;
use clap::{Args, ValueEnum};
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use twistcar_algebra::{rational_function_latex, PoissonSeries, Rational, RationalFunction, Ring};
use twistcar_figures::{symbol, FieldPlot, OnGrid, Series};
use twistcar_geometry::{enclosed_area_over_pi, Connection, CycleDisplacement, ShapeGrid, COMPONENTS};

/// Output format.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum GeometryFormat {
    /// The functions and the displacement, for people.
    Text,
    /// The functions and the displacement as LaTeX (align*).
    Latex,
    /// {"connection", "curvature", "pivots", "operating_point", "displacement_per_cycle_over_eps2_pi", ...}.
    Json,
}

/// Flags of `twistcar geometry`.
#[derive(Args, Debug)]
pub struct GeometryArgs {
    /// The vehicle: a principally kinematic model with two shapes (a shipped name, e.g.
    /// wheeled-snake, or a model file).
    #[arg(long, value_name = "NAME|PATH")]
    model: String,
    /// Parameter values NAME=VALUE,... for the displacement and the pictures [default: the file's
    /// [defaults]]; the printed functions keep the parameters symbolic.
    #[arg(long, value_name = "NAME=VALUE,...")]
    at: Option<String>,
    #[command(flatten)]
    angle: crate::s0_arg::ExactAngleArgs,
    /// The gait about the operating point, one per shape (repeat): each shape is s0 + eps*G(t),
    /// G a trigonometric polynomial of period 2 pi ("s1 = cos(t)", "s2 = sin(t)"; @PATH reads a
    /// file of them). Gives the displacement per cycle, and draws the path on the pictures.
    #[arg(long, value_name = "SHAPE = G(t)", allow_hyphen_values = true)]
    gait: Vec<String>,
    /// The amplitude eps of the path drawn on the pictures.
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    eps: f64,
    /// Write the pictures into this directory: the connection's vector fields
    /// (connection_x.svg, connection_y.svg, connection_theta.svg), the curvature's height
    /// functions (curvature_x.svg, ...), and the sampled values (connection.csv, curvature.csv).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// The square of shapes drawn, LO:HI in rad on both axes (the default stops short of ±pi,
    /// where a snake's links fold onto each other).
    #[arg(long, default_value = "-3:3", value_name = "LO:HI", allow_hyphen_values = true)]
    range: String,
    /// Cells per axis of the colour maps (the arrows are drawn on a grid of a quarter of that).
    #[arg(long, default_value_t = 61, value_parser = crate::whole_number)]
    resolution: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = GeometryFormat::Text)]
    format: GeometryFormat,
}

/// The convention every output states.
const CONVENTION: &str =
    "body velocity (vx, vy, thetadot) = -A(s) * (shape rates); curvature F = dA/ds1 of A_2 - dA/ds2 \
     of A_1 - [A_1, A_2] (x, y, theta components, [,] the se(2) commutator); a gait s = s0 + eps*rho(t) of period 2*pi \
     moves the body by -eps^2 * S * F(s0) + O(eps^3) per cycle in the frame it started in, S = the signed area rho \
     encloses (counterclockwise positive)";

/// What the gait gives, with its texts.
struct Cycle {
    point_text: String,
    gaits: Vec<String>,
    displacement: CycleDisplacement,
    /// The path s0 + eps rho(t) drawn, at 400 times of a period, and its eps.
    path: Vec<(f64, f64)>,
    eps: f64,
    origin: (f64, f64),
}

/// Reads `LO:HI`.
fn range(text: &str) -> Result<(f64, f64), CliError> {
    let bad =
        || CliError::usage(format!("--range {text}: give LO:HI with -10 <= LO < HI <= 10 (rad), e.g. -3.14:3.14"));
    let (a, b) = text.split_once(':').ok_or_else(bad)?;
    let (lo, hi): (f64, f64) = (a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?);
    if !(lo.is_finite() && hi.is_finite() && -10.0 <= lo && lo < hi && hi <= 10.0) {
        return Err(bad());
    }
    Ok((lo, hi))
}

/// `twistcar geometry`.
pub fn geometry(args: &GeometryArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let model = crate::model_arg::load_model(&args.model)?;
    let range = range(&args.range)?;
    if !(8..=201).contains(&args.resolution) {
        return Err(CliError::usage(format!(
            "--resolution {} is out of range: need 8 <= resolution <= 201",
            args.resolution
        )));
    }
    if !(args.eps.is_finite() && args.eps.abs() <= 10.0) {
        return Err(CliError::usage(format!(
            "--eps {} is out of range: need |eps| <= 10",
            crate::number_text(args.eps)
        )));
    }
    if let Some(dir) = &args.out {
        twistcar_files::refuse_if_input(dir).map_err(CliError::write)?;
    }
    let reduction = twistcar_model::reduce_general_moving(&model).map_err(|e| CliError::usage(e.to_string()))?;
    let connection = Connection::of(&reduction).map_err(|e| CliError::usage(e.to_string()))?;
    let curvature = match connection.columns.len() {
        2 => Some(connection.curvature().map_err(|e| CliError::failed(e.to_string()))?),
        _ => None,
    };
    if curvature.is_none() && (args.out.is_some() || !args.gait.is_empty()) {
        return Err(CliError::usage(format!(
            "{}: the curvature, the displacement per cycle and the pictures are formed for two shapes ({} has {})",
            model.name,
            model.name,
            connection.columns.len()
        )));
    }
    let point = crate::gait_cmd::point(&model, args.at.as_deref())?;
    let angle = args.angle.angle(&model.shapes)?;
    let cycle = match &curvature {
        Some(f) if !args.gait.is_empty() => Some(cycle(&connection, f, &model, &point, angle, args)?),
        _ => None,
    };
    let mut files = Vec::new();
    if let (Some(dir), Some(f)) = (&args.out, &curvature) {
        files = pictures(dir, &connection, f, &point, cycle.as_ref(), range, args.resolution)?;
    }
    let text = match args.format {
        GeometryFormat::Text => text(&connection, curvature.as_ref(), cycle.as_ref(), &files),
        GeometryFormat::Latex => latex(&connection, curvature.as_ref(), cycle.as_ref()),
        GeometryFormat::Json => {
            let doc = json(&connection, curvature.as_ref(), cycle.as_ref(), &point, &files);
            format!("{}\n", serde_json::to_string_pretty(&doc).map_err(|e| CliError::failed(e.to_string()))?)
        }
    };
    out.write_all(text.as_bytes()).map_err(|e| CliError::failed(e.to_string()))
}

/// The gait's area and displacement per cycle at the operating point.
fn cycle(
    connection: &Connection,
    curvature: &[RationalFunction; 3],
    model: &twistcar_model::ModelFile,
    point: &HashMap<String, Rational>,
    angle: Phi0,
    args: &GeometryArgs,
) -> Result<Cycle, CliError> {
    let gaits = crate::gait_arg::parse_gaits(&args.gait, &model.shapes)?;
    let zero = PoissonSeries::<Rational>::zero();
    let rho: Vec<&PoissonSeries<Rational>> =
        model.shapes.iter().map(|s| gaits.iter().find(|g| &g.shape == s).map_or(&zero, |g| &g.waveform)).collect();
    let shapes = [model.shapes[0].as_str(), model.shapes[1].as_str()];
    let area = enclosed_area_over_pi([rho[0], rho[1]], shapes).map_err(|e| CliError::usage(e.to_string()))?;
    let mut at = point.clone();
    let (c0, s0) = (angle.cos(), angle.sin());
    for ((c, s), (cv, sv)) in connection.angles.iter().zip([(c0, s0), (Rational::one(), Rational::zero())]) {
        at.insert(c.clone(), cv);
        at.insert(s.clone(), sv);
    }
    let point_text = format!("{} = {angle}, {} = 0", shapes[0], shapes[1]);
    let displacement =
        CycleDisplacement::new(curvature, &at, area, &point_text).map_err(|e| CliError::usage(e.to_string()))?;
    let origin = (angle.radians(), 0.0);
    let path = (0..=400)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 400.0;
            (origin.0 + args.eps * rho[0].eval_f64(t), origin.1 + args.eps * rho[1].eval_f64(t))
        })
        .collect();
    let gaits = gaits.iter().map(ToString::to_string).collect();
    Ok(Cycle { point_text, gaits, displacement, path, eps: args.eps, origin })
}

/// The connection's name of component `k` for shape `j` (`A_x,s1`).
fn entry_name(connection: &Connection, k: usize, j: usize) -> String {
    format!("A_{},{}", COMPONENTS[k], connection.shapes[j])
}

fn text(
    connection: &Connection,
    curvature: Option<&[RationalFunction; 3]>,
    cycle: Option<&Cycle>,
    files: &[(PathBuf, String)],
) -> String {
    let mut t = format!(
        "# {}: principally kinematic; its local connection A(s) and constraint curvature F, exact in the shapes' \
         cosines and sines ({})\n# convention: {CONVENTION}\n",
        connection.model_name,
        connection
            .shapes
            .iter()
            .map(|s| format!("cos_{s} = cos({s}), sin_{s} = sin({s})"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (j, column) in connection.columns.iter().enumerate() {
        for (k, f) in column.iter().enumerate() {
            t.push_str(&format!("{} = {}\n", entry_name(connection, k, j), connection.shown(f)));
        }
    }
    if let Some(f) = curvature {
        for (k, g) in f.iter().enumerate() {
            t.push_str(&format!("F_{} = {}\n", COMPONENTS[k], connection.shown(g)));
        }
    }
    t.push_str(&format!(
        "# singular where pivots = {} vanishes: there the constraints do not fix the body velocity\n",
        connection.shown(&connection.pivots)
    ));
    if let Some(c) = cycle {
        let d = &c.displacement;
        let triple = |v: &[Rational; 3]| {
            COMPONENTS.iter().zip(v).map(|(n, q)| format!("{n} = {q}")).collect::<Vec<_>>().join(", ")
        };
        t.push_str(&format!(
            "# gait about {}: {} (each shape s0 + eps*G(t)); enclosed area S = {} * pi\n",
            c.point_text,
            c.gaits.join(", "),
            d.area_over_pi
        ));
        t.push_str(&format!("curvature at the operating point: {}\n", triple(&d.curvature)));
        t.push_str(&format!(
            "displacement per cycle / (eps^2 pi), in the frame the body started in: {}\n",
            triple(&d.per_cycle)
        ));
        t.push_str(&format!("mean velocity / eps^2 (per unit time, period 2 pi): {}\n", triple(&d.mean_velocity)));
    }
    for (path, what) in files {
        t.push_str(&format!("wrote {}: {what}\n", path.display()));
    }
    t
}

fn latex(connection: &Connection, curvature: Option<&[RationalFunction; 3]>, cycle: Option<&Cycle>) -> String {
    let sub = |k: usize| if k == 2 { "\\theta".to_string() } else { COMPONENTS[k].to_string() };
    let shape = |j: usize| twistcar_algebra::latex_variable(&connection.shapes[j]);
    let mut t = String::from("\\begin{align*}\n");
    for (j, column) in connection.columns.iter().enumerate() {
        for (k, f) in column.iter().enumerate() {
            t.push_str(&format!(
                "A^{{{}}}_{{{}}} &= {} \\\\\n",
                sub(k),
                shape(j),
                rational_function_latex(&connection.shown(f))
            ));
        }
    }
    if let Some(f) = curvature {
        for (k, g) in f.iter().enumerate() {
            t.push_str(&format!("F^{{{}}} &= {} \\\\\n", sub(k), rational_function_latex(&connection.shown(g))));
        }
    }
    if let Some(c) = cycle {
        let q = |r: &Rational| rational_function_latex(&RationalFunction::constant(r.clone()));
        for (k, v) in c.displacement.per_cycle.iter().enumerate() {
            t.push_str(&format!("\\Delta {} &= {} \\, \\pi \\varepsilon^2 + O(\\varepsilon^3) \\\\\n", sub(k), q(v)));
        }
    }
    t.push_str("\\end{align*}\n");
    t
}

fn json(
    connection: &Connection,
    curvature: Option<&[RationalFunction; 3]>,
    cycle: Option<&Cycle>,
    point: &HashMap<String, Rational>,
    files: &[(PathBuf, String)],
) -> serde_json::Value {
    let components = |v: [String; 3]| -> serde_json::Value {
        COMPONENTS.iter().zip(v).map(|(n, s)| (n.to_string(), serde_json::Value::String(s))).collect()
    };
    let connection_json: serde_json::Map<String, serde_json::Value> = (0..3)
        .map(|k| {
            let by_shape: serde_json::Map<String, serde_json::Value> = connection
                .shapes
                .iter()
                .zip(&connection.columns)
                .map(|(s, column)| (s.clone(), serde_json::Value::String(connection.shown(&column[k]).to_string())))
                .collect();
            (COMPONENTS[k].to_string(), serde_json::Value::Object(by_shape))
        })
        .collect();
    let used: serde_json::Map<String, serde_json::Value> = connection
        .parameters()
        .into_iter()
        .filter_map(|n| point.get(&n).map(|v| (n, serde_json::Value::String(v.to_string()))))
        .collect();
    let mut doc = serde_json::json!({
        "model": connection.model_name,
        "kinematic": true,
        "shapes": connection.shapes,
        "convention": CONVENTION,
        "connection": connection_json,
        "pivots": connection.shown(&connection.pivots).to_string(),
        "parameters": used,
    });
    if let Some(f) = curvature {
        doc["curvature"] = components(f.clone().map(|g| connection.shown(&g).to_string()));
    }
    if let Some(c) = cycle {
        let d = &c.displacement;
        let exact = |v: &[Rational; 3]| components(v.clone().map(|q| q.to_string()));
        doc["operating_point"] = serde_json::Value::String(c.point_text.clone());
        doc["gait"] = serde_json::json!(c.gaits);
        doc["area_over_pi"] = serde_json::Value::String(d.area_over_pi.to_string());
        doc["curvature_at_operating_point"] = exact(&d.curvature);
        doc["displacement_per_cycle_over_eps2_pi"] = exact(&d.per_cycle);
        doc["mean_velocity_eps2"] = exact(&d.mean_velocity);
    }
    if !files.is_empty() {
        doc["files"] = files.iter().map(|(p, _)| serde_json::Value::String(p.display().to_string())).collect();
    }
    doc
}

/// The pictures and the sampled values, written into `dir`: (path, what it shows).
fn pictures(
    dir: &Path,
    connection: &Connection,
    curvature: &[RationalFunction; 3],
    point: &HashMap<String, Rational>,
    cycle: Option<&Cycle>,
    range: (f64, f64),
    resolution: usize,
) -> Result<Vec<(PathBuf, String)>, CliError> {
    let failed = |e: twistcar_geometry::GeometryError| CliError::failed(e.to_string());
    let at = connection.at_parameters(point).map_err(failed)?;
    let f = curvature.clone().map(|g| g.partial_eval(point).unwrap_or(g));
    let fine = ShapeGrid::sample(&at, &f, range, resolution).map_err(failed)?;
    let coarse = ShapeGrid::sample(&at, &f, range, (resolution / 4).max(5)).map_err(failed)?;
    twistcar_files::create_dir(dir).map_err(CliError::write)?;
    let shape_label = |j: usize| format!("{} [rad]", symbol(&connection.shapes[j]));
    let component_label = ["x", "y", "θ"];
    let mut paths: Vec<Series> = Vec::new();
    let mut marks = Vec::new();
    if let Some(c) = cycle {
        paths.push(Series::solid(format!("gait, ε = {}", crate::number_text(c.eps)), c.path.clone()));
        marks.push((c.origin, format!("operating point {}", c.point_text)));
    }
    let mut files = Vec::new();
    for k in 0..3 {
        // The row of -A for component k: the body's k-velocity is this field dotted with the
        // shape rates, so the arrows point where moving the shapes moves the body that way.
        let field: Vec<Vec<(f64, f64)>> = (0..coarse.axis.len())
            .map(|i| {
                (0..coarse.axis.len())
                    .map(|l| (-coarse.connection[k][0][i][l], -coarse.connection[k][1][i][l]))
                    .collect()
            })
            .collect();
        let plot = FieldPlot {
            title: format!(
                "{}: connection field of {} (ξ_{} = this field · shape rates)",
                connection.model_name, component_label[k], component_label[k]
            ),
            x_label: shape_label(0),
            y_label: shape_label(1),
            arrows: Some(OnGrid { axis: coarse.axis.clone(), values: field }),
            paths: paths.clone(),
            marks: marks.clone(),
            range,
            ..FieldPlot::default()
        };
        let path = dir.join(format!("connection_{}.svg", COMPONENTS[k]));
        plot.write_svg(&path, 600).map_err(CliError::figure)?;
        files.push((path, format!("the connection's vector field of {} (-A's row)", COMPONENTS[k])));
        let height: Vec<Vec<f64>> = fine.curvature[k].iter().map(|row| row.iter().map(|v| -v).collect()).collect();
        let unit = if k == 2 { "rad" } else { "length" };
        let plot = FieldPlot {
            title: format!(
                "{}: height function of {} (−F_{}: net {} per unit area enclosed counterclockwise)",
                connection.model_name, component_label[k], component_label[k], component_label[k]
            ),
            x_label: shape_label(0),
            y_label: shape_label(1),
            height: Some(OnGrid { axis: fine.axis.clone(), values: height }),
            height_label: format!("−F_{} [{unit} / rad²]", component_label[k]),
            paths: paths.clone(),
            marks: marks.clone(),
            range,
            ..FieldPlot::default()
        };
        let path = dir.join(format!("curvature_{}.svg", COMPONENTS[k]));
        plot.write_svg(&path, 600).map_err(CliError::figure)?;
        files.push((path, format!("the curvature's height function of {} (-F)", COMPONENTS[k])));
    }
    let csv = |grid: &ShapeGrid, columns: &[String], value: &dyn Fn(usize, usize) -> Vec<f64>| -> String {
        let mut t = format!("{},{},{}\n", grid.shapes[0], grid.shapes[1], columns.join(","));
        for (i, a) in grid.axis.iter().enumerate() {
            for (l, b) in grid.axis.iter().enumerate() {
                let row: Vec<String> =
                    [*a, *b].into_iter().chain(value(i, l)).map(twistcar_numeric::output::csv_number).collect();
                t.push_str(&row.join(","));
                t.push('\n');
            }
        }
        t
    };
    let columns: Vec<String> =
        (0..2).flat_map(|j| (0..3).map(move |k| (j, k))).map(|(j, k)| entry_name(connection, k, j)).collect();
    let a = &coarse.connection;
    let text = csv(&coarse, &columns, &|i, l| (0..2).flat_map(|j| (0..3).map(move |k| a[k][j][i][l])).collect());
    let path = dir.join("connection.csv");
    twistcar_files::write(&path, text.as_bytes()).map_err(CliError::write)?;
    files.push((path, "the connection sampled where its arrows are drawn".into()));
    let columns: Vec<String> = ["F_x", "F_y", "F_theta", "pivots"].map(String::from).to_vec();
    let text = csv(&fine, &columns, &|i, l| {
        vec![fine.curvature[0][i][l], fine.curvature[1][i][l], fine.curvature[2][i][l], fine.pivots[i][l]]
    });
    let path = dir.join("curvature.csv");
    twistcar_files::write(&path, text.as_bytes()).map_err(CliError::write)?;
    files.push((path, "the curvature and the pivots sampled on the colour maps' grid".into()));
    Ok(files)
}
