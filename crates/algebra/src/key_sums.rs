//! Contributions to a series' coefficients, gathered per key and summed as the coefficient ring
//! prefers: one after another ([`Ring::add`]), or together ([`Ring::sum_all`]) where
//! [`Ring::SUMS_TOGETHER`] says that pairwise sums would raise a growing partial sum to a
//! common denominator again at every new factor.

use crate::ring::Ring;
use rustc_hash::FxHashMap;
use std::hash::Hash;

/// Items kept per key before they are summed together: bounds the products alive at once.
const GATHERED: usize = 32;

/// The sums per key of the contributions added so far.
pub(crate) enum KeySums<K, C> {
    /// Each key's running sum.
    Running(FxHashMap<K, C>),
    /// Each key's contributions, summed together every [`GATHERED`] items and at the end.
    Gathered(FxHashMap<K, Vec<C>>),
}

impl<K: Hash + Eq, C: Ring> KeySums<K, C> {
    /// No contributions yet.
    pub fn new() -> Self {
        if C::SUMS_TOGETHER {
            Self::Gathered(FxHashMap::default())
        } else {
            Self::Running(FxHashMap::default())
        }
    }

    /// Adds `c` (or −c) to the sum of `key`.
    pub fn add(&mut self, key: K, c: C, negate: bool) {
        match self {
            Self::Running(map) => match map.get_mut(&key) {
                Some(old) => old.add_in_place(&c, negate),
                None => {
                    map.insert(key, if negate { c.neg() } else { c });
                }
            },
            Self::Gathered(map) => {
                let parts = map.entry(key).or_default();
                parts.push(if negate { c.neg() } else { c });
                if parts.len() == GATHERED {
                    let sum = C::sum_all(std::mem::take(parts));
                    parts.push(sum);
                }
            }
        }
    }

    /// Adds `c` (or −c) to the sum of `key`, copying it only where the key is new or its
    /// contributions are gathered (a product that goes to two keys is copied once, not twice).
    pub fn add_ref(&mut self, key: K, c: &C, negate: bool) {
        match self {
            Self::Running(map) => match map.get_mut(&key) {
                Some(old) => old.add_in_place(c, negate),
                None => {
                    map.insert(key, if negate { c.neg() } else { c.clone() });
                }
            },
            Self::Gathered(_) => self.add(key, c.clone(), negate),
        }
    }

    /// Each key with its sum (zero sums included), in no particular order.
    pub fn into_sums(self) -> Vec<(K, C)> {
        let [sums] = Self::into_sums_of([self]);
        sums
    }

    /// [`KeySums::into_sums`] of each, the gathered contributions of all summed together by one
    /// [`Ring::sum_each`] (so that one large key's sum need not wait for another's).
    pub fn into_sums_of<const N: usize>(all: [Self; N]) -> [Vec<(K, C)>; N] {
        let mut keys: Vec<(usize, K)> = Vec::new();
        let mut groups: Vec<Vec<C>> = Vec::new();
        let mut out: [Vec<(K, C)>; N] = std::array::from_fn(|_| Vec::new());
        for (i, sums) in all.into_iter().enumerate() {
            match sums {
                Self::Running(map) => out[i].extend(map),
                Self::Gathered(map) => {
                    for (k, parts) in map {
                        keys.push((i, k));
                        groups.push(parts);
                    }
                }
            }
        }
        for ((i, k), sum) in keys.into_iter().zip(C::sum_each(groups)) {
            out[i].push((k, sum));
        }
        out
    }
}
