//! Model files: a vehicle as TOML (the format of docs/models.md). Loading checks everything a
//! user can get wrong — syntax, sizes, names, symmetry, rank, determinacy — and says where, by
//! key, row and column; it never panics on a file's content.

use crate::body::BodyFrameModel;
use crate::shape::{trig_reduce_in, ShapeFunction, COS, SIN};
use serde::Deserialize;
use std::collections::{BTreeMap, HashMap};
use std::fmt;
use twistcar_algebra::{
    parse_expr, rational, Expr, Field, Limits, ParseError, Polynomial, Rational, RationalFunction, Ring,
};

/// Largest model file read (a model is a few kilobytes).
pub const MAX_MODEL_FILE: usize = 1 << 20;

/// A model file as written: every entry an expression string.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawModel {
    name: String,
    #[serde(default)]
    description: String,
    parameters: Vec<String>,
    shapes: Vec<String>,
    mass: Vec<Vec<String>>,
    constraints: Vec<Vec<String>>,
    damping: Option<Vec<Vec<String>>>,
    velocity_terms: Option<Vec<String>>,
    #[serde(default)]
    defaults: BTreeMap<String, String>,
    #[serde(default)]
    /// Each a string (the interval) or a table `{ interval = "...", meaning = "..." }`.
    domains: BTreeMap<String, toml::Value>,
}

/// A loaded, checked model: M(s), W(s), D(s) and optionally B(s, v) as exact rational functions
/// of the parameters and `cos_<shape>`, `sin_<shape>` (and, in B, the velocity names).
#[derive(Clone, Debug)]
pub struct ModelFile {
    /// The model's name.
    pub name: String,
    /// What it is.
    pub description: String,
    /// Parameter names.
    pub parameters: Vec<String>,
    /// Shape-angle names; the body velocities are vx, vy, thetadot, then `<shape>dot` each.
    pub shapes: Vec<String>,
    /// M(s), n × n, symmetric.
    pub mass: Vec<Vec<RationalFunction>>,
    /// W(s), m × n, of rank m.
    pub constraints: Vec<Vec<RationalFunction>>,
    /// D(s), n × n, symmetric (zero when the file has none).
    pub damping: Vec<Vec<RationalFunction>>,
    /// B(s, v) as written in the file, if it gives one.
    pub velocity_terms: Option<Vec<RationalFunction>>,
    /// Values for `simulate`.
    pub defaults: BTreeMap<String, Rational>,
    /// Where parameters make physical sense (`[domains]`, in the order of `parameters`): points
    /// outside are refused, and sign verdicts (stability) sample inside. A parameter the table
    /// leaves out is taken as positive by the verdicts and is not checked.
    pub domains: Vec<crate::ParameterDomain>,
    /// The entries as written (parsed, not simplified), for numerical evaluation that shares
    /// nothing with the symbolic reduction but the parser.
    pub written: WrittenEntries,
}

/// A model file's entries as parsed expressions in the parameters, the shapes (through
/// `cos(s)`, `sin(s)`) and, in B, the velocities.
#[derive(Clone, Debug)]
pub struct WrittenEntries {
    /// M(s).
    pub mass: Vec<Vec<Expr>>,
    /// W(s).
    pub constraints: Vec<Vec<Expr>>,
    /// D(s), if given.
    pub damping: Option<Vec<Vec<Expr>>>,
    /// B(s, v), if given.
    pub velocity_terms: Option<Vec<Expr>>,
}

/// Torques that leave an acceleration undetermined ([`ModelFile::check_torque_determined`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum UndeterminedTorque {
    /// This shape alone cannot carry a torque: no inertia in its direction.
    Shape(String),
    /// These shapes together cannot.
    Shapes(Vec<String>),
}

