"""How an ERL run's DDPG stage starts: for each run's episodes.csv given, the median
return of its first 20 DDPG episodes as a share of the NEAT stage's best return
(docs/tasks.md, "A critic warm-up"). Standard library only; not part of the product.

    python3 docs/results/first-ddpg-episodes.py docs/results/laps-action-repeat-5/erl-seed*/episodes.csv
"""

import csv
import statistics
import sys

for path in sys.argv[1:]:
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    neat = [float(r["return"]) for r in rows if r["phase"] == "neat"]
    ddpg = [float(r["return"]) for r in rows if r["phase"] == "ddpg"]
    if not neat or not ddpg:
        print(f"{path}: no NEAT or no DDPG episodes", file=sys.stderr)
        continue
    best, first = max(neat), statistics.median(ddpg[:20])
    print(f"{path}: NEAT best {best:,.0f}, first 20 DDPG median {first:,.0f} ({100 * first / best:.1f} %)")
