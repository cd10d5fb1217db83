//! The steering-angle expansion at a parameter point with the speed given, by images modulo
//! word-sized primes: every coefficient there is one rational number, so the expansion runs over
//! ℤ/p ([`twistcar_algebra::ModP`]) for as many primes as the coefficients' sizes need, and the
//! numbers are rebuilt by the Chinese remainder theorem and rational reconstruction, then checked
//! against two more primes' images. The input series (the reduction's functions under the input)
//! are formed once, exactly, and mapped to each prime; the images run two at a time, one per
//! core. The result is the exact expansion's, number for number; where an image is unusable (a
//! divisor ≡ 0 mod p) or the primes run out, `None` hands the work back to the exact run.

use crate::angle::{angle_from_inputs, angle_inputs, AngleExpansion, Configuration};
use crate::series::Series;
use std::collections::BTreeMap;
use twistcar_algebra::{
    join, with_prime, word_primes, EpsSeries, FactoredFraction, ImageBasis, ModP, PoissonKey, PoissonSeries, Rational,
    RationalFunction, Ring,
};
use twistcar_model::ReducedEquations;

/// Where one number sits: quantity, ε order, term.
type Slot = (usize, usize, PoissonKey);

/// The angle expansion at a point (`reduced` at the parameters, the speed `v0`) by images
/// modulo word-sized primes alone, or `None` where this route cannot give it (a coefficient that
/// is not a number, a divisor ≡ 0 modulo a prime, more than [`twistcar_algebra::MAX_PRIMES`]
/// primes needed). [`crate::expand_angle_from`] takes it from order 16 on and falls back to
/// the exact arithmetic.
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
    let primes = word_primes();
    // Every number seen so far with its residues, one per prime used; a number missing from an
    // image is ≡ 0 there.
    let mut basis = ImageBasis::default();
    let mut numbers: BTreeMap<Slot, Vec<u64>> = BTreeMap::new();
    // A number not rebuilt from the images so far (at first the last: τ's highest order, the
    // largest); all are tried only once it can be.
    let mut probe: Option<Slot> = None;
    // Numbers rebuilt, waiting for the next images to confirm them.
    let mut rebuilt: Option<Vec<Rational>> = None;
    // Images two primes at a time, one per core.
    for pair in primes.chunks_exact(2) {
        let (a, b) = join(|| image(pair[0]), || image(pair[1]));
        let images = [(pair[0], a?), (pair[1], b?)];
        if let Some(values) = rebuilt.take() {
            // Both new images must agree with every number (and hold no other).
            let agrees = images.iter().all(|(p, residues)| {
                residues.keys().all(|slot| numbers.contains_key(slot))
                    && numbers
                        .keys()
                        .zip(&values)
                        .all(|(slot, q)| ImageBasis::agrees(q, residues.get(slot).copied().unwrap_or(0), *p))
            });
            if agrees {
                return Some(assemble(numbers.keys().zip(values), order));
            }
        }
        for (p, residues) in images {
            let used = basis.primes().len();
            for (slot, images) in numbers.iter_mut() {
                images.push(residues.get(slot).copied().unwrap_or(0));
            }
            for (slot, r) in residues {
                numbers.entry(slot).or_insert_with(|| {
                    let mut images = vec![0; used];
                    images.push(r);
                    images
                });
            }
            basis.push(p);
        }
        let ready = match probe.as_ref().or(numbers.keys().next_back()) {
            Some(slot) => basis.rational(&numbers[slot]).is_some(),
            None => true,
        };
        if !ready {
            continue;
        }
        // Rebuild every number, the last (largest) first.
        let mut values = Vec::with_capacity(numbers.len());
        probe = None;
        for (slot, images) in numbers.iter().rev() {
            match basis.rational(images) {
                Some(q) => values.push(q),
                None => {
                    probe = Some(*slot);
                    break;
                }
            }
        }
        if probe.is_none() {
            values.reverse();
            rebuilt = Some(values);
        }
    }
    None
}

/// The seven series from their numbers.
fn assemble<'a>(numbers: impl Iterator<Item = (&'a Slot, Rational)>, order: usize) -> [Series; 7] {
    let mut coefficients: [Vec<PoissonSeries<RationalFunction>>; 7] = Default::default();
    for (&(q, k, key), value) in numbers {
        let c = &mut coefficients[q];
        if c.len() <= k {
            c.resize(k + 1, PoissonSeries::zero());
        }
        c[k].add_term(key, RationalFunction::constant(value));
    }
    coefficients.map(|c| EpsSeries::new(c, order))
}
