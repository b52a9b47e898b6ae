//! Collapse guard for the DDPG stages: when the mean return of a checkpoint's window
//! falls far below the best window so far, the agent goes back to that best window's
//! networks and optimizer states (`Ddpg::restore_networks`); the replay buffer, the
//! exploration noise and the counts of transitions and updates carry on, so the agent's
//! count of transitions stays the count of steps in `episodes.csv`.
//!
//! DDPG on this task collapses late in some runs (the thesis saw ERL's rewards drop by
//! 90 %; our ERL seeds 1 and 3 ended with every episode "too slow" at 101 steps): the
//! actor saturates to braking and never recovers, since its own data no longer shows
//! driving. The guard is a rule over logged returns only, so a resumed run replays its
//! decisions from `episodes.csv`.

use serde::{Deserialize, Serialize};

/// When a window counts as collapsed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollapseRule {
    /// A window is collapsed below this share of the best window's mean return.
    pub below: f64,
    /// Consecutive collapsed windows before the agent is restored.
    pub patience: u32,
}

impl Default for CollapseRule {
    fn default() -> Self {
        Self {
            below: 0.25,
            patience: 2,
        }
    }
}

/// What to do after a window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// The best window so far: remember the agent as it is now.
    NewBest,
    /// Collapsed for `patience` windows: restore the best window's agent.
    Restore,
    /// Nothing to do.
    Carry,
}

/// The rule's state: the best window's mean and the collapsed windows in a row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollapseGuard {
    rule: CollapseRule,
    best_mean: f64,
    collapsed_in_a_row: u32,
}

impl CollapseGuard {
    /// A guard that has seen no window.
    pub fn new(rule: CollapseRule) -> Self {
        Self {
            rule,
            best_mean: f64::NEG_INFINITY,
            collapsed_in_a_row: 0,
        }
    }

    /// Judges a window of episode returns (the episodes since the last checkpoint).
    pub fn window(&mut self, returns: &[f64]) -> Verdict {
        if returns.is_empty() {
            return Verdict::Carry;
        }
        let mean = returns.iter().sum::<f64>() / returns.len() as f64;
        if mean > self.best_mean {
            self.best_mean = mean;
            self.collapsed_in_a_row = 0;
            return Verdict::NewBest;
        }
        if self.best_mean > 0.0 && mean < self.rule.below * self.best_mean {
            self.collapsed_in_a_row += 1;
            if self.collapsed_in_a_row >= self.rule.patience.max(1) {
                self.collapsed_in_a_row = 0;
                return Verdict::Restore;
            }
        } else {
            self.collapsed_in_a_row = 0;
        }
        Verdict::Carry
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_collapse_is_restored_after_patience_windows() {
        let mut guard = CollapseGuard::new(CollapseRule::default());
        assert_eq!(guard.window(&[100.0, 200.0]), Verdict::NewBest);
        assert_eq!(guard.window(&[1000.0]), Verdict::NewBest);
        assert_eq!(guard.window(&[600.0]), Verdict::Carry);
        assert_eq!(guard.window(&[100.0]), Verdict::Carry);
        // A good window in between resets the count.
        assert_eq!(guard.window(&[900.0]), Verdict::Carry);
        assert_eq!(guard.window(&[100.0]), Verdict::Carry);
        assert_eq!(guard.window(&[240.0]), Verdict::Restore);
        assert_eq!(guard.window(&[100.0]), Verdict::Carry);
        assert_eq!(guard.window(&[]), Verdict::Carry);
    }

    #[test]
    fn no_restore_before_anything_was_learned() {
        let mut guard = CollapseGuard::new(CollapseRule::default());
        assert_eq!(guard.window(&[-5.0]), Verdict::NewBest);
        for _ in 0..5 {
            assert_eq!(guard.window(&[-50.0]), Verdict::Carry);
        }
    }
}