impl fmt::Display for UndeterminedTorque {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Shape(s) => write!(
                f,
                "a torque on {s} leaves its acceleration undetermined: [M W^T; W 0] on the body velocities and \
                 {s}dot is singular at generic states (no inertia in its direction); prescribe its angle instead \
                 (--input angle, --gait)"
            ),
            Self::Shapes(all) => write!(
                f,
                "torques on {} leave the accelerations undetermined: [M W^T; W 0] on the body velocities and \
                 their rates is singular at generic states; prescribe an angle instead",
                all.join(", ")
            ),
        }
    }
}

impl std::error::Error for UndeterminedTorque {}

/// What is wrong with a model file, and where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelFileError {
    /// The file (or shipped model) name.
    pub source: String,
    /// Key, row and column, e.g. "mass, row 2, column 3"; empty for syntax errors.
    pub place: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ModelFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.place.is_empty() {
            write!(f, "{}: {}", self.source, self.message)
        } else {
            write!(f, "{}: {}: {}", self.source, self.place, self.message)
        }
    }
}

impl std::error::Error for ModelFileError {}

/// Names a model may not give its parameters or shapes: the velocities, the reduced variables
/// and the inputs the engine uses.
const RESERVED: [&str; 12] = ["vx", "vy", "thetadot", "t", "eps", "v", "u", "tau", "v0", "vx0", "theta", "pi"];

fn cell(key: &str, row: usize, col: Option<usize>) -> String {
    match col {
        Some(c) => format!("{key}, row {}, column {}", row + 1, c + 1),
        None => format!("{key}, entry {}", row + 1),
    }
}

/// The largest entries a model may have: the reduction multiplies entries together many times, so
/// a 4,000-digit constant (found by the fuzz harness) costs half a minute where physics needs a
/// few digits.
pub const ENTRY_LIMITS: EntryLimits = EntryLimits { digits: 40, degree: 16, terms: 64 };

/// Bounds on one entry of a model file (numerator and denominator each).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EntryLimits {
    /// Decimal digits of any coefficient's numerator or denominator.
    pub digits: usize,
    /// Degree in any one variable.
    pub degree: u32,
    /// Number of terms.
    pub terms: usize,
}

/// An entry past [`ENTRY_LIMITS`].
#[derive(Clone, Debug, PartialEq, Eq)]
enum EntryTooLarge {
    Terms(usize),
    Degree(u32, String),
    Digits(usize),
}

impl fmt::Display for EntryTooLarge {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let l = ENTRY_LIMITS;
        match self {
            Self::Terms(n) => write!(f, "has {n} terms, more than a model entry may have ({})", l.terms),
            Self::Degree(d, v) => write!(f, "has degree {d} in {v}, more than a model entry may have ({})", l.degree),
            Self::Digits(n) => {
                write!(f, "has a {n}-digit number, more than a model entry may have ({} digits)", l.digits)
            }
        }
    }
}

fn entry_size(r: &RationalFunction) -> Result<(), EntryTooLarge> {
    let l = ENTRY_LIMITS;
    for p in [r.numer(), r.denom()] {
        if p.len() > l.terms {
            return Err(EntryTooLarge::Terms(p.len()));
        }
        for v in p.variables() {
            if p.degree_in(v) > l.degree {
                return Err(EntryTooLarge::Degree(p.degree_in(v), v.clone()));
            }
        }
        for (_, c) in p.terms() {
            let digits = c.numer().to_string().trim_start_matches('-').len().max(c.denom().to_string().len());
            if digits > l.digits {
                return Err(EntryTooLarge::Digits(digits));
            }
        }
    }
    Ok(())
}

/// A `[domains]` entry of the wrong form.
#[derive(Clone, Debug, PartialEq, Eq)]
enum DomainEntryError {
    /// `interval` or `meaning` is not a string.
    NotText(&'static str),
    UnknownKey(String),
    NoInterval,
    WrongForm,
}

impl fmt::Display for DomainEntryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotText(key) => write!(f, "{key} must be a string"),
            Self::UnknownKey(k) => write!(f, "unknown key '{k}' (an entry has interval and, optionally, meaning)"),
            Self::NoInterval => f.write_str("needs interval = \"LOW < NAME < HIGH\""),
            Self::WrongForm => {
                f.write_str("must be a string like \"0 < NAME < 1\" or a table { interval = ..., meaning = ... }")
            }
        }
    }
}

