//! Sparse products summed slice by slice: the product's monomials partitioned by their first few
//! exponents, each slice's terms summed in a hash map small enough to stay in cache.
//!
//! One hash map over a whole sparse product (the sleigh's numerators at order 5: a million terms
//! out, a hundred million products in) misses the cache on nearly every product. But the first m
//! exponents of a product monomial are the sums of its factors' first m exponents, so grouping
//! each operand's terms by those prefixes ([`SlicePlan`]) names, for every output prefix, the
//! pairs of groups that contribute to it and to nothing else. Each slice is then summed alone, its
//! map cleared and reused, and the slices come out in descending order with only each slice
//! sorted. m is the deepest split whose group pairs stay few against the products (their
//! bookkeeping is per pair, the summing per product). Slices being independent, a large
//! product's runs of slices are summed on the idle cores ([`crate::parallel`]).

use crate::exponent_box::{ExponentBox, MAX_BOX_VARS};
use crate::packed_monomial::{descending_by, Packing};
use rustc_hash::FxHashMap;
use std::collections::hash_map::Entry;

/// At least this many products per pair of groups (else the split is too fine to pay).
const PRODUCTS_PER_PAIR: usize = 128;

/// A slice's flat array takes at most this many bytes (it stays in cache and is reused).
const FLAT_BYTES: usize = 1 << 21;

/// Below this many products one map over the whole product stays in cache: no split.
const LEAST_PRODUCTS: usize = 1 << 15;

/// From this many products on, runs of slices are summed on the idle cores (slices are
/// independent); below it a thread costs more than it saves.
const PARALLEL_PRODUCTS: usize = 1 << 21;

/// A product shared among cores is cut into this many runs of about equal work (so a run's
/// uneven cost still shares the cores).
const RUNS: usize = 8;

/// One slice: its pairs of groups (output prefix, a's group, b's group), one prefix.
type Slice<'p> = &'p [(u64, u32, u32)];

/// An operand's terms grouped by the first m fields of their packed keys.
struct Groups {
    /// (prefix, the group's term indices), prefixes distinct and descending.
    groups: Vec<(u64, Vec<u32>)>,
    /// Each group's least and greatest exponent in each of the other fields (field m + f at f).
    bounds: Vec<([u32; MAX_BOX_VARS], [u32; MAX_BOX_VARS])>,
}

impl Groups {
    fn new(keys: &[u64], fields: &Fields) -> Self {
        let mut order: Vec<u32> = (0..keys.len() as u32).collect();
        if !descending_by(keys, |k| *k) {
            order.sort_unstable_by_key(|&i| std::cmp::Reverse(keys[i as usize]));
        }
        let mut groups: Vec<(u64, Vec<u32>)> = Vec::new();
        for i in order {
            let prefix = keys[i as usize] >> fields.shift;
            match groups.last_mut() {
                Some((p, members)) if *p == prefix => members.push(i),
                _ => groups.push((prefix, vec![i])),
            }
        }
        let bounds = groups
            .iter()
            .map(|(_, members)| {
                let (mut low, mut high) = ([u32::MAX; MAX_BOX_VARS], [0u32; MAX_BOX_VARS]);
                for &i in members {
                    for f in 0..fields.rest {
                        let e = fields.get(keys[i as usize], f);
                        low[f] = low[f].min(e);
                        high[f] = high[f].max(e);
                    }
                }
                (low, high)
            })
            .collect();
        Self { groups, bounds }
    }
}

/// The fields after the first m of a packed key: how to read them and put them back.
struct Fields {
    packing: Packing,
    /// Bits below the prefix.
    shift: u32,
    /// The prefix's field count.
    m: usize,
    /// The fields below the prefix.
    rest: usize,
}

impl Fields {
    /// Field m + f of key k.
    fn get(&self, k: u64, f: usize) -> u32 {
        self.packing.field(k, self.m + f) as u32
    }
}

/// Distinct prefixes of the first m fields among sorted-or-not keys.
fn distinct_prefixes(keys: &[u64], shift: u32) -> usize {
    if descending_by(keys, |k| *k) {
        1 + keys.windows(2).filter(|w| w[0] >> shift != w[1] >> shift).count()
    } else {
        let mut prefixes: Vec<u64> = keys.iter().map(|k| k >> shift).collect();
        prefixes.sort_unstable();
        prefixes.dedup();
        prefixes.len()
    }
}

