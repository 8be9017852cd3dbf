#!/usr/bin/env bash
# Builds nefsim in Release, runs the engine and control benchmarks (medians over repetitions), measures
# the peak RSS of a 10,000-neuron decoder solve and of `nefsim run` on the communication
# channel, each in its own process, and prints every figure against its floor.
#
#   bench/run_benchmarks.sh            # build into ./build and run everything
#   BUILD_DIR=/tmp/b REPS=3 bench/run_benchmarks.sh
#
# Exit status: 0 when every figure meets its floor, 1 when one misses it, 2 on an error.
# See bench/README.md for what the figures mean.
set -eu

ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD_DIR:-$ROOT/build}
REPS=${REPS:-5}
OUT=$(mktemp -d "${TMPDIR:-/tmp}/nefsim-bench.XXXXXX")
trap 'rm -rf "$OUT"' EXIT

die() { echo "run_benchmarks.sh: $*" >&2; exit 2; }

# --- build ------------------------------------------------------------------------------
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DNEFSIM_BUILD_BENCH=ON >/dev/null ||
  die "cmake configure failed"
cmake --build "$BUILD" -j2 --target bench_engine bench_control nefsim || die "build failed"
# Executables go to $BUILD/bin (CMAKE_RUNTIME_OUTPUT_DIRECTORY), else next to their sources.
find_exe() { for f in "$BUILD/bin/$1" "$BUILD/$2/$1"; do [ -x "$f" ] && { echo "$f"; return; }; done; echo "$BUILD/bin/$1"; }
BENCH=$(find_exe bench_engine bench)
CONTROL=$(find_exe bench_control bench)
NEFSIM=$(find_exe nefsim frontend)
[ -x "$BENCH" ] || die "no $BENCH after the build"
[ -x "$NEFSIM" ] || die "no $NEFSIM after the build"

# --- run --------------------------------------------------------------------------------
COMMON="--benchmark_repetitions=$REPS --benchmark_report_aggregates_only=true --benchmark_out_format=json"

echo "== engine benchmarks ($REPS repetitions, medians)"
# shellcheck disable=SC2086
# Interleaved repetitions, so a ratio such as PES's compares runs made side by side.
"$BENCH" $COMMON --benchmark_enable_random_interleaving=true --benchmark_out="$OUT/engine.json" \
  --benchmark_filter='CommunicationChannel|PesChannel|NeuronUpdates|NeuronGroupStep|DecoderSolve/2048' ||
  die "bench_engine failed"

echo
echo "== control benchmarks: the shipped cartpole examples, 10 simulated s each"
# shellcheck disable=SC2086
"$CONTROL" $COMMON --benchmark_out="$OUT/control.json" || die "bench_control failed"

echo
echo "== 10,000-neuron decoder solve, alone in its own process (for its peak RSS)"
# shellcheck disable=SC2086
"$BENCH" $COMMON --benchmark_out="$OUT/solve.json" --benchmark_filter='DecoderSolve/10000' ||
  die "bench_engine (DecoderSolve/10000) failed"

echo
echo "== nefsim run examples/communication_channel.yaml"
CHANNEL=$ROOT/examples/communication_channel.yaml
if [ -f "$CHANNEL" ]; then
  "$NEFSIM" run "$CHANNEL" --out "$OUT/channel" || die "nefsim run failed"
else
  echo "missing: $CHANNEL"
fi

