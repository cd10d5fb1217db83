//! The Python emitter: plain Python 3 (math only), whose functions also take NumPy arrays.

use crate::ir::{
    factor_expr, factor_powers, inverse_name, power_name as factor_power, value_expr, Coefficient, Module, Needs,
    Quantity, Style,
};
use crate::text::{doc_latex_lines, Writer};
use std::collections::BTreeSet;

fn power_name(x: &str, k: u32) -> String {
    format!("{x}_{k}")
}

fn dd_constant(c: &str) -> String {
    format!("({c}, 0.0)")
}

fn dd_step(acc: &str, x: &str, a: &str) -> String {
    format!("_dd_step({acc}, {x}, {a})")
}

fn dd_mul(acc: &str, x: &str) -> String {
    format!("_dd_mul({acc}, {x})")
}

fn dd_value(e: &str) -> String {
    format!("_dd_value({e})")
}

const STYLE: Style = Style { power: power_name, dd_constant, dd_step, dd_mul, dd_value };

const PRELUDE: &str = r#"import math


class DomainError(ValueError):
    """A parameter is not finite, a denominator factor vanishes, or a coefficient overflows."""


def _is_array(x):
    return hasattr(x, "shape") and hasattr(x, "dtype")


def _check_finite(name, x):
    if _is_array(x):
        import numpy

        ok = bool(numpy.all(numpy.isfinite(x)))
    else:
        ok = math.isfinite(x)
    if not ok:
        raise DomainError(f"{name} = {x} is not a finite number")


def _nonzero(x, factor):
    if _is_array(x):
        import numpy

        bad = bool(numpy.any(x == 0))
    else:
        bad = x == 0
    if bad:
        raise DomainError(f"the denominator factor {factor} vanishes at this point")
    return x


def _finite(x, name):
    if _is_array(x):
        import numpy

        ok = bool(numpy.all(numpy.isfinite(x)))
    else:
        ok = math.isfinite(x)
    if not ok:
        raise DomainError(f"{name} overflows at this point")
    return x


def _split(a):
    c = 134217729.0 * a
    h = c - (c - a)
    return h, a - h


def _dd_step(acc, x, a):
    """One compensated Horner step acc * x + a (Graillat, Langlois and Louvet; Dekker's product)."""
    p = acc[0] * x
    ah, al = _split(acc[0])
    xh, xl = _split(x)
    pe = al * xl - (((p - ah * xh) - al * xh) - ah * xl)
    s = p + a[0]
    z = s - p
    se = (p - (s - z)) + (a[0] - z)
    return s, acc[1] * x + (pe + se + a[1])


def _dd_mul(acc, x):
    """The step acc * x of a zero coefficient (_dd_step with a = 0 without the exact sum)."""
    p = acc[0] * x
    ah, al = _split(acc[0])
    xh, xl = _split(x)
    return p, acc[1] * x + (al * xl - (((p - ah * xh) - al * xh) - ah * xl))


def _dd_value(a):
    return a[0] + a[1]


def _sin_cos(t):
    if _is_array(t):
        import numpy

        return numpy.sin(t), numpy.cos(t)
    return math.sin(t), math.cos(t)


def _exp(x):
    if _is_array(x):
        import numpy

        return numpy.exp(x)
    return math.exp(x)


class SeriesRangeWarning(RuntimeWarning):
    """A series evaluated where its last order's term is more than RANGE_TOLERANCE of its terms."""


# A series is out of its range where its eps^ORDER term is more than this share of the sum of
# its terms' magnitudes: the next order is then as large as the error this one promises.
RANGE_TOLERANCE = @TOLERANCE@
# False turns off the SeriesRangeWarning the evaluators give, once per process, the first time
# a series is evaluated out of its range.
RANGE_WARNINGS = True
_range_warned = False


def last_term_fraction(parts, eps):
    """|eps^N e_N| / sum_k |eps^k e_k| of one quantity's eps^k parts e_k(t), N the last index.

    0 where every term is 0 or their sum is not finite; arrays broadcast.
    """
    if _is_array(eps) or any(_is_array(e) for e in parts):
        import numpy

        terms = [numpy.abs(numpy.asarray(e) * numpy.asarray(eps) ** k) for k, e in enumerate(parts)]
        total = sum(terms)
        with numpy.errstate(invalid="ignore", divide="ignore"):
            return numpy.where((total > 0) & numpy.isfinite(total), terms[-1] / total, 0.0)
    terms = [abs(e * eps**k) for k, e in enumerate(parts)]
    total = sum(terms)
    return terms[-1] / total if total > 0 and math.isfinite(total) else 0.0


