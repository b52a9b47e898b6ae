//! Time of one reproduce + speciate generation with the thesis config, by the protocol of
//! benches/peers/neat/bench_neat_python.py: the population of each seed after 20
//! generations (fitness: sum of enabled weights), the median over `reps` generations each
//! on a fresh copy, summed over the seeds. benches/peers/neat/reproduce_ratio.sh runs it
//! alternately with the Python side, so both see the same machine. It also counts the
//! heap allocations (and reallocations) of the timed generations (one uncontended atomic
//! add each).
//! `cargo run -p neat-core --release --example reproduce_time -- [pop_size] [seeds] [reps]`
//! (`reps` 0: only grow the populations, the baseline to subtract in an instruction count).
use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::time::Instant;

mod thesis_generation;
use thesis_generation::{NextGeneration, config, genes_per_genome, grown};

/// The system allocator, counting allocations.
struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

// SAFETY: every call is forwarded unchanged to `System`.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Relaxed);
        unsafe { System.realloc(ptr, layout, size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

const USAGE: &str = "\
Time and heap allocations of one reproduce + speciate generation with the thesis config
(the protocol of benches/peers/neat/bench_neat_python.py), summed over the seeds.

usage: cargo run -p neat-core --release --example reproduce_time -- [pop_size] [seeds] [reps]
  reps 0: only grow the populations (the baseline of an instruction count)";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return Ok(());
    }
    let mut args = std::env::args().skip(1);
    let pop_size: usize = args.next().map_or(Ok(150), |s| s.parse())?;
    let seeds: u64 = args.next().map_or(Ok(10), |s| s.parse())?;
    let reps: usize = args.next().map_or(Ok(30), |s| s.parse())?;
    let config = config(pop_size);
    let states = (1..=seeds)
        .map(|seed| grown(&config, seed, 20))
        .collect::<Result<Vec<_>, _>>()?;
    let (mut total, mut allocations) = (0.0, 0);
    for state in &states {
        let mut times: Vec<f64> = (0..reps)
            .map(|_| {
                let next = NextGeneration::of(state);
                let before = ALLOCATIONS.load(Relaxed);
                let start = Instant::now();
                let out = black_box(next.run(&config));
                let elapsed = start.elapsed().as_secs_f64();
                allocations += ALLOCATIONS.load(Relaxed) - before;
                drop(out);
                elapsed
            })
            .collect();
        times.sort_by(f64::total_cmp);
        total += times.get(times.len() / 2).copied().unwrap_or(0.0);
    }
    let (nodes, connections) = genes_per_genome(&states);
    println!("genes/seeds1-{seeds}/pop{pop_size} nodes={nodes:.2} connections={connections:.2}");
    let generations = (states.len() * reps).max(1) as f64;
    println!(
        "allocations/seeds1-{seeds}/pop{pop_size} per_generation={:.1}",
        allocations as f64 / generations
    );
    println!("metric=reproduce_speciate_seeds1-{seeds}/pop{pop_size} seconds={total:.9}");
    Ok(())
}
