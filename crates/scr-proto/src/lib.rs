//! scr-proto (work in progress)