/// A `[domains]` entry: `"0 < a < 1"`, or `{ interval = "0 < a < 1", meaning = "what a is" }`.
fn domain_entry(entry: &toml::Value) -> Result<(&str, Option<&str>), DomainEntryError> {
    fn text<'v>(v: &'v toml::Value, key: &'static str) -> Result<&'v str, DomainEntryError> {
        v.as_str().ok_or(DomainEntryError::NotText(key))
    }
    match entry {
        toml::Value::String(s) => Ok((s, None)),
        toml::Value::Table(t) => {
            if let Some(k) = t.keys().find(|k| *k != "interval" && *k != "meaning") {
                return Err(DomainEntryError::UnknownKey(k.clone()));
            }
            let interval = t.get("interval").ok_or(DomainEntryError::NoInterval)?;
            Ok((text(interval, "interval")?, t.get("meaning").map(|m| text(m, "meaning")).transpose()?))
        }
        _ => Err(DomainEntryError::WrongForm),
    }
}

/// A TOML error as its line, column and message, the message cut to 120 characters: toml's own
/// text quotes the whole offending line, which may be 200 KB (a long array) or a file that is
/// no model at all (`/proc/self/environ`).
fn toml_error(e: &toml::de::Error, text: &str) -> String {
    let mut message: String = e.message().trim().replace('\n', " ");
    if message.chars().count() > 120 {
        message = message.chars().take(117).collect::<String>() + "...";
    }
    match e.span() {
        Some(span) => {
            let before = text.get(..span.start.min(text.len())).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.chars().rev().take_while(|&c| c != '\n').count() + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}

/// Why the constraints or the mass do not make a vehicle at generic states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum GenericRankError {
    /// The m rows have rank below m.
    RowsDependent(usize),
    /// [M Wᵀ; W 0] on the body velocities is singular.
    Undetermined,
}

impl fmt::Display for GenericRankError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::RowsDependent(m) => {
                write!(f, "the {m} rows have rank < {m} at generic states: a row is a combination of the others")
            }
            Self::Undetermined => f.write_str(
                "the accelerations are not determined: [M W^T; W 0] on the body velocities is singular at generic \
                 states (no mass or inertia in a free direction of the body?)",
            ),
        }
    }
}

/// `cos_<s>` and `sin_<s>` of a shape.
pub fn trig_names(shape: &str) -> (String, String) {
    (format!("cos_{shape}"), format!("sin_{shape}"))
}

