#!/usr/bin/env bash
# XOR with neat-core and with neat-python 0.92, same config file, same seeds, same
# generation limit, in one measurement; prints a Markdown table and the significance tests
# (xor_stats.py). neat-core runs twice: with its default orphan-node rule (neat-python
# 2.0's fix of #255) and with 0.92's (`orphan_nodes = skip`, xor-0.92-orphans.ini).
#   bash benches/peers/neat/compare_xor.sh [SEEDS=30] [MAX_GENS=300]
# Creates its own virtualenv under benches/peers/.venv (pip install neat-python==0.92).
set -euo pipefail
SEEDS="${1:-30}"
MAX_GENS="${2:-300}"
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
VENV="$ROOT/benches/peers/.venv"
CONFIG="$ROOT/crates/neat-core/configs/xor.ini"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"

if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
fi
"$VENV/bin/python" -c 'import neat' 2>/dev/null || "$VENV/bin/pip" install -q neat-python==0.92

cargo build -q -p neat-core --release --example xor_measure
ours="$("$CARGO_TARGET_DIR/release/examples/xor_measure" "$SEEDS" "$MAX_GENS" "$CONFIG")"
ours_092="$("$CARGO_TARGET_DIR/release/examples/xor_measure" "$SEEDS" "$MAX_GENS" \
  "$ROOT/crates/neat-core/configs/xor-0.92-orphans.ini" | sed 's/impl=neat-core/impl=neat-core-orphans-skip/')"
peer="$("$VENV/bin/python" "$ROOT/benches/peers/neat/xor_neat_python.py" "$CONFIG" "$SEEDS" "$MAX_GENS")"

field() { echo "$1" | tr ' ' '\n' | sed -n "s/^$2=//p"; }
echo "| implementation | seeds | solved | median solving generation | ms / generation |"
echo "| --- | --- | --- | --- | --- |"
for line in "$ours" "$ours_092" "$peer"; do
  echo "| $(field "$line" impl) | $(field "$line" seeds) | $(field "$line" solved) | $(field "$line" median_generations) | $(field "$line" ms_per_generation) |"
done
ratio="$(python3 -c "print(f'{$(field "$peer" ms_per_generation) / $(field "$ours" ms_per_generation):.0f}')")"
ratio_092="$(python3 -c "print(f'{$(field "$peer" ms_per_generation) / $(field "$ours_092" ms_per_generation):.1f}')")"
echo
echo "time per generation: neat-python / neat-core = ${ratio}x (default), ${ratio_092}x (orphan_nodes = skip)"

tmp="$(mktemp -d)"
echo "$ours" > "$tmp/ours"; echo "$ours_092" > "$tmp/ours_092"; echo "$peer" > "$tmp/peer"
echo
python3 "$ROOT/benches/peers/neat/xor_stats.py" "$tmp/ours" "$tmp/peer"
python3 "$ROOT/benches/peers/neat/xor_stats.py" "$tmp/ours_092" "$tmp/peer"
rm -r "$tmp"
