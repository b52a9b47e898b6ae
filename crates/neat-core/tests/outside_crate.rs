//! neat-core used from another project: a fresh crate in a temporary directory that
//! depends on `neat-core` alone, by path, evolves XOR to a solution (built offline with
//! the same CARGO_HOME and the workspace's lock file, so it needs no network).

use std::path::Path;
use std::process::Command;

const MAIN: &str = r#"
use neat_core::{Config, FeedForwardNetwork, Genome, Population};

fn xor(genome: &Genome, config: &Config) -> f64 {
    let mut net = FeedForwardNetwork::create(genome, config).expect("a valid genome");
    let cases = [([0.0, 0.0], 0.0), ([0.0, 1.0], 1.0), ([1.0, 0.0], 1.0), ([1.0, 1.0], 0.0)];
    4.0 - cases
        .iter()
        .map(|(x, y)| (net.activate_to_vec(x).unwrap()[0] - y).powi(2))
        .sum::<f64>()
}

fn main() {
    let config: Config = std::fs::read_to_string("xor.ini").unwrap().parse().unwrap();
    let mut population = Population::new(config, SEED);
    let winner = population.run_per_genome(xor, 300).unwrap();
    match population.solved_at() {
        Some(generation) => println!("solved in generation {generation}, fitness {:?}", winner.fitness),
        None => {
            println!("not solved: best fitness {:?}", winner.fitness);
            std::process::exit(1);
        }
    }
}
"#;

#[test]
fn an_outside_crate_depending_on_neat_core_alone_evolves_xor() {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let manifest = format!(
        "[package]\nname = \"xor-outside\"\nversion = \"0.0.0\"\nedition = \"2024\"\npublish = false\n\n\
         [dependencies]\nneat-core = {{ path = {:?} }}\n\n\
         # Not a member of any enclosing workspace.\n[workspace]\n",
        here.display().to_string()
    );
    std::fs::write(dir.path().join("Cargo.toml"), manifest).unwrap();
    std::fs::create_dir(dir.path().join("src")).unwrap();
    let seed = 3u64;
    std::fs::write(
        dir.path().join("src/main.rs"),
        MAIN.replace("SEED", &seed.to_string()),
    )
    .unwrap();
    std::fs::copy(here.join("configs/xor.ini"), dir.path().join("xor.ini")).unwrap();
    // The workspace's versions, so that `--offline` finds every crate in CARGO_HOME (a
    // packaged neat-core has no workspace: cargo then picks from what CARGO_HOME holds).
    let workspace_lock = here.join("../../Cargo.lock");
    if workspace_lock.exists() {
        std::fs::copy(workspace_lock, dir.path().join("Cargo.lock")).unwrap();
    }

    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("neat-core-outside-crate");
    let out = Command::new(cargo)
        .args(["run", "--offline", "--release", "--quiet"])
        .current_dir(dir.path())
        .env("CARGO_TARGET_DIR", &target)
        .output()
        .expect("cargo runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "the outside crate failed ({}):\nstdout:\n{stdout}\nstderr:\n{stderr}",
        out.status
    );
    assert!(stdout.contains("solved in generation"), "{stdout}");
}
