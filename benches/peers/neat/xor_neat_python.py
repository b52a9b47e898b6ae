"""XOR with neat-python over many seeds: success rate, median solving generation and
time per generation, printed as one key=value line (same fields as neat-core's
`xor_measure` example). Usage: python xor_neat_python.py CONFIG [SEEDS] [MAX_GENS]"""
import random
import statistics
import sys
import time
import warnings

import neat

warnings.simplefilter("ignore")

CASES = [((0.0, 0.0), 0.0), ((0.0, 1.0), 1.0), ((1.0, 0.0), 1.0), ((1.0, 1.0), 0.0)]


def eval_genomes(genomes, config):
    for _, genome in genomes:
        net = neat.nn.FeedForwardNetwork.create(genome, config)
        genome.fitness = 4.0 - sum((net.activate(x)[0] - y) ** 2 for x, y in CASES)


def main():
    path = sys.argv[1]
    seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 30
    max_gens = int(sys.argv[3]) if len(sys.argv) > 3 else 300
    config = neat.Config(neat.DefaultGenome, neat.DefaultReproduction,
                         neat.DefaultSpeciesSet, neat.DefaultStagnation, path)
    solved = []
    total_gens = 0
    total_time = 0.0
    for seed in range(seeds):
        random.seed(seed)
        config.genome_config.node_indexer = None  # fresh node keys per run
        pop = neat.Population(config)
        t0 = time.perf_counter()
        best = pop.run(eval_genomes, max_gens)
        total_time += time.perf_counter() - t0
        if best.fitness >= config.fitness_threshold:
            solved.append(pop.generation)  # the loop stops before incrementing
            total_gens += pop.generation + 1
        else:
            total_gens += pop.generation
    median = statistics.median(solved) if solved else float("nan")
    print("impl=neat-python-{} seeds={} solved={} median_generations={} ms_per_generation={:.4f} "
          "generations_total={}".format(getattr(neat, "__version__", "0.92"), seeds, len(solved),
                                        median, 1000.0 * total_time / total_gens, total_gens))


if __name__ == "__main__":
    main()