def _check_range(quantity, eps, t, parts):
    global _range_warned
    if _range_warned or not RANGE_WARNINGS:
        return
    fraction = last_term_fraction(parts, eps)
    if _is_array(fraction):
        import numpy

        if not numpy.any(fraction > RANGE_TOLERANCE):
            return
        i = int(numpy.argmax(fraction))
        eps_b, t_b, fraction_b = numpy.broadcast_arrays(eps, t, fraction)
        eps, t, fraction = float(eps_b.flat[i]), float(t_b.flat[i]), float(fraction_b.flat[i])
    elif not fraction > RANGE_TOLERANCE:
        return
    import warnings

    _range_warned = True
    warnings.warn(
        f"{__name__}: the series are outside their range at eps = {eps:g}, t = {t:g}: the eps^{ORDER} term of "
        f"{quantity} is {100 * fraction:.0f}% of its terms' sum there (more than the @PERCENT@% this warns at); "
        "use a smaller eps or t, or a higher order (warned once; RANGE_WARNINGS = False turns it off)",
        SeriesRangeWarning,
        stacklevel=3,
    )
"#;

/// The Python source of a module.
pub fn emit(m: &Module) -> String {
    let mut w = Writer::new("    ");
    w.line(&format!("\"\"\"{}", m.title));
    w.line("");
    w.line(&format!("Generated by `{}`; do not edit: change the generator and run that command.", m.command));
    w.line(&format!("Every series is exact through eps^{}. Functions take floats or NumPy arrays.", m.order));
    w.line("\"\"\"");
    w.line("");
    let prelude = PRELUDE
        .replace("@TOLERANCE@", &format!("{:?}", twistcar_numeric::SERIES_RANGE_TOLERANCE))
        .replace("@PERCENT@", &format!("{:.0}", 100.0 * twistcar_numeric::SERIES_RANGE_TOLERANCE));
    for l in prelude.lines() {
        w.line(l);
    }
    w.line("");
    for (i, f) in m.factors.iter().enumerate() {
        w.line(&format!("def _factor{i}({}):", m.parameters.join(", ")));
        w.indent();
        w.line(&format!("\"\"\"The factor {}.\"\"\"", f.text));
        for (x, k) in factor_powers(&f.poly, &m.parameters) {
            w.line(&format!("{} = {x} ** {k}", power_name(&x, k)));
        }
        w.line(&format!("return {}", factor_expr(&f.poly, &m.parameters, &STYLE)));
        w.dedent();
        w.line("");
        w.line("");
    }
    w.line(&format!("ORDER = {}", m.order));
    match m.phi0 {
        Some(phi0) => w.line(&format!("PHI0 = {}", crate::ir::phi0_literal(phi0, "math.pi"))),
        None => {
            w.line(&format!("# phi0 is symbolic: the coefficients take {} = tan(phi0/2)", crate::ir::SYMBOLIC_ARGUMENT))
        }
    }
    w.line("NAMES = (");
    w.indent();
    for c in &m.coefficients {
        w.line(&format!("\"{}\",", c.name));
    }
    w.dedent();
    w.line(")");
    w.line("");
    let args = m.arguments().join(", ");
    w.line("");
    w.line("class Coefficients:");
    w.indent();
    w.line("\"\"\"All coefficient functions at one parameter point; the evaluators take eps and t.\"\"\"");
    w.line("");
    w.line("__slots__ = (\"values\",)");
    w.line("");
    w.line("def __init__(self, values):");
    w.line("    self.values = values");
    for q in &m.quantities {
        w.line("");
        evaluator(&mut w, m, q);
    }
    w.dedent();
    w.line("");
    w.line("");
    w.line(&format!("def coefficients({args}):"));
    w.indent();
    w.line("\"\"\"Every coefficient function at once, sharing powers and denominator factors.\"\"\"");
    for x in m.arguments() {
        w.line(&format!("_check_finite(\"{x}\", {x})"));
    }
    define_derived(&mut w, m);
    define_needs(&mut w, m, &Needs::of(m, &m.coefficients));
    w.line("values = (");
    w.indent();
    for c in &m.coefficients {
        w.line(&format!("_finite({}, \"{}\"),", value_expr(c, m, &STYLE), c.name));
    }
    w.dedent();
    w.line(")");
    w.line("return Coefficients(values)");
    w.dedent();
    for c in &m.coefficients {
        w.line("");
        w.line("");
        single(&mut w, m, c, &args);
    }
    w.finish()
}

/// The constants the coefficients use that are not arguments (√D of series in Q(√D)).
fn define_derived(w: &mut Writer, m: &Module) {
    for (name, value, what) in &m.derived {
        w.line(&format!("{name} = {value:?}  # {what}, correctly rounded"));
    }
}

