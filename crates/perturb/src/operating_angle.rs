//! The operating angle s0 of the driven shape: any angle whose cosine and sine are rational, so
//! that cos(s0 + x) = cos s0 cos x − sin s0 sin x stays exact. Such an angle is a rational point
//! (a/c, b/c) of the unit circle, a² + b² = c² — a Pythagorean triple, so the type is three
//! integers and `Copy`, like the paper's [`Configuration`] it generalizes.

use crate::angle::Configuration;
use std::fmt;
use twistcar_algebra::{rational, Rational};

/// s0 with cos s0 = a/c, sin s0 = b/c (a² + b² = c², gcd(a, b, c) = 1, c > 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct OperatingAngle {
    a: i64,
    b: i64,
    c: i64,
}

/// The largest |a|, |b|, c accepted: their squares stay far inside i64.
const LARGEST: i64 = 1 << 30;

/// Why a text or a point gives no operating angle with exact cosine and sine.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AngleError {
    /// atan2's numbers are too large to scale to integers here.
    TooLarge,
    /// atan2(0, 0).
    NoAngle,
    /// The point (x, y) = (a, b)/g lies at the irrational distance √(a² + b²) from 0.
    Irrational {
        /// (y, x) as given.
        point: Box<(Rational, Rational)>,
        /// The point's integer coordinates, reduced.
        a: i64,
        /// See `a`.
        b: i64,
    },
    /// The text is none of the forms read.
    Unknown {
        /// The text.
        text: String,
    },
    /// atan2 was given one number.
    OneNumber {
        /// The text.
        text: String,
    },
    /// A part of atan2 is not an exact number (with the parser's reason, where it has one).
    NotANumber {
        /// The text.
        text: String,
        /// The part.
        part: String,
        /// Why it does not parse.
        reason: Option<String>,
    },
}

impl std::fmt::Display for AngleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::TooLarge => f.write_str("atan2(y, x): the numbers are too large"),
            Self::NoAngle => f.write_str("atan2(0, 0) has no angle"),
            Self::Irrational { point, a, b } => write!(
                f,
                "atan2({}, {}): the cosine and sine of this angle are not rational ({b}^2 + {a}^2 = {} is not a \
                 square); the expansion needs them exact, e.g. atan2(4, 3) or atan2(5, 12)",
                point.0,
                point.1,
                a * a + b * b
            ),
            Self::Unknown { text } => write!(f, "{text:?}: give 0, pi, pi/2, -pi/2 or atan2(Y, X) (e.g. atan2(4, 3))"),
            Self::OneNumber { text } => write!(f, "{text:?}: atan2 takes two numbers, Y and X"),
            Self::NotANumber { text, part, reason: Some(e) } => {
                write!(f, "{text:?}: {part:?} is not an exact number ({e})")
            }
            Self::NotANumber { text, part, reason: None } => write!(f, "{text:?}: {part:?} is not an exact number"),
        }
    }
}

impl std::error::Error for AngleError {}

impl OperatingAngle {
    /// s0 = 0.
    pub const ZERO: Self = Self { a: 1, b: 0, c: 1 };
    /// s0 = π.
    pub const PI: Self = Self { a: -1, b: 0, c: 1 };

    /// The angle of the point (x, y) = (xn/xd, yn/yd), atan2(y, x), if its distance from the
    /// origin is rational and nonzero.
    pub fn atan2(y: &Rational, x: &Rational) -> Result<Self, AngleError> {
        // (x, y) ∝ (X, Y) integers: scale by the denominators' product.
        let scale = Rational::from_integer(x.denom() * y.denom());
        let small = |v: &Rational| i64::try_from((v * &scale).to_integer()).ok().filter(|v| v.abs() <= LARGEST);
        let (Some(mut a), Some(mut b)) = (small(x), small(y)) else {
            return Err(AngleError::TooLarge);
        };
        if a == 0 && b == 0 {
            return Err(AngleError::NoAngle);
        }
        let g = gcd(a.unsigned_abs(), b.unsigned_abs()) as i64;
        a /= g;
        b /= g;
        let square = a * a + b * b;
        let c = (square as f64).sqrt().round() as i64;
        let c = (c - 1..=c + 1).find(|r| *r > 0 && r * r == square).ok_or_else(|| AngleError::Irrational {
            point: Box::new((y.clone(), x.clone())),
            a,
            b,
        })?;
        Ok(Self { a, b, c })
    }