impl ModelFile {
    /// Parses and checks a model file; `source` names it in errors.
    pub fn parse(source: &str, text: &str) -> Result<Self, ModelFileError> {
        let fail = |place: String, message: String| ModelFileError { source: source.to_string(), place, message };
        if text.len() > MAX_MODEL_FILE {
            return Err(fail(String::new(), format!("larger than {MAX_MODEL_FILE} bytes")));
        }
        let raw: RawModel = toml::from_str(text).map_err(|e| fail(String::new(), toml_error(&e, text)))?;
        let identifier = |s: &str| {
            s.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
                && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        };
        if raw.name.trim().is_empty() {
            return Err(fail("name".into(), "is empty".into()));
        }
        if raw.shapes.is_empty() {
            return Err(fail("shapes".into(), "needs at least one shape angle".into()));
        }
        let mut seen: Vec<&str> = Vec::new();
        for (key, list) in [("parameters", &raw.parameters), ("shapes", &raw.shapes)] {
            for (i, name) in list.iter().enumerate() {
                let place = cell(key, i, None);
                if !identifier(name) {
                    return Err(fail(place, format!("'{name}' is not a name (ASCII letters, digits, '_')")));
                }
                if RESERVED.contains(&name.as_str())
                    || name.starts_with("cos_")
                    || name.starts_with("sin_")
                    || name.ends_with("dot")
                {
                    return Err(fail(place, format!("'{name}' is reserved by the engine; choose another name")));
                }
                if seen.contains(&name.as_str()) {
                    return Err(fail(place, format!("'{name}' is declared twice")));
                }
                seen.push(name);
            }
        }
        let k = raw.shapes.len();
        let n = 3 + k;
        let velocities = velocity_names(&raw.shapes);
        let mut allowed: Vec<String> = raw.parameters.clone();
        for s in &raw.shapes {
            let (c, si) = trig_names(s);
            allowed.extend([c, si]);
        }
        let mut allowed_b = allowed.clone();
        allowed_b.extend(velocities.iter().cloned());
        let expr = |text: &str, place: String, names: &[String]| -> Result<RationalFunction, ModelFileError> {
            let value = evaluate(text, &raw.shapes).map_err(|e| fail(place.clone(), format!("{e} in \"{text}\"")))?;
            entry_size(&value).map_err(|e| fail(place.clone(), e.to_string()))?;
            if let Some(v) = value.variables().into_iter().find(|v| !names.contains(v)) {
                return Err(fail(place, format!("unknown name '{v}' (declared: {})", names.join(", "))));
            }
            Ok(value)
        };
        let matrix = |key: &str, rows: &[Vec<String>], want_rows: Option<usize>| {
            if let Some(r) = want_rows {
                if rows.len() != r {
                    return Err(fail(key.into(), format!("has {} rows, need n = 3 + {k} = {r}", rows.len())));
                }
            }
            let mut out = Vec::new();
            for (i, row) in rows.iter().enumerate() {
                if row.len() != n {
                    return Err(fail(
                        format!("{key}, row {}", i + 1),
                        format!(
                            "has {} entries, need n = 3 + {k} = {n} (vx, vy, thetadot, {})",
                            row.len(),
                            velocities[3..].join(", ")
                        ),
                    ));
                }
                let r: Result<Vec<_>, _> =
                    row.iter().enumerate().map(|(j, e)| expr(e, cell(key, i, Some(j)), &allowed)).collect();
                out.push(r?);
            }
            Ok(out)
        };
        let mass = matrix("mass", &raw.mass, Some(n))?;
        let constraints = matrix("constraints", &raw.constraints, None)?;
        let damping = match &raw.damping {
            Some(d) => matrix("damping", d, Some(n))?,
            None => vec![vec![RationalFunction::zero(); n]; n],
        };
        for (key, m) in [("mass", &mass), ("damping", &damping)] {
            for (i, row) in m.iter().enumerate() {
                for (j, entry) in row.iter().enumerate().skip(i + 1) {
                    if !trig_zero(&entry.sub(&m[j][i]), &raw.shapes) {
                        return Err(fail(
                            cell(key, i, Some(j)),
                            format!("is not symmetric: row {}, column {} differs", j + 1, i + 1),
                        ));
                    }
                }
            }
        }
        let m_rows = constraints.len();
        if m_rows == 0 || m_rows >= n {
            return Err(fail("constraints".into(), format!("has {m_rows} rows, need 1 <= m < n = {n}")));
        }
        let velocity_terms = match &raw.velocity_terms {
            Some(b) if b.len() != n => {
                return Err(fail("velocity_terms".into(), format!("has {} entries, need n = {n}", b.len())))
            }
            Some(b) => Some(
                b.iter()
                    .enumerate()
                    .map(|(i, e)| expr(e, cell("velocity_terms", i, None), &allowed_b))
                    .collect::<Result<Vec<_>, _>>()?,
            ),
            None => None,
        };
        let mut defaults = BTreeMap::new();
        for (name, text) in &raw.defaults {
            let place = format!("defaults.{name}");
            if !raw.parameters.contains(name) {
                return Err(fail(place, format!("'{name}' is not a declared parameter")));
            }
            let q =
                expr(text, place.clone(), &[])?.as_constant().ok_or_else(|| fail(place, "must be a number".into()))?;
            defaults.insert(name.clone(), q);
        }
        for name in raw.domains.keys() {
            if !raw.parameters.contains(name) {
                return Err(fail(format!("domains.{name}"), format!("'{name}' is not a declared parameter")));
            }
        }
        let domains = raw
            .parameters
            .iter()
            .filter_map(|name| raw.domains.get(name).map(|entry| (name, entry)))
            .map(|(name, entry)| {
                let place = format!("domains.{name}");
                let (text, meaning) = domain_entry(entry).map_err(|e| fail(place.clone(), e.to_string()))?;
                let mut d = crate::ParameterDomain::parse(name, text).map_err(|e| fail(place, e.to_string()))?;
                if let Some(m) = meaning {
                    d.meaning = m.to_string();
                }
                Ok(d)
            })
            .collect::<Result<Vec<_>, _>>()?;
        for d in &domains {
            if let Some(q) = defaults.get(&d.name) {
                d.check(q).map_err(|e| fail(format!("defaults.{}", d.name), e.to_string()))?;
            }
        }
        // Every entry parsed above, so these parses succeed; errors are mapped all the same.
        let parsed = |key: &str, rows: &[Vec<String>]| -> Result<Vec<Vec<Expr>>, ModelFileError> {
            rows.iter()
                .enumerate()
                .map(|(i, row)| {
                    row.iter()
                        .enumerate()
                        .map(|(j, e)| parse_expr(e).map_err(|err| fail(cell(key, i, Some(j)), err.to_string())))
                        .collect()
                })
                .collect()
        };
        let written = WrittenEntries {
            mass: parsed("mass", &raw.mass)?,
            constraints: parsed("constraints", &raw.constraints)?,
            damping: raw.damping.as_deref().map(|d| parsed("damping", d)).transpose()?,
            velocity_terms: raw
                .velocity_terms
                .as_deref()
                .map(|b| parsed("velocity_terms", &[b.to_vec()]).map(|mut rows| rows.remove(0)))
                .transpose()?,
        };
        let model = Self {
            written,
            name: raw.name,
            description: raw.description,
            parameters: raw.parameters,
            shapes: raw.shapes,
            mass,
            constraints,
            damping,
            velocity_terms,
            defaults,
            domains,
        };
        crate::mass_check::check_positive_semidefinite(&model.mass, &model.parameters, &model.shapes, &model.defaults)
            .map_err(|e| fail("mass".into(), e.to_string()))?;
        model.check_generic_rank().map_err(|e| fail("constraints".into(), e.to_string()))?;
        Ok(model)
    }

