//! erl-racing: experiment harness (work in progress)
