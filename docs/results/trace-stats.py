"""How a traced lap is driven: for each CSV `erl-racing trace` wrote, the ticks from the
start line on (negative `lap_time_s`, the countdown, left out), the median and the highest
speed, the shares of ticks at full throttle (pedal >= 0.95) and braking (pedal < 0), the
median pedal, and trackPos at its 5th, 50th and 95th percentile (docs/tasks.md, "ERL with
both opt-ins and the doubled budget"). Standard library only; not part of the product.

    python3 docs/results/trace-stats.py docs/results/traces/laps-budget-1060-*.csv
"""

import csv
import statistics
import sys

for path in sys.argv[1:]:
    with open(path, newline="") as f:
        ticks = [r for r in csv.DictReader(f) if float(r["lap_time_s"]) >= 0]
    speed = [float(r["speed_x_kmh"]) for r in ticks]
    pedal = [float(r["throttle_brake"]) for r in ticks]
    pos = sorted(float(r["track_pos"]) for r in ticks)
    n = len(ticks)
    print(
        f"{path}: {n} ticks, speed median {statistics.median(speed):.1f} max {max(speed):.1f} km/h; "
        f"full throttle {100 * sum(p >= 0.95 for p in pedal) / n:.1f} %, "
        f"braking {100 * sum(p < 0 for p in pedal) / n:.1f} %, median pedal {statistics.median(pedal):.2f}; "
        f"trackPos 5/50/95 % {pos[n // 20]:.2f} / {statistics.median(pos):.2f} / {pos[-(n // 20)]:.2f}"
    )