/// The split of one product into slices: both operands' groups and, per output prefix in
/// descending order, the pairs of groups that sum into it.
pub(crate) struct SlicePlan {
    fields: Fields,
    a: Groups,
    b: Groups,
    /// (output prefix, index into `a.groups`, index into `b.groups`), prefixes descending.
    pairs: Vec<(u64, u32, u32)>,
}

impl SlicePlan {
    /// The deepest split of n packed fields worth making for operands with keys `ka`, `kb`
    /// (packed by `packing`, so that key sums are product keys); None where no split pays.
    pub(crate) fn choose(packing: Packing, n: usize, ka: &[u64], kb: &[u64]) -> Option<Self> {
        let work = ka.len().checked_mul(kb.len())?;
        if !(2..=MAX_BOX_VARS).contains(&n) || work < LEAST_PRODUCTS {
            return None;
        }
        let shift = |m: usize| packing.field_bits() * (n - m) as u32;
        let pays = |m: usize| {
            let pairs = distinct_prefixes(ka, shift(m)).saturating_mul(distinct_prefixes(kb, shift(m)));
            pairs.saturating_mul(PRODUCTS_PER_PAIR) <= work
        };
        let m = (1..n).take_while(|&m| pays(m)).last()?;
        let fields = Fields { packing, shift: shift(m), m, rest: n - m };
        let (a, b) = (Groups::new(ka, &fields), Groups::new(kb, &fields));
        let mut pairs = Vec::with_capacity(a.groups.len() * b.groups.len());
        for (ia, (pa, _)) in a.groups.iter().enumerate() {
            for (ib, (pb, _)) in b.groups.iter().enumerate() {
                pairs.push((pa + pb, ia as u32, ib as u32));
            }
        }
        pairs.sort_unstable_by_key(|p| std::cmp::Reverse(p.0));
        Some(Self { fields, a, b, pairs })
    }

    /// The product's terms (key, sum), keys descending, sums that `is_zero` left out: each slice
    /// summed alone, `add(sum, i, j)` adding the product of a's term i and b's term j. A slice
    /// whose box of remaining exponents is small against its products is summed in a flat array
    /// over that box (as [`crate::product`]'s dense grid), others in a hash map.
    pub(crate) fn sum<S: Clone + Send + Sync>(
        &self,
        ka: &[u64],
        kb: &[u64],
        zero: S,
        add: impl Fn(&mut S, usize, usize) + Sync,
        is_zero: impl Fn(&S) -> bool + Sync,
    ) -> Vec<(u64, S)> {
        let runs = if self.products(&self.pairs) < PARALLEL_PRODUCTS { 1 } else { RUNS };
        self.sum_in_runs(runs, ka, kb, &zero, &add, &is_zero)
    }

