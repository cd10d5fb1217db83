//! Exact numbers from their images modulo word-sized primes: the Chinese remainder theorem and
//! rational reconstruction over as many primes as the numbers' sizes need, each rebuilt set
//! confirmed by two more primes' images (the modular angle expansion's, an independent
//! computation of the numbers the exact run gives at a point).

use std::collections::BTreeMap;
use twistcar_algebra::{join, word_primes, ImageBasis, Rational};

/// The numbers whose residues `image(p)` gives for each prime p (keyed by where they sit; a key
/// missing from an image is ≡ 0 there), rebuilt exactly; `None` where an image is unusable or
/// the primes run out (the caller then computes exactly). Images run two at a time, one per core.
pub(crate) fn rebuild<Slot: Ord + Copy + Send>(
    image: impl Fn(u64) -> Option<BTreeMap<Slot, u64>> + Sync,
) -> Option<BTreeMap<Slot, Rational>> {
    let primes = word_primes();
    // Every number seen so far with its residues, one per prime used; a number missing from an
    // image is ≡ 0 there.
    let mut basis = ImageBasis::default();
    let mut numbers: BTreeMap<Slot, Vec<u64>> = BTreeMap::new();
    // A number not rebuilt from the images so far (at first the last key, which the callers make
    // the highest order's, the largest); all are tried only once it can be.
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
                return Some(numbers.into_keys().zip(values).collect());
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
