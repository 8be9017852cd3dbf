#!/usr/bin/env bash
# Two builds side by side, alternating, so that this noisy machine's drift falls on both:
# the flagship's run time through `nefsim run` (run_seconds of summary.json, 10 simulated s)
# and bench_control's BM_Example/cartpole_spiking_lqr, ROUNDS times each (default 11).
#
#   bench/compare_builds.sh OLD_BIN_DIR NEW_BIN_DIR
#
# Each BIN_DIR holds a nefsim and a bench_control. Prints the medians and new / old.
set -eu
old=$1 new=$2
rounds=${ROUNDS:-11}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
out=$(mktemp -d "${TMPDIR:-/tmp}/nefsim-compare.XXXXXX")
trap 'rm -rf "$out"' EXIT

run_seconds() {  # BIN_DIR: the flagship's run_seconds, in ms
  "$1/nefsim" run "$ROOT/examples/cartpole_spiking_lqr.yaml" --summary-only --out "$out/run" >/dev/null
  /usr/bin/python3 -c "import json; print(1e3 * json.load(open('$out/run/summary.json'))['run_seconds'])"
}
bench_ms() {  # BIN_DIR: bench_control's flagship, in ms
  "$1/bench_control" --benchmark_filter='BM_Example/cartpole_spiking_lqr' --benchmark_format=json 2>/dev/null |
    /usr/bin/python3 -c "import json, sys; print(json.load(sys.stdin)['benchmarks'][0]['real_time'])"
}
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

for _ in $(seq "$rounds"); do
  run_seconds "$old" >>"$out/run_old"; run_seconds "$new" >>"$out/run_new"
  bench_ms "$old" >>"$out/bench_old"; bench_ms "$new" >>"$out/bench_new"
done
for what in run bench; do
  o=$(median <"$out/${what}_old") n=$(median <"$out/${what}_new")
  label=$([ "$what" = run ] && echo "nefsim run, flagship run_seconds" || echo "bench_control flagship")
  printf '%-36s old %8.3f ms  new %8.3f ms  new/old %.3f  (medians of %d, alternating)\n' \
    "$label" "$o" "$n" "$(awk "BEGIN {print $n / $o}")" "$rounds"
done
