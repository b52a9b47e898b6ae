//! scr-env (work in progress)
