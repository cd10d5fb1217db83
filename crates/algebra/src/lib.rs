//! # twistcar-algebra
//!
//! The exact term algebra every coefficient of the project comes out of:
//!
//! - [`Polynomial`]: sparse multivariate polynomials over ℚ ([`Rational`] = `BigRational`) in
//!   named variables, canonical form;
//! - [`gcd`], [`content_in`], [`square_free`]: a real multivariate GCD (recursive primitive PRS),
//!   contents, primitive parts, Yun's square-free factorization;
//! - [`RationalFunction`]: quotients always in lowest terms with a normalized denominator;
//! - [`FactoredFraction`]: quotients over a factor base, GCD-free, for long expansions;
//! - [`FactoredNumber`]: its numbers' analogue at a parameter point, an integer over powers of
//!   integers registered in a per-computation [`NumberBase`];
//! - [`PoissonSeries`]: sums of c · t^j · cos(n t), c · t^j · sin(n t) over any [`Ring`], with
//!   product-to-sum multiplication, d/dt and ∫₀ᵗ in closed form;
//! - [`EpsSeries`]: truncated power series in ε over any ring, with inverse and Taylor
//!   compositions (sin, cos, exp, 1/(1+x));
//! - the plain text syntax ([`parse_expr`], `str::parse`) and printers (text, LaTeX);
//! - [`join`] and [`map_on_all_cores`]: two computations at once, and a map over many on all
//!   cores (a sum's two cofactor products and a large sum's level here, the display
//!   factorizations and printing, the expansions' independent halves in `twistcar-perturb`).
//!
//! It owns arithmetic only and must not know the twistcar or any other model: no formula of the
//! paper lives here. It is written here rather than taken from a CAS crate because it is the core
//! of the project — its representation (canonical sparse terms, Poisson keys) is what the
//! expansion's speed depends on — and it needs only num-bigint/num-rational underneath, and
//! rustc-hash for the hash maps keyed on our own monomials and polynomials (no chosen keys to
//! resist, so a fast non-cryptographic hash; see the product kernel), and smallvec for a
//! monomial's exponents (inline up to six variables, as in the paper's expansions and the
//! shipped models' five or six symbols: one heap allocation fewer per term; malloc and free
//! were a third of the torque expansion's samples).
//!
//! ```
//! use twistcar_algebra::RationalFunction;
//! let r: RationalFunction = "1/(1-alpha) - 1/(1-alpha)^2".parse().unwrap();
//! assert_eq!(r.to_string(), "-alpha/(1 - alpha)^2");
//! ```

#![warn(missing_docs)]
mod dense_division;
mod display;
mod eps;
mod exponent_box;
mod factored;
mod factored_number;
mod fixed_gcd;
mod gcd;
mod heap_division;
mod heugcd;
mod intpoly;
mod key_sums;
mod known_factors;
mod limits;
mod modular;
mod packed_monomial;
mod parallel;
mod parse;
mod poisson;
mod poly;
mod prime_field;
mod print;
mod product;
mod raised_sum;
mod ratfun;
mod rational_ops;
mod ring;
mod sliced_product;
mod wide;

pub use display::{clear_display_factors, display_factors, prepare_display_factors, PreparedDisplay};
pub use eps::EpsSeries;
pub use factored::FactoredFraction;
pub use factored_number::{FactoredNumber, NumberBase};
pub use gcd::{content_and_primitive, content_in, gcd, square_free};
pub use intpoly::big_gcd;
pub use limits::{CallRule, Limits};
pub use parallel::{join, map_on_all_cores};
pub use parse::{input_window, parse_expr, CallError, CallFn, Expr, ParseError, MAX_NESTING, MAX_NUMBER_DIGITS};
pub use poisson::{
    basis_rate_latex, basis_rate_name, rate_text, rate_value, PoissonKey, PoissonSeries, Rate, Trig, MAX_RATES,
};
pub use poly::Polynomial;
pub use prime_field::{spoil_image, with_prime, word_primes, ImageBasis, ModP, MAX_PRIMES};
pub use print::{latex_variable, polynomial_latex, polynomial_text, rational_function_latex, rational_function_text};
pub use ratfun::{AlgebraError, RationalFunction};
pub use ring::{rational, rational_to_f64, Field, Rational, Ring, ToF64};
