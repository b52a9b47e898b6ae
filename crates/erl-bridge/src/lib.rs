//! erl-bridge (work in progress)
