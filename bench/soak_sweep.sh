#!/usr/bin/env bash
# The sweep soak (issue 17): a sweep of 1,000 short rows (the flagship for 0.05 s, one row per
# seed), with the sweep process's current RSS (VmRSS of the parent only: each row is a child
# process of its own) sampled every 0.2 s. After the warm-up (the first tenth of the rows) the
# RSS must stay within 5 % of its value then.
#
#   bench/soak_sweep.sh                          # build/bin/nefsim, 1000 rows
#   NEFSIM=/tmp/b/bin/nefsim ROWS=200 bench/soak_sweep.sh
#
# Exit status: 0 when RSS stays flat, 1 when it does not, 2 on an error.
set -eu

ROOT=$(cd "$(dirname "$0")/.." && pwd)
NEFSIM=${NEFSIM:-$ROOT/build/bin/nefsim}
ROWS=${ROWS:-1000}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/nefsim-soak-sweep.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
[ -x "$NEFSIM" ] || { echo "soak_sweep.sh: no $NEFSIM; build it first" >&2; exit 2; }

cat >"$TMP/soak.yaml" <<EOF
model: $ROOT/examples/cartpole_spiking_lqr.yaml
duration: 0.05
seeds: [$(seq -s ', ' 0 $((ROWS - 1)))]
EOF

start=$EPOCHREALTIME
"$NEFSIM" sweep "$TMP/soak.yaml" --out "$TMP/out" --jobs 2 >"$TMP/sweep.log" 2>&1 &
pid=$!
# One sample a line: seconds since the start, rows finished (sweep-state.jsonl has a header,
# then a line per row), VmRSS in kB and the sweep's own CPU time in clock ticks (its rows'
# not included: the machine's load does not change it). A process that has exited but not
# been waited for has no VmRSS: no sample.
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$pid/status" 2>/dev/null || true)
  cpu=$(awk '{ print $14 + $15 }' "/proc/$pid/stat" 2>/dev/null || true)
  lines=$(wc -l 2>/dev/null <"$TMP/out/sweep-state.jsonl" || echo 0)
  [ -n "$rss" ] && [ -n "$cpu" ] && echo "$EPOCHREALTIME $((lines > 0 ? lines - 1 : 0)) $rss $cpu" >>"$TMP/samples"
  sleep 0.2
done
status=0
wait "$pid" || status=$?
end=$EPOCHREALTIME
if [ "$status" -ne 0 ]; then
  tail -n 5 "$TMP/sweep.log" >&2
  echo "soak_sweep.sh: the sweep exited with status $status" >&2
  exit 2
fi

# A line per tenth of the rows, with the rate and the sweep's CPU time per row over that
# tenth: the sweep rewrites its tables after every row, so a cost that rises as rows finish
# is those rewrites growing with the table.
awk -v rows="$ROWS" -v start="$start" -v tick="$(getconf CLK_TCK)" \
    -v wall="$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" '
  { t[NR] = $1 - start; n[NR] = $2; rss[NR] = $3; cpu[NR] = $4 / tick }
  END {
    for (i = 1; i <= NR && n[i] < rows / 10; ++i) {}
    if (i > NR) { print "soak_sweep: no sample after the warm-up (too few rows?)"; exit 2 }
    print "rows done    wall s   RSS MiB    rows/s  sweep CPU ms/row (since the line above)"; next_tenth = rows / 10
    for (j = 1; j <= NR; ++j)
      if (n[j] >= next_tenth) {
        printf "%9d %9.1f %9.2f %9.1f %9.1f\n", n[j], t[j], rss[j] / 1024, (n[j] - last_n) / (t[j] - last_t),
               1000 * (cpu[j] - last_cpu) / (n[j] - last_n)
        next_tenth = n[j] + rows / 10; last_n = n[j]; last_t = t[j]; last_cpu = cpu[j]
      }
    ref = rss[i]; worst = 0; peak = ref
    for (j = i + 1; j <= NR; ++j) {
      d = (rss[j] > ref ? rss[j] - ref : ref - rss[j]) / ref; if (d > worst) worst = d
      if (rss[j] > peak) peak = rss[j]
    }
    printf "soak_sweep: %d rows in %.1f s, %.1f rows/s; %d RSS samples, peak %.2f MiB, %.2f MiB at the end (%.1f KiB per row after the warm-up)\n",
           rows, wall, rows / wall, NR, peak / 1024, rss[NR] / 1024, (rss[NR] - ref) / (n[NR] - n[i])
    printf "soak_sweep: RSS after %d rows: %.2f MiB; max deviation after it %.2f %% (limit 5 %%): %s\n",
           n[i], ref / 1024, 100 * worst, worst <= 0.05 ? "flat" : "GROWS"
    exit worst <= 0.05 ? 0 : 1
  }' "$TMP/samples"
