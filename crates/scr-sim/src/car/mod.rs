//! Car dynamics (work in progress).
