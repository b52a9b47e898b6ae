"""How a run's training episodes end and when its fastest selection lap came: for each run
directory given, the share of episodes that end by leaving the track, the median distance
of its last 200 episodes, the episode of its fastest finished selection lap out of its
episodes, and how many of its selection laps finished (docs/tasks.md, "A gearbox that
shifts at the limiter", "A longer DDPG stage" and "TD3's update"). Standard library only;
not part of the product.

    python3 docs/results/episode-ends.py docs/results/laps-gearbox-limiter/ddpg/ddpg-seed*
"""

import csv
import statistics
import sys

for run in sys.argv[1:]:
    with open(f"{run}/episodes.csv", newline="") as f:
        episodes = list(csv.DictReader(f))
    with open(f"{run}/evaluations.csv", newline="") as f:
        selection = list(csv.DictReader(f))
    laps = [r for r in selection if r["lap_time_s"]]
    left = sum(r["end_reason"] == "left the track" for r in episodes)
    last = statistics.median(float(r["distance_m"]) for r in episodes[-200:])
    best = min(laps, key=lambda r: float(r["lap_time_s"]), default=None)
    fastest = f"episode {best['episode']} ({float(best['lap_time_s']):.1f} s)" if best else "none"
    print(
        f"{run}: {len(episodes)} episodes, {100 * left / len(episodes):.1f} % left the track, "
        f"median of the last 200 {last:.0f} m; fastest selection lap {fastest}; "
        f"{len(laps)} of {len(selection)} selection laps finished"
    )
