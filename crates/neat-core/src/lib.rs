//! neat-core (work in progress)
