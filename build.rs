//! Records the commit this build's sources come from (`ERL_RACING_GIT_REVISION`), so that a
//! run's `manifest.toml` names the code that trained it, wherever the binary was copied and
//! whatever the checkout holds by then.

use std::path::PathBuf;
use std::process::Command;

/// What the build is made of: the files whose changes make a build `-dirty` and build
/// again.
const SOURCES: [&str; 8] = [
    "build.rs",
    "src",
    "crates",
    "examples",
    "tests",
    "benches",
    "Cargo.toml",
    "Cargo.lock",
];

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_owned())
}

fn main() {
    // Only this package's own repository names its sources: unpacked somewhere else (a
    // crate download inside another checkout), git would answer for the outer one.
    let own = std::env::var("CARGO_MANIFEST_DIR").ok().map(PathBuf::from);
    let top = git(&["rev-parse", "--show-toplevel"]).map(PathBuf::from);
    let in_own_repository = match (own, top) {
        (Some(own), Some(top)) => own.canonicalize().ok() == top.canonicalize().ok(),
        _ => false,
    };
    let head = if in_own_repository {
        git(&["rev-parse", "HEAD"])
    } else {
        None
    };
    let revision = match head {
        Some(head) => {
            // Uncommitted changes to the sources: the commit alone does not name the code
            // (docs and results may differ; they are not built).
            let mut status = vec!["status", "--porcelain", "--untracked-files=no", "--"];
            status.extend(SOURCES);
            let dirty = git(&status).is_some_and(|s| !s.is_empty());
            if dirty { format!("{head}-dirty") } else { head }
        }
        // A source tree without git (a crate download): nothing to name.
        None => "unknown".to_owned(),
    };
    println!("cargo:rustc-env=ERL_RACING_GIT_REVISION={revision}");
    // Build again when the commit moves (a worktree keeps HEAD in its own git dir, the
    // branches in the common one) or the sources change (dirty or not).
    for dir in ["--git-dir", "--git-common-dir"]
        .into_iter()
        .filter(|_| in_own_repository)
    {
        if let Some(path) = git(&["rev-parse", dir]) {
            let path = PathBuf::from(path);
            for file in ["HEAD", "packed-refs", "refs/heads"] {
                rerun_if_changed(&path.join(file));
            }
        }
    }
    for source in SOURCES {
        rerun_if_changed(source.as_ref());
    }
}

/// Watches `path` if it exists (cargo reruns a build script on every build for a path
/// that does not).
fn rerun_if_changed(path: &std::path::Path) {
    if path.exists() {
        println!("cargo:rerun-if-changed={}", path.display());
    }
}
