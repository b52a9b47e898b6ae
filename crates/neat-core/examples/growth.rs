//! How genomes grow: mean node and connection genes per genome and the species count
//! after `gens` generations of the thesis config (fitness: sum of enabled weights, as the
//! reproduce bench), over seeds 1..=`seeds`: mean, median and standard deviation across
//! seeds. benches/peers/neat/growth_neat_python.py prints the same for neat-python, to
//! check that structural mutation and selection grow genomes alike.
//! `cargo run -p neat-core --release --example growth -- [pop_size] [gens] [seeds]`
mod thesis_generation;
use thesis_generation::{config, genes_per_genome, grown};

const USAGE: &str = "\
How genomes grow: mean node and connection genes per genome and the species count after
`gens` generations of the thesis config (fitness: sum of enabled weights), over seeds
1..=seeds: mean, median and standard deviation across seeds.

usage: cargo run -p neat-core --release --example growth -- [pop_size] [gens] [seeds]";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return Ok(());
    }
    let mut args = std::env::args().skip(1);
    let pop_size: usize = args.next().map_or(Ok(150), |s| s.parse())?;
    let gens: usize = args.next().map_or(Ok(20), |s| s.parse())?;
    let seeds: u64 = args.next().map_or(Ok(60), |s| s.parse())?;
    let config = config(pop_size);
    let mut rows: Vec<[f64; 4]> = Vec::new();
    for seed in 1..=seeds {
        let state = grown(&config, seed, gens)?;
        let (nodes, connections) = genes_per_genome(std::slice::from_ref(&state));
        let enabled = state
            .population
            .iter()
            .map(|(_, g)| g.size().1)
            .sum::<usize>() as f64
            / state.population.len() as f64;
        rows.push([
            nodes,
            connections,
            enabled,
            state.species.species.len() as f64,
        ]);
    }
    for (i, name) in ["nodes", "connections", "enabled", "species"]
        .iter()
        .enumerate()
    {
        let mut v: Vec<f64> = rows.iter().map(|r| r[i]).collect();
        v.sort_by(f64::total_cmp);
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt();
        let median = (v[(v.len() - 1) / 2] + v[v.len() / 2]) / 2.0;
        println!("{name} mean={mean:.2} median={median:.2} sd={sd:.2} seeds={seeds}");
    }
    Ok(())
}
