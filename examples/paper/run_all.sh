#!/usr/bin/env bash
# Run every sweep spec in examples/paper/ and write examples/paper/RESULTS.md.
#
# Usage (from the repository root; builds nothing):
#   NEFSIM=build/bin/nefsim JOBS=2 examples/paper/run_all.sh
#
# Outputs go to out/paper/<spec name>/results.csv; the wall time of each sweep (the
# ensemble-size one is quoted in RESULTS.md) goes to out/paper/timing.txt; each sweep's figures
# (nefsim plot) go to examples/paper/figures/<spec name>/, where RESULTS.md embeds them.
set -euo pipefail

NEFSIM=${NEFSIM:-build/bin/nefsim}
JOBS=${JOBS:-2}
OUT=out/paper

if [[ ! -x $NEFSIM ]]; then
  echo "run_all.sh: no nefsim binary at '$NEFSIM' (build it first, or set NEFSIM)" >&2
  exit 1
fi
if [[ ! -d examples/paper ]]; then
  echo "run_all.sh: run me from the repository root (no examples/paper here)" >&2
  exit 1
fi

mkdir -p "$OUT"
timing=$OUT/timing.txt
echo "jobs $JOBS" >"$timing"

for spec in examples/paper/*.yaml; do
  name=$(basename "$spec" .yaml)
  echo "== $name"
  start=$(date +%s.%N)
  # --restart: every row runs again, so that the wall time is the whole sweep's, not a resume's.
  "$NEFSIM" sweep "$spec" --jobs "$JOBS" --out "$OUT/$name" --restart
  end=$(date +%s.%N)
  seconds=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')
  echo "$name $seconds" >>"$timing"
  echo "   $name: $seconds s wall"
  rm -rf "examples/paper/figures/$name"
  "$NEFSIM" plot "$OUT/$name" --out "examples/paper/figures/$name"
done

/usr/bin/python3 examples/paper/make_results.py "$OUT"
