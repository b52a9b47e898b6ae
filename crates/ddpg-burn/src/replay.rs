//! Fixed-capacity replay buffer with uniform minibatch sampling.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// One environment step, borrowed from the caller.
#[derive(Debug, Clone, Copy)]
pub struct Transition<'a> {
    /// Observation the action was taken in.
    pub obs: &'a [f32],
    /// Action taken (after exploration noise, in [−1, 1]).
    pub action: &'a [f32],
    /// Reward received.
    pub reward: f32,
    /// Observation after the step.
    pub next_obs: &'a [f32],
    /// True only when the episode truly ended (not a time limit): no bootstrap from `next_obs`.
    pub terminated: bool,
}

/// A minibatch laid out row-major, ready to become tensors.
#[derive(Debug, Clone, Default)]
pub struct Batch {
    /// `len × obs_dim`.
    pub obs: Vec<f32>,
    /// `len × act_dim`.
    pub action: Vec<f32>,
    /// `len`.
    pub reward: Vec<f32>,
    /// `len × obs_dim`.
    pub next_obs: Vec<f32>,
    /// `len`: 1 where the transition terminated, else 0.
    pub done: Vec<f32>,
    /// `len`: which of the buffers sampled together each transition came from (its index
    /// in the list given to [`sample_union_into`]; 0 for a buffer sampled alone).
    pub source: Vec<usize>,
    /// Number of transitions.
    pub len: usize,
}

/// Ring buffer of transitions stored in flat arrays (oldest overwritten first).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayBuffer {
    capacity: usize,
    obs_dim: usize,
    act_dim: usize,
    len: usize,
    next: usize,
    obs: Vec<f32>,
    action: Vec<f32>,
    reward: Vec<f32>,
    next_obs: Vec<f32>,
    done: Vec<f32>,
}

impl ReplayBuffer {
    /// An empty buffer holding at most `capacity` transitions.
    pub fn new(capacity: usize, obs_dim: usize, act_dim: usize) -> Self {
        Self {
            capacity,
            obs_dim,
            act_dim,
            len: 0,
            next: 0,
            obs: Vec::new(),
            action: Vec::new(),
            reward: Vec::new(),
            next_obs: Vec::new(),
            done: Vec::new(),
        }
    }

    /// Transitions stored.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Maximum number of transitions.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Store a transition, overwriting the oldest when full.
    ///
    /// # Panics
    /// If the slices do not have the buffer's dimensions (a programming error).
    pub fn push(&mut self, t: &Transition<'_>) {
        assert_eq!(t.obs.len(), self.obs_dim, "obs has the wrong length");
        assert_eq!(
            t.next_obs.len(),
            self.obs_dim,
            "next_obs has the wrong length"
        );
        assert_eq!(t.action.len(), self.act_dim, "action has the wrong length");
        let done = if t.terminated { 1.0 } else { 0.0 };
        if self.len < self.capacity {
            self.obs.extend_from_slice(t.obs);
            self.action.extend_from_slice(t.action);
            self.reward.push(t.reward);
            self.next_obs.extend_from_slice(t.next_obs);
            self.done.push(done);
            self.len += 1;
        } else {
            let i = self.next;
            let (o, a) = (self.obs_dim, self.act_dim);
            self.obs[i * o..(i + 1) * o].copy_from_slice(t.obs);
            self.action[i * a..(i + 1) * a].copy_from_slice(t.action);
            self.reward[i] = t.reward;
            self.next_obs[i * o..(i + 1) * o].copy_from_slice(t.next_obs);
            self.done[i] = done;
        }
        self.next = (self.next + 1) % self.capacity;
    }

    /// Fill `batch` with `n` transitions drawn uniformly with replacement.
    pub fn sample_into(&self, n: usize, rng: &mut ChaCha8Rng, batch: &mut Batch) {
        sample_union_into(&[self], n, rng, batch);
    }

    /// Copies transition `i` to the end of `batch`'s rows.
    fn copy_row(&self, i: usize, batch: &mut Batch) {
        let (o, a) = (self.obs_dim, self.act_dim);
        batch.obs.extend_from_slice(&self.obs[i * o..(i + 1) * o]);
        batch
            .action
            .extend_from_slice(&self.action[i * a..(i + 1) * a]);
        batch.reward.push(self.reward[i]);
        batch
            .next_obs
            .extend_from_slice(&self.next_obs[i * o..(i + 1) * o]);
        batch.done.push(self.done[i]);
    }
}