    /// vx, vy, thetadot, then `<shape>dot` for each shape.
    pub fn velocity_names(&self) -> Vec<String> {
        velocity_names(&self.shapes)
    }

    /// W has rank m, and the accelerations are determined under angle input (every shape
    /// prescribed), at generic states (exact arithmetic at two rational points; a coincidence
    /// at one point is not an error). A shape direction without inertia is allowed: only a
    /// torque on it is refused ([`Self::check_torque_determined`]).
    fn check_generic_rank(&self) -> Result<(), GenericRankError> {
        let m = self.constraints.len();
        let rank_ok = self.generic_points().iter().any(|point| {
            let at = |r: &RationalFunction| r.eval_rational(point).ok();
            let w: Option<Vec<Vec<Rational>>> =
                self.constraints.iter().map(|row| row.iter().map(at).collect()).collect();
            w.is_some_and(|w| rank(w) == m)
        });
        if !rank_ok {
            return Err(GenericRankError::RowsDependent(m));
        }
        if !self.determined_with(&[]) {
            return Err(GenericRankError::Undetermined);
        }
        Ok(())
    }

    /// Two rational points of generic parameters and shapes.
    fn generic_points(&self) -> Vec<HashMap<String, Rational>> {
        [(rational(2, 7), (rational(3, 5), rational(4, 5))), (rational(3, 11), (rational(5, 13), rational(12, 13)))]
            .into_iter()
            .map(|(p, (c, s))| {
                let mut point: HashMap<String, Rational> =
                    self.parameters.iter().map(|q| (q.clone(), p.clone())).collect();
                for sh in &self.shapes {
                    let (cn, sn) = trig_names(sh);
                    point.insert(cn, c.clone());
                    point.insert(sn, s.clone());
                }
                point
            })
            .collect()
    }

