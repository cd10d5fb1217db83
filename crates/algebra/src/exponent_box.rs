//! Dense exponent boxes: the monomials of up to [`MAX_BOX_VARS`] variables between a least and a
//! greatest exponent per variable, numbered in mixed radix with the first variable most
//! significant, so that descending number is descending lex order (the order polynomials keep their
//! terms in). Where a polynomial fills much of its box (the expansions' large numerators in α, β,
//! v0 do), a flat array over the box replaces hash maps and ordered maps in products and divisions:
//! no hashing, no tree, no sort.

use crate::poly::Exponents;

/// The most variables a box (and its fixed-size bound arrays) takes.
pub(crate) const MAX_BOX_VARS: usize = 8;

/// A box of monomials and its numbering.
pub(crate) struct ExponentBox {
    n: usize,
    low: [u32; MAX_BOX_VARS],
    high: [u32; MAX_BOX_VARS],
    stride: [usize; MAX_BOX_VARS],
    volume: usize,
}

impl ExponentBox {
    /// Flat arrays over a box are zeroed and scanned whole: a bounded size (32 MB of `i128`s).
    pub(crate) const MAX_VOLUME: usize = 1 << 21;

    /// The box from `low` to `high` (n ≤ [`MAX_BOX_VARS`] variables), if its volume is at most
    /// `limit` and [`Self::MAX_VOLUME`].
    pub(crate) fn new(n: usize, low: [u32; MAX_BOX_VARS], high: [u32; MAX_BOX_VARS], limit: usize) -> Option<Self> {
        if n == 0 || n > MAX_BOX_VARS || (0..n).any(|i| low[i] > high[i]) {
            return None;
        }
        let (mut stride, mut volume) = ([0usize; MAX_BOX_VARS], 1usize);
        for i in (0..n).rev() {
            stride[i] = volume;
            volume = volume.checked_mul((high[i] - low[i]) as usize + 1)?;
        }
        (volume <= limit.min(Self::MAX_VOLUME)).then_some(Self { n, low, high, stride, volume })
    }

    /// Least and greatest exponent of each of the first n ≤ [`MAX_BOX_VARS`] variables over the
    /// terms.
    pub(crate) fn bounds<'a>(
        n: usize,
        exponents: impl Iterator<Item = &'a Exponents>,
    ) -> ([u32; MAX_BOX_VARS], [u32; MAX_BOX_VARS]) {
        let (mut low, mut high) = ([u32::MAX; MAX_BOX_VARS], [0u32; MAX_BOX_VARS]);
        for e in exponents {
            for i in 0..n.min(MAX_BOX_VARS) {
                low[i] = low[i].min(e[i]);
                high[i] = high[i].max(e[i]);
            }
        }
        (low, high)
    }

    /// The least exponents (the box's own corner).
    pub(crate) fn low(&self) -> &[u32] {
        &self.low[..self.n]
    }

    pub(crate) fn volume(&self) -> usize {
        self.volume
    }

    /// The number of monomial e inside the box, counted from `corner` instead of the box's own
    /// least exponents (an operand's corner, whose offsets add up to the product's number).
    pub(crate) fn offset_from(&self, corner: &[u32], e: &[u32]) -> usize {
        (0..self.n).map(|i| (e[i] - corner[i]) as usize * self.stride[i]).sum()
    }

    /// The monomial numbered `index`.
    pub(crate) fn exponents(&self, index: usize) -> Exponents {
        // Digits into a buffer on the stack, then one copy: collecting an iterator into the
        // small vector pushed digit by digit (a seventh of a large product's time).
        let mut digits = [0u32; MAX_BOX_VARS];
        let mut rest = index;
        for i in (0..self.n).rev() {
            let width = (self.high[i] - self.low[i]) as usize + 1;
            digits[i] = self.low[i] + (rest % width) as u32;
            rest /= width;
        }
        Exponents::from_slice(&digits[..self.n])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_run_in_lex_order_and_come_back() {
        let b = ExponentBox::new(3, [1, 0, 2, 0, 0, 0, 0, 0], [3, 2, 4, 0, 0, 0, 0, 0], 1000).expect("fits");
        assert_eq!(b.volume(), 27);
        let mut all: Vec<Exponents> = (0..b.volume()).map(|k| b.exponents(k)).collect();
        assert!(all.windows(2).all(|w| w[0] < w[1]), "ascending numbers are ascending lex order");
        for (k, e) in all.drain(..).enumerate() {
            assert_eq!(b.offset_from(&[1, 0, 2], &e), k);
        }
        assert!(
            ExponentBox::new(3, [0; MAX_BOX_VARS], [2, 2, 2, 0, 0, 0, 0, 0], 26).is_none(),
            "27 entries exceed the limit"
        );
    }
}
