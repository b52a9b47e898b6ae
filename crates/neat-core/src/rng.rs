//! The one random generator every draw comes from: ChaCha8 with a seed, plus the few
//! distributions NEAT needs, written out here so results never change with a `rand`
//! upgrade. Its state can be saved and restored exactly (checkpoints).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Words buffered by [`NeatRng`]: four ChaCha blocks, what one refill computes.
const BUFFERED: usize = 32;

/// A seeded ChaCha8 generator with uniform, Gaussian, index and shuffle draws.
///
/// It reads ChaCha8's output 32 `u64`s at a time into its own buffer: the same values
/// in the same order as `ChaCha8Rng::next_u64` (two consecutive little-endian 32-bit
/// words each), so a draw is a plain array read. (Measured: it saves little; the
/// ChaCha block computation itself dominates the generator's cost.)
#[derive(Debug, Clone)]
pub struct NeatRng {
    inner: ChaCha8Rng,
    buffer: [u64; BUFFERED],
    /// Index of the next unread word of `buffer` (`BUFFERED`: empty).
    next: usize,
    /// The second value of the last polar-method pair (Python's `gauss` caches too).
    cached_gauss: Option<f64>,
}

/// Equal when they will produce the same draws from here on.
impl PartialEq for NeatRng {
    fn eq(&self, other: &Self) -> bool {
        self.state() == other.state()
    }
}

/// The exact position of a [`NeatRng`]: seed, stream and word position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RngState {
    seed: [u8; 32],
    stream: u64,
    word_pos_hi: u64,
    word_pos_lo: u64,
    cached_gauss: Option<f64>,
}

impl NeatRng {
    /// A generator seeded from a `u64` (ChaCha8's `seed_from_u64`).
    pub fn seed_from_u64(seed: u64) -> Self {
        Self::from_inner(ChaCha8Rng::seed_from_u64(seed), None)
    }

    fn from_inner(inner: ChaCha8Rng, cached_gauss: Option<f64>) -> Self {
        Self {
            inner,
            buffer: [0; BUFFERED],
            next: BUFFERED,
            cached_gauss,
        }
    }

