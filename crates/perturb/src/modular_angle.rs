//! The steering-angle expansion at a parameter point with the speed given, by images modulo
//! word-sized primes: every coefficient there is one rational number, so the expansion runs over
//! ℤ/p ([`twistcar_algebra::ModP`]) for as many primes as the coefficients' sizes need, and the
//! numbers are rebuilt by the Chinese remainder theorem and rational reconstruction, then checked
//! against two more primes' images. The input series (the reduction's functions under the input)
//! are formed once, exactly, and mapped to each prime; the images run two at a time, one per
//! core. The result is the exact expansion's, number for number; where an image is unusable (a
//! divisor ≡ 0 mod p) or the primes run out, `None`. `expand --at` took this route from order
//! 16 on until the exact numbers over a base of denominator integers ([`crate::expand_angle_from`])
//! became faster at every order a point allows (through 40, measured: docs/performance.md); it
//! stays as an independent computation of the same numbers, which the tests check that one against.

use crate::angle::{angle_from_inputs, angle_inputs, AngleExpansion, Configuration};
use crate::series::Series;
use std::collections::BTreeMap;
use twistcar_algebra::{
    with_prime, EpsSeries, FactoredFraction, ModP, PoissonKey, PoissonSeries, Rational, RationalFunction, Ring,
};
use twistcar_model::ReducedEquations;

/// Where one number sits: quantity, ε order, term.
type Slot = (usize, usize, PoissonKey);

/// The angle expansion at a point (`reduced` at the parameters, the speed `v0`) by images
/// modulo word-sized primes alone, or `None` where this route cannot give it (a coefficient that
/// is not a number, a divisor ≡ 0 modulo a prime, more than [`twistcar_algebra::MAX_PRIMES`]
/// primes needed). [`crate::expand_angle_from`] computes the same numbers exactly (faster).
pub fn expand_angle_modular(
    reduced: &ReducedEquations,
    configuration: Configuration,
    order: usize,
    v0: &Rational,
) -> Option<AngleExpansion> {
    let [phi, v, u, theta, vx, vy, tau] = modular_series(reduced, configuration, order, v0)?;
    Some(AngleExpansion { configuration, order, phi, v, u, theta, vx, vy, tau })
}

/// The seven series [φ − φ0, v, u, θ, v_x, v_y, τ].
fn modular_series(
    reduced: &ReducedEquations,
    configuration: Configuration,
    order: usize,
    v0: &Rational,
) -> Option<[Series; 7]> {
    // The input series once, exactly; each image maps their numbers.
    let inputs = angle_inputs::<FactoredFraction>(reduced, configuration, order).ok()?;
    let input_numbers: Vec<Rational> =
        inputs.coefficients().into_iter().map(|c| c.to_rational_function().as_constant()).collect::<Option<_>>()?;
    // The residues of every number of the image modulo p (read while p is set).
    let image = |p: u64| -> Option<BTreeMap<Slot, u64>> {
        with_prime(p, || {
            let values = ModP::images(&input_numbers.iter().collect::<Vec<_>>())?;
            let inputs = inputs.with_coefficients(values);
            let image = angle_from_inputs(&inputs, order, &ModP::from_rational(v0), &mut |_, _| {});
            let mut out = BTreeMap::new();
            for (q, s) in image.iter().enumerate() {
                for (k, ts) in s.coefficients().iter().enumerate() {
                    out.extend(ts.terms().map(|(key, c)| ((q, k, *key), c.residue())));
                }
            }
            Some(out)
        })
        .flatten()
    };
    let numbers = crate::images::rebuild(image)?;
    Some(assemble(numbers.iter(), order))
}

/// The seven series from their numbers.
fn assemble<'a>(numbers: impl Iterator<Item = (&'a Slot, &'a Rational)>, order: usize) -> [Series; 7] {
    let mut coefficients: [Vec<PoissonSeries<RationalFunction>>; 7] = Default::default();
    for (&(q, k, key), value) in numbers {
        let c = &mut coefficients[q];
        if c.len() <= k {
            c.resize(k + 1, PoissonSeries::zero());
        }
        c[k].add_term(key, RationalFunction::constant(value.clone()));
    }
    coefficients.map(|c| EpsSeries::new(c, order))
}
