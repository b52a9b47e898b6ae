//! Fault injection, for the tests that kill runs and resume them: with
//! `ERL_RACING_EXIT_AT_WRITE=N` in the environment, the process exits with code
//! [`EXIT_CODE`] at its `N`th durable write (1-based), as abruptly as a `kill -9`: no
//! destructor runs, nothing more is flushed. A row appended to a CSV log is left torn,
//! half written, as a power cut can leave it; an atomic write dies before its rename.
//! Without the variable a write costs one relaxed atomic increment.

use std::io::Write;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

/// The environment variable that arms the fault.
pub const EXIT_AT_WRITE: &str = "ERL_RACING_EXIT_AT_WRITE";

/// The exit code of a process stopped by the fault.
pub const EXIT_CODE: i32 = 86;

static WRITES: AtomicU64 = AtomicU64::new(0);

fn armed() -> Option<u64> {
    static LIMIT: OnceLock<Option<u64>> = OnceLock::new();
    *LIMIT.get_or_init(|| std::env::var(EXIT_AT_WRITE).ok()?.parse().ok())
}

/// Counts a durable write; true when this is the one to die at.
fn is_fatal() -> bool {
    let n = WRITES.fetch_add(1, Ordering::Relaxed) + 1;
    armed() == Some(n)
}

/// Before an atomic write's rename: exits here if this write is the armed one.
pub(crate) fn before_rename() {
    if is_fatal() {
        std::process::exit(EXIT_CODE);
    }
}

/// Appends `row` (one whole CSV row) to `file` in one write; the armed write leaves the
/// first half of it and exits.
pub(crate) fn append_row(file: &mut std::fs::File, row: &[u8]) -> std::io::Result<()> {
    if is_fatal() {
        let _ = file.write_all(&row[..row.len() / 2]);
        std::process::exit(EXIT_CODE);
    }
    file.write_all(row)
}

/// A write not of a file this package writes (a learner crate's checkpoint): exits before
/// it if it is the armed one.
pub(crate) fn before_foreign_write() {
    before_rename();
}
