//! Prints the thesis-shaped genome's converted structure in words and as Graphviz DOT
//! (the thesis's Figure 21): `cargo run -p erl-bridge --example figure21 > fig21.txt`

mod thesis_genome;
use erl_bridge::{Layering, describe, to_dot};
use neat_core::Config;
use thesis_genome::thesis_shaped_genome;

const USAGE: &str = "\
Prints the thesis-shaped genome's converted structure (the thesis's Figure 21) in words
and as Graphviz DOT.

usage: cargo run -p erl-bridge --example figure21 > fig21.txt";

fn main() {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return;
    }
    let genome = thesis_shaped_genome();
    let layering =
        Layering::of_genome(&genome, &Config::thesis_erl().genome).expect("feed-forward genome");
    println!("{}", describe(&layering, &genome));
    println!("{}", to_dot(&layering, &genome));
}
