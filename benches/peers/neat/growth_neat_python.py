"""neat-python's side of crates/neat-core/examples/growth.rs: mean node and connection
genes per genome and the species count after GENS generations of the thesis config
(fitness: sum of enabled weights), over seeds 1..SEEDS: mean, median, standard deviation.
Usage: python growth_neat_python.py THESIS_NEAT_INI [POP_SIZE=150] [GENS=20] [SEEDS=60]"""
import os
import statistics
import sys

import neat

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_neat_python import grown  # noqa: E402  (the same workload as the benches)


def main():
    path = sys.argv[1]
    defaults = [150, 20, 60]
    given = [int(a) for a in sys.argv[2:5]]
    pop_size, gens, seeds = given + defaults[len(given):]
    config = neat.Config(neat.DefaultGenome, neat.DefaultReproduction,
                         neat.DefaultSpeciesSet, neat.DefaultStagnation, path)
    config.pop_size = pop_size
    rows = []
    for seed in range(1, seeds + 1):
        p = grown(config, seed, gens)
        gs = list(p.population.values())
        rows.append((sum(len(g.nodes) for g in gs) / len(gs),
                     sum(len(g.connections) for g in gs) / len(gs),
                     sum(sum(1 for c in g.connections.values() if c.enabled) for g in gs) / len(gs),
                     len(p.species.species)))
    for i, name in enumerate(["nodes", "connections", "enabled", "species"]):
        v = [r[i] for r in rows]
        print("{} mean={:.2f} median={:.2f} sd={:.2f} seeds={}".format(
            name, statistics.mean(v), statistics.median(v), statistics.stdev(v), seeds))


if __name__ == "__main__":
    main()
