//! ddpg-burn (work in progress)