# --- read the figures -------------------------------------------------------------------
# median FILE NAME_PREFIX KEY: KEY of the median aggregate of the benchmark whose name starts
# with NAME_PREFIX (names carry suffixes such as /real_time), from Google Benchmark's JSON;
# with a single repetition (no aggregates), KEY of the one run.
median() {
  awk -v prefix="\"name\": \"$2" -v key="\"$3\":" '
    index($0, "\"name\":") {
      in_median = index($0, prefix) && index($0, "_median\"")
      in_plain = index($0, prefix) && !index($0, "_mean\"") && !index($0, "_median\"") &&
                 !index($0, "_stddev\"") && !index($0, "_cv\"")
      next
    }
    (in_median || in_plain) && index($0, key) {
      v = $0; sub(/.*": */, "", v); sub(/,[[:space:]]*$/, "", v)
      if (in_median && med == "") med = v
      if (in_plain && plain == "") plain = v
    }
    END { print (med != "" ? med : plain) }
  ' "$1"
}
# json_number FILE KEY: the first number stored under KEY in a JSON file.
json_number() {
  tr ',' '\n' <"$1" | sed -n "s/.*\"$2\": *\([-0-9.eE+]*\).*/\1/p" | head -n 1
}

E=$OUT/engine.json
S=$OUT/solve.json
channel_ms=$(median "$E" BM_CommunicationChannel real_time)
channel_rtf=$(median "$E" BM_CommunicationChannel real_time_factor)
pes_plain_ms=$(median "$E" BM_PesChannel/0 real_time)
pes_learn_ms=$(median "$E" BM_PesChannel/1 real_time)
pes_ratio=""
[ -n "$pes_plain_ms" ] && [ -n "$pes_learn_ms" ] &&
  pes_ratio=$(awk -v a="$pes_learn_ms" -v b="$pes_plain_ms" 'BEGIN { printf "%.4g", a / b }')
updates_sim=$(median "$E" BM_NeuronUpdates/10000 neuron_updates_per_second)
updates_group=$(median "$E" BM_NeuronGroupStep/10000 neuron_updates_per_second)
solve2048_ms=$(median "$E" BM_DecoderSolve/2048 real_time)
solve10000_ms=$(median "$S" BM_DecoderSolve/10000 real_time)
solve10000_rss=$(median "$S" BM_DecoderSolve/10000 peak_rss_mib)
C=$OUT/control.json
lqr_ms=$(median "$C" BM_Example/cartpole_lqr/ real_time)
spiking_ms=$(median "$C" BM_Example/cartpole_spiking_lqr real_time)
spiking_rtf=$(median "$C" BM_Example/cartpole_spiking_lqr real_time_factor)
mpc_rtf=$(median "$C" BM_Example/cartpole_mpc real_time_factor)
mpc_every_rtf=$(median "$C" BM_MpcEveryStep real_time_factor)
loihi_ms=$(median "$C" BM_LoihiExample/cartpole_spiking_lqr real_time)
loihi_rtf=$(median "$C" BM_LoihiExample/cartpole_spiking_lqr real_time_factor)
map2048_ms=$(median "$C" BM_LoihiMap2048 real_time)
channel_rss=""
[ -f "$OUT/channel/summary.json" ] && channel_rss=$(json_number "$OUT/channel/summary.json" peak_rss_mib)

ms_to_s() { [ -n "$1" ] && awk -v v="$1" 'BEGIN { printf "%.4g", v / 1000 }'; }
solve2048_s=$(ms_to_s "$solve2048_ms" || true)
solve10000_s=$(ms_to_s "$solve10000_ms" || true)
map2048_s=$(ms_to_s "$map2048_ms" || true)

# --- table ------------------------------------------------------------------------------
failed=0
# row LABEL VALUE OP FLOOR UNIT: OP is "<", ">=" or "-" (no floor, for context only).
row() {
  label=$1 value=$2 op=$3 floor=$4 unit=$5
  if [ -z "$value" ]; then
    verdict=MISSING
    failed=1
  elif [ "$op" = "-" ]; then
    verdict=info
  elif awk -v v="$value" -v f="$floor" -v op="$op" \
      'BEGIN { exit !((op == "<" && v + 0 < f + 0) || (op == ">=" && v + 0 >= f + 0)) }'; then
    verdict=pass
  else
    verdict=FAIL
    failed=1
  fi
  [ "$op" = "-" ] && floor_text="-" || floor_text="$op $floor"
  if [ -n "$value" ]; then value=$(awk -v v="$value" 'BEGIN { printf "%.4g", v }'); else value="?"; fi
  printf '%-46s %12s %-8s %12s  %s\n' "$label" "$value" "$unit" "$floor_text" "$verdict"
}

echo
echo "== figures (medians of $REPS repetitions)"
printf '%-46s %12s %-8s %12s  %s\n' figure value unit floor verdict
row "channel: run time per 10 simulated s"          "$channel_ms"     "<"  10      ms
row "channel: real-time factor"                     "$channel_rtf"    "-"  ""      x
row "PES channel: run time with learning / without" "$pes_ratio"      "<"  1.30    x
row "neuron updates/s, simulator (10,000 LIF)"      "$updates_sim"    ">=" 5e8     1/s
row "neuron updates/s, NeuronGroup::step alone"     "$updates_group"  "-"  ""      1/s
row "decoder solve, 2048 neurons (build)"           "$solve2048_s"    "<"  0.2     s
row "decoder solve, 10,000 neurons (build)"         "$solve10000_s"   "<"  10      s
row "decoder solve, 10,000 neurons: peak RSS"       "$solve10000_rss" "<"  1907    MiB
row "nefsim run communication_channel: peak RSS"    "$channel_rss"    "<"  30      MiB
row "LQR cartpole: run time per 10 simulated s"     "$lqr_ms"         "<"  5       ms
row "spiking LQR cartpole (100 LIF): per 10 s"      "$spiking_ms"     "<"  10      ms
row "spiking LQR cartpole: real-time factor"        "$spiking_rtf"    "-"  ""      x
row "MPC cartpole (horizon 20): real-time factor"   "$mpc_rtf"        ">=" 10      x
row "MPC re-planning every step: real-time factor"  "$mpc_every_rtf"  ">=" 10      x
row "loihi backend, spiking cartpole: per 10 s"     "$loihi_ms"       "<"  100     ms
row "loihi backend, spiking cartpole: real-time f." "$loihi_rtf"      ">=" 100     x
row "nefsim map, 2048-neuron cartpole"              "$map2048_s"      "<"  1       s
echo "(2 GB = 2e9 bytes = 1907 MiB)"
exit "$failed"
