#!/usr/bin/env bash
# Reproduce + speciate, thesis config: neat-python 0.92 and neat-core run alternately,
# ROUNDS times, each pass summing one generation of each of the populations of seeds
# 1..SEEDS (median of 30 repetitions each, on fresh copies; see
# crates/neat-core/examples/reproduce_time.rs). Prints the ratio of each Python pass to
# the Rust pass right after it, then the median ratio: on a machine whose speed drifts,
# adjacent passes see the same machine, where passes minutes apart do not.
#   bash benches/peers/neat/reproduce_ratio.sh [POP_SIZE=150] [SEEDS=10] [ROUNDS=5]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
VENV="$ROOT/benches/peers/.venv"
POP="${1:-150}"; SEEDS="${2:-10}"; ROUNDS="${3:-5}"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
fi
"$VENV/bin/python" -c 'import neat' 2>/dev/null || "$VENV/bin/pip" install -q neat-python==0.92
cargo build -q --release -p neat-core --example reproduce_time
RUST="$CARGO_TARGET_DIR/release/examples/reproduce_time"
seconds() { sed -n 's/^metric=.* seconds=//p'; }
ratios=()
printf "%-6s %-14s %-14s %s\n" round neat-python neat-core ratio
for r in $(seq "$ROUNDS"); do
  py_out="$("$VENV/bin/python" "$ROOT/benches/peers/neat/bench_neat_python.py" \
    "$ROOT/crates/neat-core/configs/thesis-neat.ini" reproduce "$POP" "$SEEDS")"
  rs_out="$("$RUST" "$POP" "$SEEDS" 30)"
  if [ "$r" = 1 ]; then
    echo "neat-python: $(echo "$py_out" | grep ^genes)"
    echo "neat-core:   $(echo "$rs_out" | grep ^genes)"
  fi
  py="$(echo "$py_out" | seconds)"; rs="$(echo "$rs_out" | seconds)"
  ratio="$(python3 -c "print(f'{$py / $rs:.1f}')")"
  ratios+=("$ratio")
  printf "%-6s %-14s %-14s %s\n" "$r" "${py}s" "${rs}s" "${ratio}x"
done
python3 -c "import statistics, sys; v = sorted(map(float, sys.argv[1:])); print(f'median ratio {statistics.median(v):.1f}x (range {v[0]:.1f}-{v[-1]:.1f}x over {len(v)} rounds)')" "${ratios[@]}"
