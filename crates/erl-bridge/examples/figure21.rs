//! Prints the thesis-shaped genome's converted structure in words and as Graphviz DOT
//! (the thesis's Figure 21): `cargo run -p erl-bridge --example figure21 > fig21.txt`

use erl_bridge::example::thesis_shaped_genome;
use erl_bridge::{Layering, describe, to_dot};
use neat_core::Config;

fn main() {
    let genome = thesis_shaped_genome();
    let layering =
        Layering::of_genome(&genome, &Config::thesis_erl().genome).expect("feed-forward genome");
    println!("{}", describe(&layering, &genome));
    println!("{}", to_dot(&layering, &genome));
}
