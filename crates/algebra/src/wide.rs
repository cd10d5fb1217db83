//! Fixed-width signed integers of `L` 64-bit limbs (two's complement), for sums of products
//! whose size is known ahead: the product kernel's accumulators where one operand's
//! coefficients are machine integers and the other's are a few limbs long (the expansions'
//! large numerators times small denominator factors). Arithmetic is modulo 2^(64·L), so partial
//! sums may wrap; a total that fits in L limbs is exact. No allocation per operation, which is
//! what `BigInt` costs (a temporary per product).

use num_bigint::{BigInt, BigUint, Sign};

/// A signed integer modulo 2^(64·L), limbs least significant first (L ≤ 8).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) struct Wide<const L: usize>([u64; L]);

impl<const L: usize> Default for Wide<L> {
    fn default() -> Self {
        Self::ZERO
    }
}

impl<const L: usize> Wide<L> {
    pub(crate) const ZERO: Self = Self([0; L]);

    /// self ← self + s·m (or − s·m when `negative`), s a magnitude and m one of L limbs.
    #[inline]
    pub(crate) fn mul_add(&mut self, s: u64, m: &[u64; L], negative: bool) {
        let mut carry: u128 = 0;
        if negative {
            let mut borrow = false;
            for (limb, &mi) in self.0.iter_mut().zip(m) {
                let p = u128::from(s) * u128::from(mi) + carry;
                carry = p >> 64;
                let (r, b1) = limb.overflowing_sub(p as u64);
                let (r, b2) = r.overflowing_sub(u64::from(borrow));
                *limb = r;
                borrow = b1 | b2;
            }
        } else {
            for (limb, &mi) in self.0.iter_mut().zip(m) {
                // (2⁶⁴ − 1) + (2⁶⁴ − 1)² + (2⁶⁴ − 1) = 2¹²⁸ − 1: no overflow.
                let t = u128::from(*limb) + u128::from(s) * u128::from(mi) + carry;
                *limb = t as u64;
                carry = t >> 64;
            }
        }
    }

    /// self ← self + c·v.
    #[inline]
    pub(crate) fn add_multiple(&mut self, c: i64, v: &Self) {
        self.mul_add(c.unsigned_abs(), &v.0, c < 0);
    }

    /// ±m.
    pub(crate) fn from_sign_magnitude(negative: bool, m: [u64; L]) -> Self {
        let mut x = Self::ZERO;
        x.mul_add(1, &m, negative);
        x
    }

    /// (whether negative, |self|), read as a signed number of 64·L bits. Inlined: the product
    /// kernel converts every output coefficient through it.
    #[inline(always)]
    pub(crate) fn sign_magnitude(&self) -> (bool, [u64; L]) {
        let negative = self.0[L - 1] >> 63 == 1;
        let mut limbs = self.0;
        if negative {
            // |x| = !x + 1.
            let mut carry = true;
            for l in &mut limbs {
                let (r, c) = (!*l).overflowing_add(u64::from(carry));
                *l = r;
                carry = c;
            }
        }
        (negative, limbs)
    }

    pub(crate) fn is_zero(&self) -> bool {
        self.0.iter().all(|&l| l == 0)
    }

    /// The value, read as a signed number of 64·L bits.
    pub(crate) fn to_bigint(self) -> BigInt {
        let (negative, limbs) = self.sign_magnitude();
        signed_bigint(negative, limbs)
    }
}

/// ±m as a `BigInt`, m of L limbs: one allocation, the digits from a buffer on the stack (L ≤ 8).
pub(crate) fn signed_bigint<const L: usize>(negative: bool, m: [u64; L]) -> BigInt {
    let mut digits = [0u32; 16];
    for (pair, l) in digits.chunks_exact_mut(2).zip(m) {
        pair.copy_from_slice(&[l as u32, (l >> 32) as u32]);
    }
    let magnitude = BigUint::from_slice(&digits[..2 * L]);
    BigInt::from_biguint(if negative { Sign::Minus } else { Sign::Plus }, magnitude)
}