    /// [`Self::sum`] in `runs` runs of slices of about equal work, in order, shared among the
    /// idle cores.
    fn sum_in_runs<S: Clone + Send + Sync>(
        &self,
        runs: usize,
        ka: &[u64],
        kb: &[u64],
        zero: &S,
        add: &(impl Fn(&mut S, usize, usize) + Sync),
        is_zero: &(impl Fn(&S) -> bool + Sync),
    ) -> Vec<(u64, S)> {
        let slices: Vec<Slice<'_>> = self.slices().collect();
        if runs < 2 {
            return self.sum_slices(&slices, ka, kb, zero, add, is_zero);
        }
        let work = self.products(&self.pairs);
        let mut cut: Vec<&[Slice<'_>]> = Vec::with_capacity(runs);
        let (mut from, mut in_run) = (0, 0);
        for (i, pairs) in slices.iter().enumerate() {
            in_run += self.products(pairs);
            if in_run * runs >= work || i + 1 == slices.len() {
                cut.push(&slices[from..=i]);
                (from, in_run) = (i + 1, 0);
            }
        }
        crate::parallel::map_on_all_cores(&cut, |run| self.sum_slices(run, ka, kb, zero, add, is_zero)).concat()
    }

    /// The products of the given pairs of groups.
    fn products(&self, pairs: &[(u64, u32, u32)]) -> usize {
        pairs.iter().map(|&(_, ga, gb)| self.a.groups[ga as usize].1.len() * self.b.groups[gb as usize].1.len()).sum()
    }

    /// [`Self::sum`] of the given slices, in their order.
    fn sum_slices<S: Clone>(
        &self,
        slices: &[Slice<'_>],
        ka: &[u64],
        kb: &[u64],
        zero: &S,
        add: &impl Fn(&mut S, usize, usize),
        is_zero: &impl Fn(&S) -> bool,
    ) -> Vec<(u64, S)> {
        let mut out: Vec<(u64, S)> = Vec::new();
        let mut map: FxHashMap<u64, S> = FxHashMap::default();
        let mut flat: Vec<S> = Vec::new();
        for &pairs in slices {
            let prefix = pairs[0].0;
            match self.flat_box::<S>(pairs) {
                Some(slice_box) => {
                    flat.resize(slice_box.volume(), zero.clone());
                    for &(_, ga, gb) in pairs {
                        let (oa, ob) =
                            (self.offsets(&slice_box, &self.a, ga, ka), self.offsets(&slice_box, &self.b, gb, kb));
                        let base = self.base(&slice_box, ga, gb);
                        let (ta, tb) = (&self.a.groups[ga as usize].1, &self.b.groups[gb as usize].1);
                        for (&i, &x) in ta.iter().zip(&oa) {
                            for (&j, &y) in tb.iter().zip(&ob) {
                                add(&mut flat[base + x + y], i as usize, j as usize);
                            }
                        }
                    }
                    for (index, sum) in flat.iter_mut().enumerate().rev() {
                        if !is_zero(sum) {
                            let rest = slice_box.exponents(index);
                            let key = rest
                                .iter()
                                .fold(prefix, |k, e| (k << self.fields.packing.field_bits()) | u64::from(*e));
                            out.push((key, std::mem::replace(sum, zero.clone())));
                        }
                    }
                }
                None => {
                    for &(_, ga, gb) in pairs {
                        let (ta, tb) = (&self.a.groups[ga as usize].1, &self.b.groups[gb as usize].1);
                        for &i in ta {
                            let (i, key) = (i as usize, ka[i as usize]);
                            for &j in tb {
                                let j = j as usize;
                                match map.entry(key + kb[j]) {
                                    Entry::Occupied(mut o) => add(o.get_mut(), i, j),
                                    Entry::Vacant(v) => add(v.insert(zero.clone()), i, j),
                                }
                            }
                        }
                    }
                    let first = out.len();
                    out.extend(map.drain().filter(|(_, s)| !is_zero(s)));
                    out[first..].sort_unstable_by_key(|t| std::cmp::Reverse(t.0));
                }
            }
        }
        out
    }

    /// The slices: runs of pairs with one output prefix, prefixes descending.
    fn slices(&self) -> impl Iterator<Item = &[(u64, u32, u32)]> {
        self.pairs.chunk_by(|x, y| x.0 == y.0)
    }

    /// The box a slice of sums of type S is summed over, where flat: at most 4 entries per
    /// product and [`FLAT_BYTES`] in all.
    fn flat_box<S>(&self, pairs: &[(u64, u32, u32)]) -> Option<ExponentBox> {
        self.slice_box(pairs, (4 * self.products(pairs)).min(FLAT_BYTES / std::mem::size_of::<S>().max(1)))
    }

    /// The box of a slice's remaining exponents (the sums of its pairs' bounds), if its volume
    /// is at most `limit`.
    fn slice_box(&self, pairs: &[(u64, u32, u32)], limit: usize) -> Option<ExponentBox> {
        let rest = self.fields.rest;
        let (mut low, mut high) = ([u32::MAX; MAX_BOX_VARS], [0u32; MAX_BOX_VARS]);
        for &(_, ga, gb) in pairs {
            let ((la, ha), (lb, hb)) = (&self.a.bounds[ga as usize], &self.b.bounds[gb as usize]);
            for f in 0..rest {
                low[f] = low[f].min(la[f] + lb[f]);
                high[f] = high[f].max(ha[f] + hb[f]);
            }
        }
        ExponentBox::new(rest, low, high, limit)
    }

    /// A group's terms numbered in the slice's box from the group's own corner.
    fn offsets(&self, slice_box: &ExponentBox, groups: &Groups, g: u32, keys: &[u64]) -> Vec<usize> {
        let (members, corner) = (&groups.groups[g as usize].1, &groups.bounds[g as usize].0);
        let mut e = [0u32; MAX_BOX_VARS];
        members
            .iter()
            .map(|&i| {
                for (f, x) in e.iter_mut().enumerate().take(self.fields.rest) {
                    *x = self.fields.get(keys[i as usize], f);
                }
                slice_box.offset_from(&corner[..self.fields.rest], &e[..self.fields.rest])
            })
            .collect()
    }

    /// The number in the slice's box of the pair's two corners' sum.
    fn base(&self, slice_box: &ExponentBox, ga: u32, gb: u32) -> usize {
        let (la, lb) = (&self.a.bounds[ga as usize].0, &self.b.bounds[gb as usize].0);
        let mut corner = [0u32; MAX_BOX_VARS];
        for f in 0..self.fields.rest {
            corner[f] = la[f] + lb[f];
        }
        slice_box.offset_from(slice_box.low(), &corner[..self.fields.rest])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plain sums over one ordered map, keys descending, zeros left out.
    fn whole(ka: &[u64], kb: &[u64], ca: &[i64], cb: &[i64]) -> Vec<(u64, i128)> {
        let mut acc: std::collections::BTreeMap<u64, i128> = Default::default();
        for (x, a) in ka.iter().zip(ca) {
            for (y, b) in kb.iter().zip(cb) {
                *acc.entry(x + y).or_default() += i128::from(*a) * i128::from(*b);
            }
        }
        acc.into_iter().rev().filter(|t| t.1 != 0).collect()
    }

    /// Distinct packed monomials of 4 variables, keys descending, exponents spread by `spread`.
    fn monomials(packing: Packing, seed: u32, count: u32, spread: u32) -> Vec<u64> {
        let mut keys: Vec<u64> = (0..count)
            .map(|t| {
                let e = [(t * 7 + seed) % 5, (t * 3 + seed) % 7, spread * ((t * 11) % 6), spread * ((t + seed) % 9)];
                packing.pack(&e)
            })
            .collect();
        keys.sort_unstable_by(|x, y| y.cmp(x));
        keys.dedup();
        keys
    }

    /// Dense operands (every slice in a flat array) and sparse ones (in maps), sorted or not:
    /// the sliced sums are the plain ones, in descending order.
    #[test]
    fn slices_sum_to_the_whole_product_in_descending_order() {
        let packing = Packing::fitting(4, 4000).expect("fits");
        for (spread, flat) in [(1, true), (300, false)] {
            let (ka, kb) = (monomials(packing, 1, 400, spread), monomials(packing, 2, 300, spread));
            let (ca, cb): (Vec<i64>, Vec<i64>) = (
                (0..ka.len() as i64).map(|i| i % 13 - 6).collect(),
                (0..kb.len() as i64).map(|i| 5 - i % 11).collect(),
            );
            let plan = SlicePlan::choose(packing, 4, &ka, &kb).expect("a split pays for these");
            assert!(plan.slices().count() > 1, "spread {spread}: split");
            assert!(
                plan.slices().all(|pairs| plan.flat_box::<i128>(pairs).is_some() == flat),
                "spread {spread}: the path"
            );
            let expected = whole(&ka, &kb, &ca, &cb);
            let sliced = plan.sum(&ka, &kb, 0i128, |s, i, j| *s += i128::from(ca[i] * cb[j]), |s| *s == 0);
            assert_eq!(sliced, expected, "spread {spread}");
            // Unsorted operands group the same.
            let (mut ra, mut rca) = (ka.clone(), ca.clone());
            ra.reverse();
            rca.reverse();
            let plan = SlicePlan::choose(packing, 4, &ra, &kb).expect("a split pays");
            let sums = plan.sum(&ra, &kb, 0i128, |s, i, j| *s += i128::from(rca[i] * cb[j]), |s| *s == 0);
            assert_eq!(sums, expected, "spread {spread}, unsorted");
            // In runs of slices, as a large product is shared among the cores.
            for runs in [2, 5, 1000] {
                let add = |s: &mut i128, i: usize, j: usize| *s += i128::from(rca[i] * cb[j]);
                let in_runs = plan.sum_in_runs(runs, &ra, &kb, &0i128, &add, &|s: &i128| *s == 0);
                assert_eq!(in_runs, expected, "spread {spread}, {runs} runs");
            }
        }
    }

    #[test]
    fn small_or_single_variable_products_are_not_split() {
        let packing = Packing::fitting(1, 1000).expect("fits");
        let keys: Vec<u64> = (0..500).rev().collect();
        assert!(SlicePlan::choose(packing, 1, &keys, &keys).is_none(), "one variable");
        let packing = Packing::fitting(3, 10).expect("fits");
        let few: Vec<u64> = (0..20).rev().collect();
        assert!(SlicePlan::choose(packing, 3, &few, &few).is_none(), "400 products");
    }
}