    /// Whether the accelerations are determined with the shapes `free` (indices) driven by
    /// torques and the others prescribed: [M_JJ W_Jᵀ; W_J 0] invertible at a generic point, J the
    /// body velocities and those shapes' rates.
    fn determined_with(&self, free: &[usize]) -> bool {
        let columns: Vec<usize> = (0..3).chain(free.iter().map(|l| 3 + l)).collect();
        let (j, m) = (columns.len(), self.constraints.len());
        self.generic_points().iter().any(|point| {
            let at = |r: &RationalFunction| r.eval_rational(point).ok();
            let big: Option<Vec<Vec<Rational>>> = (0..j + m)
                .map(|a| {
                    (0..j + m)
                        .map(|b| match (a < j, b < j) {
                            (true, true) => at(&self.mass[columns[a]][columns[b]]),
                            (true, false) => at(&self.constraints[b - j][columns[a]]),
                            (false, true) => at(&self.constraints[a - j][columns[b]]),
                            (false, false) => Some(rational(0, 1)),
                        })
                        .collect()
                })
                .collect();
            big.is_some_and(|big| rank(big) == j + m)
        })
    }

    /// Refuses torques on `torqued` (shape names; the other shapes held) where the
    /// accelerations they leave free are not determined: a shape direction without inertia
    /// (a massless wheel platform, say) can be prescribed but not driven by a torque.
    pub fn check_torque_determined(&self, torqued: &[String]) -> Result<(), UndeterminedTorque> {
        let index = |name: &String| self.shapes.iter().position(|s| s == name);
        let free: Vec<usize> = torqued.iter().filter_map(index).collect();
        if self.determined_with(&free) {
            return Ok(());
        }
        // Name the shape that cannot carry a torque (alone), else the set.
        Err(match free.iter().find(|&&l| !self.determined_with(&[l])) {
            Some(&l) => UndeterminedTorque::Shape(self.shapes[l].clone()),
            None => UndeterminedTorque::Shapes(torqued.to_vec()),
        })
    }

