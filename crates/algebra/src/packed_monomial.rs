//! Monomials packed into one `u64`: each of n ≤ 8 exponents in a field of min(⌊64/n⌋, 32) bits, the
//! first variable most significant, so that integer order is lex order and a product's key is
//! the sum of its factors' keys (while no field carries). Hash maps and ordered maps over such
//! keys compare and store machine words instead of exponent vectors (which, past four variables,
//! are each a heap allocation).

use crate::poly::Exponents;

/// How n exponents share a `u64`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Packing {
    n: usize,
    bits: u32,
}

impl Packing {
    /// The packing of n variables whose exponents (of a product, a quotient's remainder …) stay
    /// at most `largest`; None where n is 0 or above 8 or a field would overflow.
    pub(crate) fn fitting(n: usize, largest: u64) -> Option<Self> {
        if n == 0 || n > 8 {
            return None;
        }
        let bits = (64 / n as u32).min(32);
        (largest < 1u64 << bits).then_some(Self { n, bits })
    }

    /// The packing for the products of two operands whose largest exponents are `a` and `b`.
    pub(crate) fn for_sum(n: usize, a: u64, b: u64) -> Option<Self> {
        Self::fitting(n, a.checked_add(b)?)
    }

    /// Bits per exponent field.
    pub(crate) fn field_bits(self) -> u32 {
        self.bits
    }

    fn mask(self) -> u64 {
        (1u64 << self.bits) - 1
    }

    /// The key of exponents `e` (n of them).
    pub(crate) fn pack(self, e: &[u32]) -> u64 {
        e.iter().fold(0u64, |k, x| (k << self.bits) | u64::from(*x))
    }

    /// Exponent i of key k.
    pub(crate) fn field(self, k: u64, i: usize) -> u64 {
        (k >> (self.bits as usize * (self.n - 1 - i))) & self.mask()
    }

    /// The exponents of key k.
    pub(crate) fn unpack(self, k: u64) -> Exponents {
        // Fields into a buffer on the stack, then one copy (as `ExponentBox::exponents`).
        let mut fields = [0u32; 8];
        for (i, f) in fields.iter_mut().enumerate().take(self.n) {
            *f = self.field(k, i) as u32;
        }
        Exponents::from_slice(&fields[..self.n])
    }
}

/// Whether items are in descending order of their packed keys (so that grouping and merging
/// need no sort first).
pub(crate) fn descending_by<T>(items: &[T], key: impl Fn(&T) -> u64) -> bool {
    items.windows(2).all(|w| key(&w[0]) >= key(&w[1]))
}

/// The largest exponent in a list of monomials (0 for none).
pub(crate) fn largest_exponent<'a>(exponents: impl Iterator<Item = &'a Exponents>) -> u64 {
    exponents.flat_map(|e| e.iter()).max().copied().unwrap_or(0) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_keep_lex_order_and_add_as_products_do() {
        for n in 1..=8 {
            let p = Packing::fitting(n, 6).expect("small exponents fit");
            let a: Vec<u32> = (0..n as u32).map(|i| i % 3).collect();
            let b: Vec<u32> = (0..n as u32).map(|i| (i + 1) % 4).collect();
            let sum: Vec<u32> = a.iter().zip(&b).map(|(x, y)| x + y).collect();
            assert_eq!(p.pack(&a) + p.pack(&b), p.pack(&sum));
            assert_eq!(p.unpack(p.pack(&sum)).as_slice(), sum.as_slice());
            assert_eq!(a.cmp(&b), p.pack(&a).cmp(&p.pack(&b)), "lex order is key order in {n} variables");
        }
        assert!(Packing::fitting(5, 4095).is_some() && Packing::fitting(5, 4096).is_none(), "12-bit fields");
        assert!(Packing::fitting(1, u64::from(u32::MAX)).is_some() && Packing::fitting(1, 1 << 32).is_none());
        assert!(Packing::fitting(9, 1).is_none() && Packing::fitting(0, 1).is_none());
        assert!(Packing::for_sum(4, u64::MAX, 1).is_none());
    }
}
