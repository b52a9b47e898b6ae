"""neat-python timings of the operations neat-core's criterion benches measure:
activate() of the same two 12-input/2-output genomes (crates/neat-core/benches/
activate.rs) and one reproduce + speciate generation with the thesis config at
population 30 and 150 after 20 warm-up generations (benches/reproduce.rs).
Usage: python bench_neat_python.py THESIS_NEAT_INI"""
import copy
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
    import math
    inputs = [math.sin(i * 0.37) for i in range(12)]
    for name, g in [("direct_12x2", direct_genome()), ("hidden10_conn40", hidden_genome())]:
        net = neat.nn.FeedForwardNetwork.create(g, config)
        t = median_time(lambda: net.activate(inputs), 20000)
        print("metric=activate/{} seconds={:.9g}".format(name, t))
    for pop_size in (30, 150):
        config.pop_size = pop_size
        config.genome_config.node_indexer = None
        random.seed(1)
        p = neat.Population(config)
        p.run(fitness, 20)
        fitness(list(p.population.items()), config)
        times = []
        for _ in range(30):
            population, species = copy.deepcopy((p.population, p.species))
            t0 = timeit.default_timer()
            new = p.reproduction.reproduce(config, species, pop_size, p.generation)
            species.speciate(config, new, p.generation)
            times.append(timeit.default_timer() - t0)
        print("metric=reproduce_speciate/pop{} seconds={:.9g}".format(pop_size, statistics.median(times)))


if __name__ == "__main__":
    main()