/// A thread's zeroed scratch of fixed-width sums (`Wide<L>`, `i128`), kept between uses so that
/// repeated large computations (a numerator divided by one factor after another, the dense
/// products' flat arrays, the raised sums' accumulators) neither allocate nor zero and fault in
/// fresh pages each time: the products' fresh arrays were 6 % of the torque's order 8 in the
/// kernel's page zeroing.
pub(crate) trait Scratch: Sized {
    /// f on `len` zeros (f may leave them nonzero).
    fn with_zeros<R>(len: usize, f: impl FnOnce(&mut [Self]) -> R) -> R;
    /// f on `len` zeros, f leaving them zero when it returns (as a product's read-out does), so
    /// that the next use needs no pass to clear them.
    fn with_zeros_left_zero<R>(len: usize, f: impl FnOnce(&mut [Self]) -> R) -> R;
    /// A buffer of at least `len` zeros from the thread's pool (several at once, where
    /// [`Self::with_zeros`] lends one).
    fn take_zeros(len: usize) -> Vec<Self>;
    /// A buffer back into the pool; every entry must be zero again.
    fn give_back(buffer: Vec<Self>);
}

/// Scratch kept per thread up to this many bytes (larger ones are freed after use), the same
/// again for the pool.
const SCRATCH_KEPT_BYTES: usize = 128 << 20;

macro_rules! scratch {
    ($($t:ty = $zero:expr),*) => {$(
        impl Scratch for $t {
            fn with_zeros<R>(len: usize, f: impl FnOnce(&mut [Self]) -> R) -> R {
                Self::lend(len, false, f)
            }
            fn with_zeros_left_zero<R>(len: usize, f: impl FnOnce(&mut [Self]) -> R) -> R {
                Self::lend(len, true, f)
            }
            fn take_zeros(len: usize) -> Vec<Self> {
                let mut buffer = Self::pool(|pool| pool.pop()).unwrap_or_default();
                if buffer.len() < len {
                    buffer.resize(len, $zero);
                }
                buffer
            }
            fn give_back(buffer: Vec<Self>) {
                debug_assert!(buffer.iter().all(|x| *x == $zero), "a scratch buffer given back dirty");
                Self::pool(|pool| {
                    let entries: usize = pool.iter().map(Vec::len).sum::<usize>() + buffer.len();
                    if entries * std::mem::size_of::<Self>() <= SCRATCH_KEPT_BYTES {
                        pool.push(buffer);
                    }
                });
            }
        }
        impl ScratchCells for $t {
            fn lend<R>(len: usize, left_zero: bool, f: impl FnOnce(&mut [Self]) -> R) -> R {
                thread_local! {
                    /// The lent buffer, and how many of its first entries may be nonzero.
                    static BUFFER: std::cell::RefCell<(Vec<$t>, usize)> = const { std::cell::RefCell::new((Vec::new(), 0)) };
                }
                BUFFER.with_borrow_mut(|(buffer, dirty)| {
                    // Cleared before use, not after: an f that panicked may have left entries.
                    let stale = (*dirty).min(buffer.len());
                    buffer[..stale].iter_mut().filter(|x| **x != $zero).for_each(|x| *x = $zero);
                    *dirty = len;
                    if buffer.len() < len {
                        buffer.resize(len, $zero);
                    }
                    let out = f(&mut buffer[..len]);
                    if left_zero {
                        *dirty = 0;
                    }
                    if buffer.len() * std::mem::size_of::<Self>() > SCRATCH_KEPT_BYTES {
                        *buffer = Vec::new();
                        *dirty = 0;
                    }
                    out
                })
            }
            fn pool<R>(f: impl FnOnce(&mut Vec<Vec<Self>>) -> R) -> R {
                thread_local! {
                    static POOL: std::cell::RefCell<Vec<Vec<$t>>> = const { std::cell::RefCell::new(Vec::new()) };
                }
                POOL.with_borrow_mut(f)
            }
        }
    )*};
}

/// The thread-local cells behind [`Scratch`].
trait ScratchCells: Sized {
    fn lend<R>(len: usize, left_zero: bool, f: impl FnOnce(&mut [Self]) -> R) -> R;
    fn pool<R>(f: impl FnOnce(&mut Vec<Vec<Self>>) -> R) -> R;
}

