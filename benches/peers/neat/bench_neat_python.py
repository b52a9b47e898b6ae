"""neat-python timings of the operations neat-core's criterion benches measure:
activate() of the same two 12-input/2-output genomes (crates/neat-core/benches/
activate.rs) and one reproduce + speciate generation with the thesis config at
population 30 and 150 after 20 warm-up generations (benches/reproduce.rs), for the
population of seed 1 and summed over those of seeds 1..10.
Usage: python bench_neat_python.py THESIS_NEAT_INI
       python bench_neat_python.py THESIS_NEAT_INI reproduce POP_SIZE SEEDS
(the second form: only reproduce + speciate summed over seeds 1..SEEDS, as neat-core's
example reproduce_time prints it)"""
import copy
import itertools
import random
import statistics
import sys
import timeit
import warnings

import neat
from neat.genes import DefaultConnectionGene, DefaultNodeGene

warnings.simplefilter("ignore")


def node(key):
    n = DefaultNodeGene(key)
    n.bias, n.response, n.activation, n.aggregation = 0.1 * key, 1.0, "tanh", "sum"
    return n


def add(g, a, b):
    c = DefaultConnectionGene((a, b))
    # Python's % matches Rust's rem_euclid for a positive divisor; Rust's % truncates.
    r = (a * 7 + b * 13)
    r = r - 11 * int(r / 11)  # truncated remainder, as Rust's %
    c.weight, c.enabled = r / 11.0 - 0.5, True
    g.connections[(a, b)] = c


def direct_genome():
    g = neat.DefaultGenome(1)
    for o in range(2):
        g.nodes[o] = node(o)
        for i in range(1, 13):
            add(g, -i, o)
    return g


def hidden_genome():
    g = neat.DefaultGenome(2)
    for o in range(2):
        g.nodes[o] = node(o)
    for i in range(10):
        h = 2 + i
        g.nodes[h] = node(h)
        add(g, -1 - (i % 12), h)
        add(g, -1 - ((i + 5) % 12), h)
        add(g, h, i % 2)
        if i < 5:
            add(g, h, h + 5)
    for i in range(5):
        add(g, -1 - (i + 7), i % 2)
    return g


def median_time(stmt, number, repeat=7):
    return statistics.median(t / number for t in timeit.repeat(stmt, number=number, repeat=repeat))


def fitness(genomes, config):
    for _, g in genomes:
        g.fitness = sum(c.weight for c in g.connections.values() if c.enabled)


def main():
    path = sys.argv[1]
    config = neat.Config(neat.DefaultGenome, neat.DefaultReproduction,
                         neat.DefaultSpeciesSet, neat.DefaultStagnation, path)
    if sys.argv[2:3] == ["reproduce"]:
        config.pop_size, seeds = int(sys.argv[3]), int(sys.argv[4])
        ps = [grown(config, seed) for seed in range(1, seeds + 1)]
        print("genes/seeds1-{}/pop{} nodes={:.2f} connections={:.2f}".format(
            seeds, config.pop_size, *genes_per_genome(ps)))
        total = sum(generation_time(config, p) for p in ps)
        print("metric=reproduce_speciate_seeds1-{}/pop{} seconds={:.9g}".format(
            seeds, config.pop_size, total))
        return
    import math
    inputs = [math.sin(i * 0.37) for i in range(12)]
    for name, g in [("direct_12x2", direct_genome()), ("hidden10_conn40", hidden_genome())]:
        net = neat.nn.FeedForwardNetwork.create(g, config)
        t = median_time(lambda: net.activate(inputs), 20000)
        print("metric=activate/{} seconds={:.9g}".format(name, t))
    for pop_size in (30, 150):
        config.pop_size = pop_size
        p = grown(config, 1)
        print("genes/seed1/pop{} nodes={:.2f} connections={:.2f}".format(pop_size, *genes_per_genome([p])))
        print("metric=reproduce_speciate/pop{} seconds={:.9g}".format(pop_size, generation_time(config, p)))
        # One generation of each of the populations of seeds 1..10, summed: one seed's
        # genomes can be far from the typical size (see benches/reproduce.rs).
        ps = [grown(config, seed) for seed in range(1, 11)]
        print("genes/seeds1-10/pop{} nodes={:.2f} connections={:.2f}".format(pop_size, *genes_per_genome(ps)))
        total = sum(generation_time(config, p) for p in ps)
        print("metric=reproduce_speciate_seeds1-10/pop{} seconds={:.9g}".format(pop_size, total))


def grown(config, seed, generations=20):
    """The evaluated population of `seed` after `generations` generations."""
    config.genome_config.node_indexer = None
    random.seed(seed)
    p = neat.Population(config)
    p.run(fitness, generations)
    fitness(list(p.population.items()), config)
    # Hidden-node keys are a counter in the (shared) genome config: keep this run's.
    indexer = config.genome_config.node_indexer
    p.next_node_key = next(indexer) if indexer is not None else None
    return p


def generation_time(config, p):
    """Median over 30 repetitions of one reproduce + speciate, each on a fresh deep copy."""
    times = []
    for _ in range(30):
        if p.next_node_key is not None:
            config.genome_config.node_indexer = itertools.count(p.next_node_key)
        population, species = copy.deepcopy((p.population, p.species))
        t0 = timeit.default_timer()
        new = p.reproduction.reproduce(config, species, config.pop_size, p.generation)
        species.speciate(config, new, p.generation)
        times.append(timeit.default_timer() - t0)
    return statistics.median(times)


def genes_per_genome(populations):
    genomes = [g for p in populations for g in p.population.values()]
    return (sum(len(g.nodes) for g in genomes) / len(genomes),
            sum(len(g.connections) for g in genomes) / len(genomes))


if __name__ == "__main__":
    main()