/// Definitions of everything `needs` lists; denominators checked for zero.
fn define_needs(w: &mut Writer, m: &Module, n: &Needs) {
    for (x, k) in &n.var_powers {
        w.line(&format!("{} = {x} ** {k}", power_name(x, *k)));
    }
    let args = m.parameters.join(", ");
    for i in &n.factors {
        let expr = format!("_factor{i}({args})");
        if n.inverted.contains(i) {
            w.line(&format!("f{i} = _nonzero({expr}, \"{}\")", m.factors[*i].text));
            w.line(&format!("inv_f{i} = 1.0 / f{i}"));
        } else {
            w.line(&format!("f{i} = {expr}"));
        }
    }
    for (i, e) in &n.powers {
        w.line(&format!("{} = f{i} ** {e}", factor_power(*i, *e)));
    }
    for (i, e) in &n.inverse_powers {
        w.line(&format!("{} = inv_f{i} ** {e}", inverse_name(*i, *e)));
    }
}

fn evaluator(w: &mut Writer, m: &Module, q: &Quantity) {
    w.line(&format!("def {}(self, eps, t):", q.name));
    w.indent();
    w.line(&format!("r\"\"\"{} through eps^{}:", q.description, m.order));
    w.line("");
    for l in doc_latex_lines(&q.latex) {
        w.line(&l);
    }
    w.line("\"\"\"");
    if q.terms.is_empty() {
        w.line("return 0.0 * eps * t");
        w.dedent();
        return;
    }
    w.line("c = self.values");
    let h = q.max_harmonic() as usize;
    let j = q.max_t_power() as usize;
    if h >= 1 {
        w.line("s1, c1 = _sin_cos(t)");
        w.line("sn = [0.0, s1]");
        w.line("cn = [1.0, c1]");
        if h >= 2 {
            w.line(&format!("for _ in range(2, {}):", h + 1));
            w.line("    sn.append(2.0 * c1 * sn[-1] - sn[-2])");
            w.line("    cn.append(2.0 * c1 * cn[-1] - cn[-2])");
        }
    }
    if j >= 1 {
        w.line("tp = [1.0, t]");
        if j >= 2 {
            w.line(&format!("for _ in range(2, {}):", j + 1));
            w.line("    tp.append(tp[-1] * t)");
        }
    }
    let rates = q.exponentials();
    if let Some(mu) = &m.rate_coefficients {
        let omega = m.oscillating.map(|(w, _)| w);
        for (i, x) in rates.iter().enumerate() {
            w.line(&format!("x{i} = {}", x.expr(mu, omega, &|f, a| python_call(f, a))));
        }
    }
    let top = q.max_eps();
    let present: BTreeSet<usize> = q.terms.iter().map(|t| t.eps).collect();
    for k in 0..=top {
        let parts: Vec<String> = q.terms.iter().filter(|t| t.eps == k).map(|t| t.product(&rates)).collect();
        if !parts.is_empty() {
            w.line(&format!("e{k} = {}", parts.join(" + ")));
        }
    }
    let mut acc = format!("e{top}");
    for k in (0..top).rev() {
        acc = if present.contains(&k) { format!("({acc}) * eps + e{k}") } else { format!("({acc}) * eps") };
    }
    if let Some(parts) = q.range_parts(m.order) {
        let parts: Vec<&str> = parts.iter().map(|p| p.as_deref().unwrap_or("0.0")).collect();
        w.line(&format!("_check_range(\"{}\", eps, t, ({}))", q.name, parts.join(", ")));
    }
    // Constant series still broadcast over array arguments.
    if h == 0 && j == 0 {
        w.line(&format!("return {acc} + 0.0 * t"));
    } else {
        w.line(&format!("return {acc}"));
    }
    w.dedent();
}

fn single(w: &mut Writer, m: &Module, c: &Coefficient, args: &str) {
    w.line(&format!("def {}({args}):", c.name));
    w.indent();
    w.line(&format!("r\"\"\"{}\"\"\"", twistcar_algebra::rational_function_latex(&c.value)));
    for x in m.arguments() {
        w.line(&format!("_check_finite(\"{x}\", {x})"));
    }
    define_derived(w, m);
    define_needs(w, m, &Needs::of(m, [c]));
    w.line(&format!("return _finite({}, \"{}\")", value_expr(c, m, &STYLE), c.name));
    w.dedent();
}

/// `_exp(a)`, and cos or sin through the prelude's `_sin_cos` (which serves NumPy arrays too).
fn python_call(f: &str, a: &str) -> String {
    match f {
        "cos" => format!("_sin_cos({a})[1]"),
        "sin" => format!("_sin_cos({a})[0]"),
        _ => format!("_{f}({a})"),
    }
}