    /// The next 64 random bits (`ChaCha8Rng::next_u64`'s sequence).
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        if self.next == BUFFERED {
            self.refill();
        }
        let x = self.buffer[self.next];
        self.next += 1;
        x
    }

    #[cold]
    fn refill(&mut self) {
        let mut bytes = [0u8; BUFFERED * 8];
        self.inner.fill_bytes(&mut bytes);
        for (word, chunk) in self.buffer.iter_mut().zip(bytes.chunks_exact(8)) {
            *word = u64::from_le_bytes(chunk.try_into().expect("8-byte chunk"));
        }
        self.next = 0;
    }

    /// Uniform in `[0, 1)` with 53 random bits (Python's `random.random()`).
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[a, b)` as Python's `random.uniform`: `a + (b - a) · U`.
    pub fn uniform_range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }

    /// Normal draw with the given mean and standard deviation: Marsaglia's polar
    /// method, which yields two independent values per accepted pair; the second is
    /// kept for the next call (part of the saved state).
    #[inline]
    pub fn gauss(&mut self, mean: f64, stdev: f64) -> f64 {
        if let Some(z) = self.cached_gauss.take() {
            return mean + stdev * z;
        }
        loop {
            let u = 2.0 * self.uniform() - 1.0;
            let v = 2.0 * self.uniform() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let factor = (-2.0 * s.ln() / s).sqrt();
                self.cached_gauss = Some(v * factor);
                return mean + stdev * u * factor;
            }
        }
    }

    /// Uniform index in `0..n` (unbiased, Lemire's method). `n` must be positive.
    #[inline]
    pub fn below(&mut self, n: usize) -> usize {
        debug_assert!(n > 0, "below(0)");
        let n = n as u64;
        let threshold = n.wrapping_neg() % n;
        loop {
            let m = u128::from(self.next_u64()) * u128::from(n);
            if (m as u64) >= threshold {
                return (m >> 64) as usize;
            }
        }
    }

    /// A uniformly chosen element; `None` for an empty slice.
    pub fn choose<'a, T>(&mut self, items: &'a [T]) -> Option<&'a T> {
        if items.is_empty() {
            None
        } else {
            Some(&items[self.below(items.len())])
        }
    }

    /// Fisher–Yates shuffle.
    pub fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            let j = self.below(i + 1);
            items.swap(i, j);
        }
    }

    /// The generator's exact position: that of the next unread word.
    pub fn state(&self) -> RngState {
        let unread = 2 * (BUFFERED - self.next) as u128;
        let pos = self.inner.get_word_pos() - unread;
        RngState {
            seed: self.inner.get_seed(),
            stream: self.inner.get_stream(),
            word_pos_hi: (pos >> 64) as u64,
            word_pos_lo: pos as u64,
            cached_gauss: self.cached_gauss,
        }
    }

    /// A generator at exactly `state`.
    pub fn from_state(state: &RngState) -> Self {
        let mut inner = ChaCha8Rng::from_seed(state.seed);
        inner.set_stream(state.stream);
        inner.set_word_pos((u128::from(state.word_pos_hi) << 64) | u128::from(state.word_pos_lo));
        Self::from_inner(inner, state.cached_gauss)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_round_trip_continues_the_same_sequence() {
        let mut a = NeatRng::seed_from_u64(7);
        for _ in 0..13 {
            a.uniform();
        }
        a.gauss(0.0, 1.0); // leaves a cached value
        let mut b = NeatRng::from_state(&a.state());
        assert_eq!(a, b);
        for _ in 0..100 {
            assert_eq!(a.gauss(0.0, 1.0).to_bits(), b.gauss(0.0, 1.0).to_bits());
            assert_eq!(a.uniform().to_bits(), b.uniform().to_bits());
        }
    }

    #[test]
    fn buffered_words_are_chacha8s_next_u64_sequence() {
        let mut ours = NeatRng::seed_from_u64(11);
        let mut plain = ChaCha8Rng::seed_from_u64(11);
        for _ in 0..3 * BUFFERED + 5 {
            assert_eq!(ours.next_u64(), plain.next_u64());
        }
        // From an odd word position (a restored state can be anywhere).
        let _ = plain.next_u32();
        let pos = plain.get_word_pos();
        let mut state = ours.state();
        state.word_pos_hi = (pos >> 64) as u64;
        state.word_pos_lo = pos as u64;
        let mut ours = NeatRng::from_state(&state);
        for _ in 0..2 * BUFFERED {
            assert_eq!(ours.next_u64(), plain.next_u64());
        }
    }

    #[test]
    fn draws_stay_in_range_and_gauss_has_right_moments() {
        let mut r = NeatRng::seed_from_u64(1);
        let n = 20_000;
        let mut sum = 0.0;
        let mut sq = 0.0;
        for _ in 0..n {
            let u = r.uniform();
            assert!((0.0..1.0).contains(&u));
            assert!(r.below(3) < 3);
            let g = r.gauss(2.0, 0.5);
            sum += g;
            sq += g * g;
        }
        let mean = sum / n as f64;
        let var = sq / n as f64 - mean * mean;
        assert!((mean - 2.0).abs() < 0.02, "mean {mean}");
        assert!((var.sqrt() - 0.5).abs() < 0.02, "stdev {}", var.sqrt());
    }

    #[test]
    fn shuffle_is_a_permutation() {
        let mut r = NeatRng::seed_from_u64(3);
        let mut v: Vec<u32> = (0..50).collect();
        r.shuffle(&mut v);
        assert_ne!(v, (0..50).collect::<Vec<_>>());
        v.sort_unstable();
        assert_eq!(v, (0..50).collect::<Vec<_>>());
    }
}
