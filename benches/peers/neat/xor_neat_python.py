"""XOR with neat-python over many seeds: success rate, median solving generation and
time per generation, printed as one key=value line (same fields as neat-core's
`xor_measure` example), the last field `per_seed` listing each seed's solving generation
("-": unsolved). Usage: python xor_neat_python.py CONFIG [SEEDS] [MAX_GENS] [FIRST_SEED]"""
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
    first = int(sys.argv[4]) if len(sys.argv) > 4 else 0
    config = neat.Config(neat.DefaultGenome, neat.DefaultReproduction,
                         neat.DefaultSpeciesSet, neat.DefaultStagnation, path)
    solved = []
    total_gens = 0
    total_time = 0.0
    per_seed = []
    for seed in range(first, first + seeds):
        random.seed(seed)
        config.genome_config.node_indexer = None  # fresh node keys per run
        pop = neat.Population(config)
        t0 = time.perf_counter()
        best = pop.run(eval_genomes, max_gens)
        total_time += time.perf_counter() - t0
        if best.fitness >= config.fitness_threshold:
            solved.append(pop.generation)  # the loop stops before incrementing
            per_seed.append(str(pop.generation))
            total_gens += pop.generation + 1
        else:
            per_seed.append("-")
            total_gens += pop.generation
    median = statistics.median(solved) if solved else float("nan")
    print("impl=neat-python-{} seeds={} solved={} median_generations={} ms_per_generation={:.4f} "
          "generations_total={} per_seed={}".format(getattr(neat, "__version__", "0.92"), seeds,
                                                    len(solved), median,
                                                    1000.0 * total_time / total_gens, total_gens,
                                                    ",".join(per_seed)))


if __name__ == "__main__":
    main()
