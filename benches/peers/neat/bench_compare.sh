#!/usr/bin/env bash
# neat-core's criterion benches and neat-python 0.92's timings of the same operations,
# run back to back on this machine.
#   bash benches/peers/neat/bench_compare.sh
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
VENV="$ROOT/benches/peers/.venv"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
fi
"$VENV/bin/python" -c 'import neat' 2>/dev/null || "$VENV/bin/pip" install -q neat-python==0.92
echo "== neat-python 0.92 =="
"$VENV/bin/python" "$ROOT/benches/peers/neat/bench_neat_python.py" "$ROOT/crates/neat-core/configs/thesis-neat.ini"
echo "== neat-core (criterion; median in the middle of each 'time:' triple) =="
cargo bench -q -p neat-core --bench activate --bench reproduce -- --noplot 2>&1 | grep -E "^(activate|reproduce|speciate|tanh|libm|genes)|time:"
echo "== neat-python 0.92 (again, to show drift under load) =="
"$VENV/bin/python" "$ROOT/benches/peers/neat/bench_neat_python.py" "$ROOT/crates/neat-core/configs/thesis-neat.ini"
