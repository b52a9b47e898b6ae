//! The crate's seeded generator and its exact, serializable position.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Where a [`ChaCha8Rng`] stands: restoring it continues the stream bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct RngState {
    seed: [u8; 32],
    stream: u64,
    word_pos: u128,
}

impl RngState {
    /// Capture the position of `rng`.
    pub fn of(rng: &ChaCha8Rng) -> Self {
        Self {
            seed: rng.get_seed(),
            stream: rng.get_stream(),
            word_pos: rng.get_word_pos(),
        }
    }

    /// A generator at exactly this position.
    pub fn restore(&self) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::from_seed(self.seed);
        rng.set_stream(self.stream);
        rng.set_word_pos(self.word_pos);
        rng
    }
}

/// An independent generator for one purpose (`stream`) of one seed.
pub fn seeded(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

/// Streams, so that weights, noise and minibatch sampling never share draws.
pub(crate) mod stream {
    pub const WEIGHTS: u64 = 1;
    pub const CRITIC_WEIGHTS: u64 = 4;
    pub const NOISE: u64 = 2;
    pub const SAMPLING: u64 = 3;
    pub const TWIN_CRITIC_WEIGHTS: u64 = 5;
}