    /// B(s, v) derived from the kinetic energy ½ vᵀ M v (Euler–Poincaré on SE(2) with shapes):
    /// with μ = M v = (px, py, pθ, …) and ω = thetadot, B_body = (Ṁ v)_body + (−ω py, ω px,
    /// py vx − px vy), B_sᵢ = (Ṁ v)_sᵢ − ½ vᵀ (∂M/∂sᵢ) v, Ṁ = Σ (∂M/∂sᵢ) ṡᵢ.
    pub fn derived_velocity_terms(&self) -> Vec<RationalFunction> {
        let n = self.mass.len();
        let v: Vec<RationalFunction> = self.velocity_names().iter().map(|s| RationalFunction::var(s)).collect();
        let mat_vec = |a: &[Vec<RationalFunction>], x: &[RationalFunction]| -> Vec<RationalFunction> {
            a.iter()
                .map(|row| row.iter().zip(x).fold(RationalFunction::zero(), |acc, (e, y)| acc.add(&e.mul(y))))
                .collect()
        };
        let dots = |x: &[RationalFunction], y: &[RationalFunction]| {
            x.iter().zip(y).fold(RationalFunction::zero(), |acc, (a, b)| acc.add(&a.mul(b)))
        };
        let dm: Vec<Vec<Vec<RationalFunction>>> = self
            .shapes
            .iter()
            .map(|s| self.mass.iter().map(|row| row.iter().map(|e| d_dshape(e, s)).collect()).collect())
            .collect();
        let mut mdot_v = vec![RationalFunction::zero(); n];
        for (i, dmi) in dm.iter().enumerate() {
            let term = mat_vec(dmi, &v);
            for (acc, t) in mdot_v.iter_mut().zip(term) {
                *acc = acc.add(&t.mul(&v[3 + i]));
            }
        }
        let mu = mat_vec(&self.mass, &v);
        let (vx, vy, w) = (&v[0], &v[1], &v[2]);
        let (px, py) = (&mu[0], &mu[1]);
        let mut b = mdot_v;
        b[0] = b[0].sub(&w.mul(py));
        b[1] = b[1].add(&w.mul(px));
        b[2] = b[2].add(&py.mul(vx)).sub(&px.mul(vy));
        let half = rational(1, 2);
        for (i, dmi) in dm.iter().enumerate() {
            b[3 + i] = b[3 + i].sub(&dots(&v, &mat_vec(dmi, &v)).scale(&half));
        }
        b.iter().map(|e| trig_canonical(e, &self.shapes)).collect()
    }

    /// B as the reduction uses it: the file's, or the derived one; and whether the file's (if
    /// given) equals the derived one.
    pub fn velocity_terms_used(&self) -> (Vec<RationalFunction>, Option<bool>) {
        let derived = self.derived_velocity_terms();
        match &self.velocity_terms {
            Some(b) => {
                let same = b.iter().zip(&derived).all(|(x, y)| trig_zero(&x.sub(y), &self.shapes));
                (b.clone(), Some(same))
            }
            None => (derived, None),
        }
    }

    /// The model in the form the reduction of (5)–(12) takes today: one shape, four velocities,
    /// two constraints, no damping. Other models are refused by name, with what they have.
    pub fn to_body_frame(&self) -> Result<BodyFrameModel, ModelFileError> {
        let fail = |message: String| ModelFileError { source: self.name.clone(), place: String::new(), message };
        let (k, m) = (self.shapes.len(), self.constraints.len());
        if k != 1 || m != 2 {
            return Err(fail(format!(
                "the symbolic reduction handles one shape and two constraints so far; this model has {k} shape(s) and {m} constraint(s)"
            )));
        }
        if self.damping.iter().flatten().any(|e| !e.is_zero()) {
            return Err(fail("the symbolic reduction does not handle damping yet".into()));
        }
        // The paper's reduction works with polynomial W and M (Bareiss determinants); entries with
        // denominators go to the general reduction instead.
        let polynomial = |rows: &[Vec<RationalFunction>]| rows.iter().flatten().all(RationalFunction::is_polynomial);
        if !polynomial(&self.constraints) || !polynomial(&self.mass) {
            return Err(fail(
                "the symbolic reduction of the paper's form needs polynomial mass and constraint entries; this model has denominators".into(),
            ));
        }
        let shape = &self.shapes[0];
        let (c, s) = trig_names(shape);
        let rename: HashMap<String, String> =
            [(c, COS.to_string()), (s, SIN.to_string()), (format!("{shape}dot"), "phidot".to_string())].into();
        let to_sf = |r: &RationalFunction| -> Result<ShapeFunction, ModelFileError> {
            let num = r.numer().rename(&rename);
            let den = r.denom().rename(&rename);
            RationalFunction::new(num, den).map(ShapeFunction::new).map_err(|e| fail(e.to_string()))
        };
        let row4 = |row: &[RationalFunction]| -> Result<[ShapeFunction; 4], ModelFileError> {
            Ok([to_sf(&row[0])?, to_sf(&row[1])?, to_sf(&row[2])?, to_sf(&row[3])?])
        };
        let (b, _) = self.velocity_terms_used();
        let zero = ShapeFunction::poly(Polynomial::zero());
        Ok(BodyFrameModel {
            name: self.name.clone(),
            parameters: self.parameters.clone(),
            constraints: [row4(&self.constraints[0])?, row4(&self.constraints[1])?],
            mass: [row4(&self.mass[0])?, row4(&self.mass[1])?, row4(&self.mass[2])?, row4(&self.mass[3])?],
            velocity_terms: row4(&b)?,
            forcing: [zero.clone(), zero.clone(), zero, ShapeFunction::poly(Polynomial::one())],
            domains: self.domains.clone(),
        })
    }
}