scratch!(Wide<2> = Wide::ZERO, Wide<3> = Wide::ZERO, Wide<4> = Wide::ZERO, Wide<5> = Wide::ZERO, Wide<6> = Wide::ZERO, Wide<8> = Wide::ZERO, i128 = 0);

/// a · b mod 2^(64·L) for magnitudes of L limbs (exact where the product fits).
pub(crate) fn truncated_product<const L: usize>(a: &[u64; L], b: &[u64; L]) -> [u64; L] {
    let mut out = [0u64; L];
    for (i, &ai) in a.iter().enumerate() {
        if ai == 0 {
            continue;
        }
        let mut carry: u128 = 0;
        for j in 0..L - i {
            let t = u128::from(out[i + j]) + u128::from(ai) * u128::from(b[j]) + carry;
            out[i + j] = t as u64;
            carry = t >> 64;
        }
    }
    out
}

/// The number of bits of a magnitude of L limbs.
pub(crate) fn bits<const L: usize>(m: &[u64; L]) -> u64 {
    (0..L).rev().find(|&i| m[i] != 0).map_or(0, |i| 64 * i as u64 + 64 - u64::from(m[i].leading_zeros()))
}

/// |c| as L limbs, if it fits.
pub(crate) fn magnitude_limbs<const L: usize>(c: &BigInt) -> Option<[u64; L]> {
    let mut out = [0u64; L];
    for (i, d) in c.magnitude().iter_u64_digits().enumerate() {
        *out.get_mut(i)? = d;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::Zero;

    proptest::proptest! {
        /// A sum of signed products, partial sums wrapping or not, is the big-integer sum.
        #[test]
        fn sums_of_products_are_exact(
            items in proptest::collection::vec((proptest::prelude::any::<u64>(), proptest::prelude::any::<[u64; 2]>(), proptest::prelude::any::<bool>()), 0..20),
        ) {
            let mut acc = Wide::<4>::ZERO;
            let mut reference = BigInt::zero();
            for (s, m, negative) in &items {
                let m4 = [m[0], m[1], 0, 0];
                acc.mul_add(*s, &m4, *negative);
                let magnitude = BigInt::from(*s) * BigInt::from_biguint(Sign::Plus, BigUint::new(vec![m[0] as u32, (m[0] >> 32) as u32, m[1] as u32, (m[1] >> 32) as u32]));
                reference += if *negative { -magnitude } else { magnitude };
            }
            proptest::prop_assert_eq!(acc.is_zero(), reference.is_zero());
            proptest::prop_assert_eq!(acc.to_bigint(), reference);
        }
    }

    #[test]
    fn lent_scratch_is_zero_whatever_the_last_user_left() {
        // A user that leaves entries, then shorter and longer loans: every one sees zeros.
        Wide::<3>::with_zeros(100, |b| b.iter_mut().for_each(|x| *x = Wide::from_sign_magnitude(true, [7, 0, 0])));
        assert!(Wide::<3>::with_zeros_left_zero(10, |b| b.iter().all(Wide::is_zero)));
        assert!(Wide::<3>::with_zeros(300, |b| b.iter().all(Wide::is_zero)));
        // A user that promises zeros and keeps the promise: the next loan skips the clearing pass
        // and still sees zeros.
        Wide::<3>::with_zeros_left_zero(50, |b| b[49] = Wide::ZERO);
        assert!(Wide::<3>::with_zeros(300, |b| b.iter().all(Wide::is_zero)));
        let pool = Wide::<3>::take_zeros(64);
        assert!(pool.len() >= 64 && pool.iter().all(Wide::is_zero));
        Wide::<3>::give_back(pool);
    }

    #[test]
    fn limbs_fit_or_not() {
        let big = BigInt::from(1u8) << 130;
        assert_eq!(magnitude_limbs::<3>(&big), Some([0, 0, 4]));
        assert_eq!(magnitude_limbs::<2>(&big), None);
        assert_eq!(magnitude_limbs::<2>(&-BigInt::from(5)), Some([5, 0]));
    }
}
