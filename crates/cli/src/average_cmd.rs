//! `twistcar average`: the averaged slow dynamics (30)-(31) and the long-time laws.

use crate::expand_cmd::{ModeArg, TableFormat};
use crate::CliError;
use clap::Args;
use std::collections::HashMap;
use std::io::Write;
use twistcar_algebra::{rational_function_latex, rational_to_f64, Rational, RationalFunction};
use twistcar_perturb::{mean_speed, slow_dynamics, vbar_polynomial_text, SlowDynamics, VBAR};

/// Flags of `twistcar average`.
#[derive(Args, Debug)]
pub struct AverageArgs {
    /// Output format (markdown prints the LaTeX in a math block).
    #[arg(long, value_enum, default_value_t = TableFormat::Text)]
    format: TableFormat,
    /// Also solve (31) for vbar(t) at alpha and beta, e.g. alpha=1/5,beta=1/2 (with --eps and --vbar0).
    /// With --model: the model's parameter point (every parameter gives the eps^4 correction too).
    #[arg(long, value_name = "alpha=P/Q,beta=P/Q")]
    at: Option<String>,
    /// Average this model instead (a shipped name or a model file, with one momentum variable,
    /// through the general reduction): d vbar/dt = eps^2 a(vbar) with a the mean forward
    /// acceleration of its steady torque series from vx0 = vbar, in its own names (the paper's
    /// (31) and long-time laws are the twistcar's; the vbar(t) table is not printed).
    #[arg(long, value_name = "NAME|PATH")]
    model: Option<String>,
    /// Input amplitude for the vbar(t) table.
    #[arg(long, default_value_t = 0.25)]
    eps: f64,
    /// vbar(0) for the vbar(t) table, > 0.
    #[arg(long, default_value_t = 3.0)]
    vbar0: f64,
    /// Times of the vbar(t) table, comma-separated, >= 0.
    #[arg(long, value_delimiter = ',', default_value = "0,10,100,1000,3000", allow_hyphen_values = true)]
    times: Vec<f64>,
}

fn poly_eval(cs: &[RationalFunction], point: &HashMap<String, Rational>) -> Result<Vec<f64>, CliError> {
    cs.iter()
        .map(|c| c.eval_rational(point).map(|q| rational_to_f64(&q)).map_err(|e| CliError::usage(format!("--at: {e}"))))
        .collect()
}

fn horner(cs: &[f64], x: f64) -> f64 {
    cs.iter().rev().fold(0.0, |acc, c| acc * x + c)
}

/// `twistcar average`.
pub fn average(args: &AverageArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if !(args.eps.is_finite() && args.eps > 0.0 && args.eps < 1.0) {
        return Err(CliError::usage(format!("--eps {} is out of range: need 0 < eps < 1", args.eps)));
    }
    if !(args.vbar0.is_finite() && args.vbar0 > 0.0) {
        return Err(CliError::usage(format!("--vbar0 {} is out of range: need vbar0 > 0", args.vbar0)));
    }
    if let Some(t) = args.times.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
        return Err(CliError::usage(format!("--times: {t} is not a time >= 0")));
    }
    // The vehicle: the shipped twistcar's file unless --model names another; a model of the
    // paper's form takes the paper's averaging, any other the general one.
    let model = crate::model_arg::load_model(args.model.as_deref().unwrap_or("twistcar"))?;
    let mut problem = twistcar_perturb::Problem::new(model, twistcar_perturb::Input::Torque, 4);
    if problem.route() == twistcar_perturb::Route::General {
        let text = crate::average_model::average_model(problem.model, args.at.as_deref(), args.format)?;
        return out.write_all(text.as_bytes()).map_err(|e| CliError::failed(e.to_string()));
    }
    problem.mode = ModeArg::Steady.torque_mode();
    let plan = problem.plan().map_err(crate::problem_arg::problem_error)?;
    if plan.route() == twistcar_perturb::Route::General {
        return Err(CliError::usage(format!(
            "--model {}: the paper's averaged dynamics (30)-(31) need its torque series in closed form in the \
             parameters, and its (u, phi) rates are irrational there: not derived yet; \
             expand --model {} --input torque --at ... gives its steady series at a point",
            problem.model.name, problem.model.name
        )));
    }
    let e = match crate::problem_arg::expand_problem(&problem)?.solution {
        twistcar_perturb::Solution::Torque(e) => *e,
        _ => return Err(CliError::failed("the paper's route did not give the paper's torque series")),
    };
    let s = slow_dynamics(&e).map_err(|e| CliError::failed(e.to_string()))?;
    let table = match &args.at {
        None => None,
        Some(a) => {
            let names: Vec<&str> = problem.model.parameters.iter().map(String::as_str).collect();
            let point = crate::point::model_point("at", a, &names, &problem.model)?;
            let p = poly_eval(&s.inverse_rate, &point)?;
            let q = poly_eval(&s.implicit, &point)?;
            let rows: Vec<(f64, f64)> = args
                .times
                .iter()
                .map(|&t| (t, mean_speed(&|x| horner(&q, x), &|x| horner(&p, x), args.vbar0, args.eps, t)))
                .collect();
            Some(rows)
        }
    };
    let text = match args.format {
        TableFormat::Json => json(&s, &table, args),
        TableFormat::Text => text(&s, &table, args, &problem.model),
        TableFormat::Latex | TableFormat::Markdown => {
            let l = latex(&s);
            if args.format == TableFormat::Markdown {
                format!("$$\n{l}$$\n")
            } else {
                l
            }
        }
    };
    out.write_all(text.as_bytes()).map_err(|e| CliError::failed(e.to_string()))
}