fn velocity_names(shapes: &[String]) -> Vec<String> {
    let mut v: Vec<String> = ["vx", "vy", "thetadot"].map(String::from).to_vec();
    v.extend(shapes.iter().map(|s| format!("{s}dot")));
    v
}

/// One entry: the algebra's syntax, `cos(s)`, `sin(s)` of a shape s as the variables cos_s, sin_s.
fn evaluate(text: &str, shapes: &[String]) -> Result<RationalFunction, ParseError> {
    let e = parse_expr(text)?;
    e.to_rational_function_with(&Limits::default(), &|f, arg, position| {
        let bad = |message: String| ParseError { message, position };
        if f != "cos" && f != "sin" {
            return Err(bad(format!("unknown function '{f}' (only cos and sin of a shape angle)")));
        }
        match arg {
            Expr::Name(s, _) if shapes.contains(s) => Ok(RationalFunction::var(&format!("{f}_{s}"))),
            _ => Err(bad(format!("{f}() takes a shape angle, one of: {}", shapes.join(", ")))),
        }
    })
}

/// ∂/∂s = −sin s ∂/∂cos s + cos s ∂/∂sin s.
fn d_dshape(e: &RationalFunction, shape: &str) -> RationalFunction {
    let (c, s) = trig_names(shape);
    e.derivative(&c).mul(&RationalFunction::var(&s).neg()).add(&e.derivative(&s).mul(&RationalFunction::var(&c)))
}

/// Numerator and denominator with sin² = 1 − cos² for every shape.
fn trig_canonical(e: &RationalFunction, shapes: &[String]) -> RationalFunction {
    let reduce = |p: &Polynomial| {
        shapes.iter().fold(p.clone(), |acc, s| {
            let (c, si) = trig_names(s);
            trig_reduce_in(&acc, &c, &si)
        })
    };
    RationalFunction::new(reduce(e.numer()), reduce(e.denom())).unwrap_or_else(|_| e.clone())
}

/// Zero modulo sin² + cos² = 1 for every shape.
fn trig_zero(e: &RationalFunction, shapes: &[String]) -> bool {
    shapes
        .iter()
        .fold(e.numer().clone(), |acc, s| {
            let (c, si) = trig_names(s);
            trig_reduce_in(&acc, &c, &si)
        })
        .is_zero()
}

/// Rank of a rational matrix by Gaussian elimination.
fn rank(mut a: Vec<Vec<Rational>>) -> usize {
    let rows = a.len();
    let cols = a.first().map_or(0, Vec::len);
    let mut r = 0;
    for c in 0..cols {
        let Some(p) = (r..rows).find(|&i| !a[i][c].is_zero()) else { continue };
        a.swap(r, p);
        let inv = a[r][c].inv().unwrap_or_else(|| rational(0, 1));
        for i in 0..rows {
            if i != r && !a[i][c].is_zero() {
                let f = a[i][c].mul(&inv);
                let pivot = a[r].clone();
                for (x, y) in a[i].iter_mut().zip(&pivot) {
                    *x = x.sub(&f.mul(y));
                }
            }
        }
        r += 1;
    }
    r
}
