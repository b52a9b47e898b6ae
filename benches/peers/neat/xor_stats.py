"""Is neat-core's XOR statistically worse than neat-python's? Reads two `key=value` lines
(xor_measure and xor_neat_python.py output, each with `per_seed`) and prints Fisher's exact
test on the success counts (one-sided: neat-core fails more often) and the Mann-Whitney U
test on the solving generations, unsolved runs ranked last (one-sided: neat-core needs
more). Standard library only. Usage: python xor_stats.py OURS.txt PEER.txt"""
import math
import sys


def per_seed(path):
    line = open(path).read().split()
    fields = dict(f.split("=", 1) for f in line if "=" in f)
    return fields["impl"], [None if s == "-" else int(s) for s in fields["per_seed"].split(",")]


def fisher_more_failures(fail_a, n_a, fail_b, n_b):
    """P(A has >= fail_a failures) under the hypergeometric null."""
    total_fail, n = fail_a + fail_b, n_a + n_b
    return sum(math.comb(total_fail, k) * math.comb(n - total_fail, n_a - k)
               for k in range(fail_a, min(total_fail, n_a) + 1)) / math.comb(n, n_a)


def mann_whitney_a_larger(a, b):
    """One-sided p that A's values are stochastically larger (normal approximation with
    tie correction), and the U statistic."""
    values = sorted([(x, 0) for x in a] + [(x, 1) for x in b])
    ranks, ties, i = [0.0] * len(values), 0.0, 0
    while i < len(values):
        j = i
        while j < len(values) and values[j][0] == values[i][0]:
            j += 1
        for k in range(i, j):
            ranks[k] = (i + j + 1) / 2
        t = j - i
        ties += t ** 3 - t
        i = j
    r_a = sum(r for r, (_, g) in zip(ranks, values) if g == 0)
    n_a, n_b = len(a), len(b)
    u = r_a - n_a * (n_a + 1) / 2
    n = n_a + n_b
    sigma = math.sqrt(n_a * n_b / 12 * ((n + 1) - ties / (n * (n - 1))))
    z = (u - n_a * n_b / 2) / sigma
    return 0.5 * math.erfc(z / math.sqrt(2)), u


def main():
    (name_a, a), (name_b, b) = per_seed(sys.argv[1]), per_seed(sys.argv[2])
    unsolved = 10 ** 9  # ranked after every solving generation
    fa, fb = sum(x is None for x in a), sum(x is None for x in b)
    p_fail = fisher_more_failures(fa, len(a), fb, len(b))
    p_gens, _ = mann_whitney_a_larger([unsolved if x is None else x for x in a],
                                      [unsolved if x is None else x for x in b])
    med = lambda xs: sorted(xs)[len(xs) // 2] if len(xs) % 2 else sum(sorted(xs)[len(xs) // 2 - 1:len(xs) // 2 + 1]) / 2
    print(f"{name_a}: {len(a) - fa}/{len(a)} solved, median {med([x for x in a if x is not None])}")
    print(f"{name_b}: {len(b) - fb}/{len(b)} solved, median {med([x for x in b if x is not None])}")
    print(f"Fisher, {name_a} fails more often: p = {p_fail:.3g}")
    print(f"Mann-Whitney, {name_a} needs more generations (unsolved last): p = {p_gens:.3g}")


if __name__ == "__main__":
    main()