fn text(
    s: &SlowDynamics,
    table: &Option<Vec<(f64, f64)>>,
    args: &AverageArgs,
    model: &twistcar_model::ModelFile,
) -> String {
    // The paper's wording for its phi (its output unchanged), the shape's name otherwise.
    let torque = match model.shapes[0].as_str() {
        "phi" => "steering torque tau = eps*sin(t) about phi0 = 0".to_string(),
        shape => format!("torque tau = eps*sin(t) on {shape} about {shape}0 = 0"),
    };
    let mut t = format!("# {}, {torque}: averaged mean speed vbar\n", model.name);
    t.push_str(&format!("(30) d vbar/dt = eps^2 a_v(vbar), a_v = {}\n", s.a_v));
    if let Some(a4) = &s.a_v4 {
        t.push_str(&format!("     next correction: + eps^4 a_v4(vbar), a_v4 = {a4}\n"));
    }
    if let Some(ok) = s.t2_consistent {
        t.push_str(&format!(
            "     check: the t^2 term of v_4 {} a_v a_v'/2\n",
            if ok { "equals" } else { "DIFFERS FROM" }
        ));
    }
    t.push_str(&format!("(31) Q(vbar) - Q(vbar0) = eps^2 t, Q = {}\n", vbar_polynomial_text(&s.implicit)));
    t.push_str(&format!(
        "long time: vbar ~ d_v t^({}), d_v = (({}) eps^2)^({})\n",
        s.growth_exponent, s.growth_factor, s.growth_exponent
    ));
    t.push_str(&format!(
        "amplitude of phi ~ d_phi t^({}), d_phi = eps*({})*d_v^({})\n",
        s.decay_exponent(&s.phi_amplitude),
        s.phi_amplitude.coefficient,
        s.phi_amplitude.exponent
    ));
    t.push_str(&format!(
        "amplitude of theta - mean ~ d_theta t^({}), d_theta = eps*({})*d_v^({})\n",
        s.decay_exponent(&s.theta_amplitude),
        s.theta_amplitude.coefficient,
        s.theta_amplitude.exponent
    ));
    t.push_str(&format!(
        "improved solution (Section 3.3), Table 2 with v0 -> {VBAR}(t) from (31):\n  phi ~ eps*(b_phi*sin(t) + c_phi*cos(t)), u ~ eps*(b_u*sin(t) + c_u*cos(t)),\n  theta ~ eps*(c_theta(v0) + b_theta*sin(t) - c_theta*cos(t))  (the mean stays fixed by theta(0) = 0)\n"
    ));
    for (name, r) in &s.improved {
        t.push_str(&format!("  {name}({VBAR}) = {r}\n"));
    }
    if let Some(rows) = table {
        t.push_str(&format!("t,vbar  (eps = {}, vbar0 = {})\n", args.eps, args.vbar0));
        for (time, v) in rows {
            t.push_str(&format!("{time},{v:.10}\n"));
        }
    }
    t
}