/// Fill `batch` with `n` transitions drawn uniformly with replacement from all of
/// `buffers` as if they were one (their transitions in order), so that a buffer kept
/// apart (demonstrations) is sampled as often as its share of the whole. One buffer
/// alone draws exactly what [`ReplayBuffer::sample_into`] draws, and so does a list whose
/// other buffers are empty.
///
/// # Panics
/// If every buffer is empty, or their dimensions differ (programming errors).
pub fn sample_union_into(
    buffers: &[&ReplayBuffer],
    n: usize,
    rng: &mut ChaCha8Rng,
    batch: &mut Batch,
) {
    let total: usize = buffers.iter().map(|b| b.len).sum();
    assert!(total > 0, "sampling from an empty replay buffer");
    let first = buffers[0];
    assert!(
        buffers
            .iter()
            .all(|b| (b.obs_dim, b.act_dim) == (first.obs_dim, first.act_dim)),
        "replay buffers of different widths"
    );
    batch.obs.clear();
    batch.action.clear();
    batch.reward.clear();
    batch.next_obs.clear();
    batch.done.clear();
    batch.source.clear();
    for _ in 0..n {
        let mut i = rng.random_range(0..total);
        for (source, buffer) in buffers.iter().enumerate() {
            if i < buffer.len {
                buffer.copy_row(i, batch);
                batch.source.push(source);
                break;
            }
            i -= buffer.len;
        }
    }
    batch.len = n;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::seeded;

    fn push(buf: &mut ReplayBuffer, k: f32) {
        buf.push(&Transition {
            obs: &[k],
            action: &[k, -k],
            reward: k,
            next_obs: &[k + 0.5],
            terminated: k as i32 % 2 == 0,
        });
    }

    #[test]
    fn overwrites_oldest_when_full() {
        let mut buf = ReplayBuffer::new(3, 1, 2);
        for k in 0..5 {
            push(&mut buf, k as f32);
        }
        assert_eq!(buf.len(), 3);
        let mut rewards = buf.reward.clone();
        rewards.sort_by(f32::total_cmp);
        assert_eq!(rewards, [2.0, 3.0, 4.0]);
    }

    #[test]
    fn samples_keep_fields_of_one_transition_together() {
        let mut buf = ReplayBuffer::new(10, 1, 2);
        for k in 0..10 {
            push(&mut buf, k as f32);
        }
        let mut batch = Batch::default();
        buf.sample_into(64, &mut seeded(5, 0), &mut batch);
        assert_eq!(batch.len, 64);
        for j in 0..64 {
            let k = batch.reward[j];
            assert_eq!(batch.obs[j], k);
            assert_eq!(batch.action[2 * j..2 * j + 2], [k, -k]);
            assert_eq!(batch.next_obs[j], k + 0.5);
            assert_eq!(batch.done[j], if k as i32 % 2 == 0 { 1.0 } else { 0.0 });
        }
        let distinct: std::collections::BTreeSet<i32> =
            batch.reward.iter().map(|&r| r as i32).collect();
        assert!(
            distinct.len() >= 8,
            "uniform sampling should reach most slots"
        );
    }

    #[test]
    fn a_union_with_empty_buffers_draws_what_one_buffer_draws() {
        let mut buf = ReplayBuffer::new(10, 1, 2);
        for k in 0..7 {
            push(&mut buf, k as f32);
        }
        let empty = ReplayBuffer::new(10, 1, 2);
        let (mut one, mut union) = (Batch::default(), Batch::default());
        buf.sample_into(64, &mut seeded(9, 0), &mut one);
        sample_union_into(&[&empty, &buf, &empty], 64, &mut seeded(9, 0), &mut union);
        assert_eq!(one.reward, union.reward);
        assert_eq!(one.obs, union.obs);
        assert_eq!(one.action, union.action);
    }

    #[test]
    fn a_union_samples_each_buffer_by_its_share() {
        let mut kept = ReplayBuffer::new(usize::MAX, 1, 2);
        let mut buf = ReplayBuffer::new(100, 1, 2);
        for k in 0..25 {
            push(&mut kept, -1.0 - k as f32);
        }
        for k in 0..75 {
            push(&mut buf, k as f32);
        }
        let mut batch = Batch::default();
        sample_union_into(&[&kept, &buf], 4000, &mut seeded(3, 0), &mut batch);
        let from_kept = batch.reward.iter().filter(|&&r| r < 0.0).count();
        let sources: Vec<usize> = batch
            .reward
            .iter()
            .map(|&r| usize::from(r >= 0.0))
            .collect();
        assert_eq!(
            batch.source, sources,
            "each row names the buffer it came from"
        );
        // A quarter of the transitions are kept ones: 1000 expected, σ ≈ 27.
        assert!((900..1100).contains(&from_kept), "{from_kept} of 4000");
        for j in 0..batch.len {
            let k = batch.reward[j];
            assert_eq!(batch.action[2 * j..2 * j + 2], [k, -k], "row {j}");
        }
    }
}