    /// Reads `0`, `pi`, `-pi`, `pi/2`, `-pi/2`, `3*pi/2`, or `atan2(Y, X)` with Y, X exact numbers
    /// (integers, fractions, decimals) whose point (X, Y) lies at a rational distance from 0.
    pub fn parse(text: &str) -> Result<Self, AngleError> {
        let compact: String = text.chars().filter(|c| !c.is_whitespace()).collect();
        let quarter = |a, b| Ok(Self { a, b, c: 1 });
        match compact.as_str() {
            "0" => return Ok(Self::ZERO),
            "pi" | "-pi" => return Ok(Self::PI),
            "pi/2" | "-3*pi/2" => return quarter(0, 1),
            "-pi/2" | "3*pi/2" => return quarter(0, -1),
            _ => {}
        }
        let inner = compact
            .strip_prefix("atan2(")
            .and_then(|r| r.strip_suffix(')'))
            .ok_or_else(|| AngleError::Unknown { text: text.to_string() })?;
        let (y, x) = inner.split_once(',').ok_or_else(|| AngleError::OneNumber { text: text.to_string() })?;
        let number = |s: &str| -> Result<Rational, AngleError> {
            let not_a_number =
                |reason: Option<String>| AngleError::NotANumber { text: text.to_string(), part: s.to_string(), reason };
            let r: twistcar_algebra::RationalFunction = s.parse().map_err(|e| not_a_number(Some(format!("{e}"))))?;
            r.as_constant().ok_or_else(|| not_a_number(None))
        };
        Self::atan2(&number(y)?, &number(x)?)
    }

    /// cos s0.
    pub fn cos(self) -> Rational {
        rational(self.a, self.c)
    }

    /// sin s0.
    pub fn sin(self) -> Rational {
        rational(self.b, self.c)
    }

    /// s0 in radians, in (−π, π].
    pub fn radians(self) -> f64 {
        (self.b as f64).atan2(self.a as f64)
    }

    /// Whether sin s0 = 0 (s0 = 0 or π): there the locked vehicle moves straight and the
    /// expansion keeps the paper's symmetry (odd orders of the mean motion vanish).
    pub fn is_straight(self) -> bool {
        self.b == 0
    }

    /// The paper's configuration, at s0 = 0 or π.
    pub fn configuration(self) -> Option<Configuration> {
        match (self.a, self.b) {
            (1, 0) => Some(Configuration::Zero),
            (-1, 0) => Some(Configuration::Pi),
            _ => None,
        }
    }
}

impl From<Configuration> for OperatingAngle {
    fn from(c: Configuration) -> Self {
        match c {
            Configuration::Zero => Self::ZERO,
            Configuration::Pi => Self::PI,
        }
    }
}

/// The name [`OperatingAngle::parse`] reads back: `0`, `pi`, `pi/2`, `-pi/2` or `atan2(b, a)` in
/// lowest terms.
impl fmt::Display for OperatingAngle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.a, self.b) {
            (1, 0) => f.write_str("0"),
            (-1, 0) => f.write_str("pi"),
            (0, 1) => f.write_str("pi/2"),
            (0, -1) => f.write_str("-pi/2"),
            (a, b) => write!(f, "atan2({b}, {a})"),
        }
    }
}

fn gcd(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_and_the_point_is_on_the_unit_circle() {
        for text in ["0", "pi", "pi/2", "-pi/2", "atan2(4, 3)", "atan2(-12, 5)", "atan2(3, -4)"] {
            let s0 = OperatingAngle::parse(text).unwrap();
            assert_eq!(s0.to_string().replace(' ', ""), text.replace(' ', ""));
            assert_eq!(s0.cos() * s0.cos() + s0.sin() * s0.sin(), rational(1, 1));
            assert!((s0.radians().cos() - twistcar_algebra::rational_to_f64(&s0.cos())).abs() < 1e-15, "{text}");
            assert!((s0.radians().sin() - twistcar_algebra::rational_to_f64(&s0.sin())).abs() < 1e-15, "{text}");
        }
    }

    #[test]
    fn equivalent_spellings_give_one_angle() {
        let p = |t: &str| OperatingAngle::parse(t).unwrap();
        assert_eq!(p("atan2(8, 6)"), p("atan2(4,3)"));
        assert_eq!(p("atan2(4/5, 3/5)"), p("atan2(4, 3)"));
        assert_eq!(p("atan2(0.8, 0.6)"), p("atan2(4, 3)"));
        assert_eq!(p("atan2(1, 0)"), p("pi/2"));
        assert_eq!(p("atan2(0, -2)"), OperatingAngle::PI);
        assert_eq!(p("-pi"), OperatingAngle::PI);
        assert_eq!(p("3*pi/2"), p("-pi/2"));
        assert_eq!(OperatingAngle::from(Configuration::Pi).configuration(), Some(Configuration::Pi));
        assert_eq!(p("pi/2").configuration(), None);
    }

    #[test]
    fn irrational_cosines_and_nonsense_are_refused_with_the_reason() {
        let e = OperatingAngle::parse("atan2(1, 1)").unwrap_err();
        assert!(matches!(e, AngleError::Irrational { a: 1, b: 1, .. }), "{e:?}");
        let text = e.to_string();
        assert!(text.contains("not rational") && text.contains("atan2(4, 3)"), "{text}");
        let says = |t: &str, what: &str| {
            let e = OperatingAngle::parse(t).unwrap_err().to_string();
            assert!(e.contains(what), "{t}: {e}");
        };
        says("atan2(0, 0)", "no angle");
        says("pi/3", "atan2(Y, X)");
        says("atan2(1)", "two numbers");
        says("atan2(x, 1)", "not an exact number");
        assert!(OperatingAngle::parse("atan2(1e300, 1)").is_err());
        assert_eq!(OperatingAngle::parse("atan2(99999999999999999999, 1)"), Err(AngleError::TooLarge));
    }
}