fn latex(s: &SlowDynamics) -> String {
    let poly = |cs: &[RationalFunction]| -> String {
        let terms: Vec<String> = cs
            .iter()
            .enumerate()
            .filter(|(_, c)| !twistcar_algebra::Ring::is_zero(*c))
            .map(|(k, c)| {
                let v = match k {
                    0 => String::new(),
                    1 => " \\bar v".into(),
                    _ => format!(" \\bar v^{{{k}}}"),
                };
                format!("\\left({}\\right){v}", rational_function_latex(c))
            })
            .collect();
        terms.join(" + ")
    };
    let lv = |r: &RationalFunction| rational_function_latex(r).replace(VBAR, "\\bar v");
    let mut t = String::from("\\begin{align*}\n");
    t.push_str(&format!("\\frac{{d\\bar v}}{{dt}} &= \\varepsilon^2 \\left({}\\right) \\\\\n", lv(&s.a_v)));
    t.push_str(&format!(
        "Q(\\bar v) - Q(\\bar v_0) &= \\varepsilon^2 t, \\quad Q(\\bar v) = {} \\\\\n",
        poly(&s.implicit)
    ));
    t.push_str(&format!(
        "\\bar v &\\approx d_v t^{{{}}}, \\quad d_v = \\left({} \\varepsilon^2\\right)^{{{}}} \\\\\n",
        s.growth_exponent,
        rational_function_latex(&s.growth_factor),
        s.growth_exponent
    ));
    t.push_str(&format!(
        "|\\phi| &\\approx d_\\phi t^{{{}}}, \\quad d_\\phi = \\varepsilon {} d_v^{{{}}} \\\\\n",
        s.decay_exponent(&s.phi_amplitude),
        rational_function_latex(&s.phi_amplitude.coefficient),
        s.phi_amplitude.exponent
    ));
    t.push_str(&format!(
        "|\\theta - \\bar\\theta| &\\approx d_\\theta t^{{{}}}, \\quad d_\\theta = \\varepsilon {} d_v^{{{}}}\n",
        s.decay_exponent(&s.theta_amplitude),
        rational_function_latex(&s.theta_amplitude.coefficient),
        s.theta_amplitude.exponent
    ));
    t.push_str("\\end{align*}\n");
    t
}

fn json(s: &SlowDynamics, table: &Option<Vec<(f64, f64)>>, args: &AverageArgs) -> String {
    let list = |cs: &[RationalFunction]| cs.iter().map(|c| c.to_string()).collect::<Vec<_>>();
    let law = |l: &twistcar_perturb::PowerLaw| {
        serde_json::json!({
            "coefficient": l.coefficient.to_string(),
            "vbar_exponent": l.exponent.to_string(),
            "t_exponent": s.decay_exponent(l).to_string(),
        })
    };
    let doc = serde_json::json!({
        "variable": VBAR,
        "a_v": s.a_v.to_string(),
        "a_v4": s.a_v4.as_ref().map(|x| x.to_string()),
        "t2_consistent": s.t2_consistent,
        "inverse_rate_coefficients": list(&s.inverse_rate),
        "implicit_coefficients": list(&s.implicit),
        "growth_factor": s.growth_factor.to_string(),
        "growth_exponent": s.growth_exponent.to_string(),
        "phi_amplitude": law(&s.phi_amplitude),
        "theta_amplitude": law(&s.theta_amplitude),
        "improved": s.improved.iter().map(|(n, r)| (n.to_string(), serde_json::Value::String(r.to_string()))).collect::<serde_json::Map<_, _>>(),
        "vbar_table": table.as_ref().map(|rows| serde_json::json!({
            "eps": args.eps,
            "vbar0": args.vbar0,
            "rows": rows.iter().map(|(t, v)| serde_json::json!({"t": t, "vbar": v})).collect::<Vec<_>>(),
        })),
    });
    format!("{}\n", serde_json::to_string_pretty(&doc).expect("json"))
}
