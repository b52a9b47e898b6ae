#!/usr/bin/env bash
# Side-by-side Pendulum-v1 learning curves and wall time: ddpg-burn vs stable-baselines3 DDPG.
# Usage: benches/peers/ddpg/run.sh [steps] [seeds] [eval_every]   (defaults 20000 3 2000)
# Makes (or reuses) the virtualenv benches/peers/.venv. torch comes from PyPI and is large.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
venv="$root/benches/peers/.venv"
args=("${1:-20000}" "${2:-3}" "${3:-2000}")

if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -c "import stable_baselines3, gymnasium" 2>/dev/null \
    || "$venv/bin/pip" install --quiet "stable-baselines3>=2.3" "gymnasium>=1.0"

echo "== ddpg-burn (cargo run -p ddpg-burn --release --example pendulum -- ${args[*]})"
(cd "$root" && cargo run --quiet -p ddpg-burn --release --example pendulum -- "${args[@]}")
echo
echo "== stable-baselines3 DDPG (python sb3_pendulum.py ${args[*]})"
"$venv/bin/python" "$here/sb3_pendulum.py" "${args[@]}"
