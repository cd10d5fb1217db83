//! Small polynomials known to occur as factors: the registered denominator factors of
//! expansions and the factors printing has found. Square-free decomposition tries them first
//! (and proves what it finds), because the denominators it is asked about are products of
//! powers of a few of them.

use crate::poly::Polynomial;
use std::sync::{Arc, Mutex, OnceLock};

/// Factors with more terms than this are not worth remembering: trial division by them costs
/// about as much as the decomposition they would shortcut.
const MAX_TERMS: usize = 32;
/// A bound on how many are kept (each failed trial division costs time).
const MAX_KNOWN: usize = 64;

#[derive(Default)]
struct Known {
    /// From [`crate::FactoredFraction`]'s factor base (kept for the process's life, as it is).
    registered: Vec<Polynomial>,
    /// Found by printing.
    learned: Vec<Polynomial>,
    /// Both lists, smallest first, until either changes (every printed numerator asks).
    sorted: Option<Arc<Vec<Polynomial>>>,
}

fn known() -> std::sync::MutexGuard<'static, Known> {
    static KNOWN: OnceLock<Mutex<Known>> = OnceLock::new();
    KNOWN.get_or_init(|| Mutex::new(Known::default())).lock().unwrap_or_else(|e| e.into_inner())
}

fn push(list: &mut Vec<Polynomial>, sorted: &mut Option<Arc<Vec<Polynomial>>>, f: &Polynomial) {
    if !(2..=MAX_TERMS).contains(&f.len()) || list.len() >= MAX_KNOWN {
        return;
    }
    // Primitive, so that a factor divided out is the one the exact algorithms would print.
    let f = f.rational_primitive().1;
    if !list.contains(&f) {
        list.push(f);
        *sorted = None;
    }
}

/// Remembers a factor of the factor base.
pub(crate) fn register(f: &Polynomial) {
    let k = &mut *known();
    push(&mut k.registered, &mut k.sorted, f);
}

/// Remembers the non-monomial factors among `factors` that printing found.
pub(crate) fn learn<'a>(factors: impl IntoIterator<Item = &'a Polynomial>) {
    let k = &mut *known();
    for f in factors {
        if !k.registered.contains(f) {
            push(&mut k.learned, &mut k.sorted, f);
        }
    }
}

/// Forgets what printing found.
pub(crate) fn forget_learned() {
    let mut k = known();
    k.learned.clear();
    k.sorted = None;
}

/// Serializes the tests that teach factors and rely on them (the list is global and bounded:
/// a proptest teaching factors beside them could fill it or forget theirs), starting empty.
#[cfg(test)]
pub(crate) fn test_guard() -> std::sync::MutexGuard<'static, ()> {
    static GUARD: Mutex<()> = Mutex::new(());
    let guard = GUARD.lock().unwrap_or_else(|e| e.into_inner());
    forget_learned();
    guard
}

/// The known factors, primitive, smallest first.
pub(crate) fn known_factors() -> Arc<Vec<Polynomial>> {
    let k = &mut *known();
    k.sorted
        .get_or_insert_with(|| {
            let mut list: Vec<Polynomial> = k.registered.iter().chain(&k.learned).cloned().collect();
            list.sort_by_key(Polynomial::len);
            Arc::new(list)
        })
        .clone()
}
