#!/usr/bin/env bash
# Builds soak_run and nefsim in Release and runs both soaks (issue 17): an hour simulated of
# the flagship in one process (bench/soak_run.cpp) and a 1,000-row sweep (bench/soak_sweep.sh),
# each judged on its RSS staying within 5 % after the warm-up. The hour takes a few seconds,
# the sweep one to two minutes on 2 cores.
#
#   bench/run_soak.sh                    # build into ./build
#   BUILD_DIR=/tmp/soakbuild bench/run_soak.sh
#
# Exit status: 0 when both stay flat, 1 when one grows, 2 on an error.
set -u

ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD_DIR:-$ROOT/build}

if ! { cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DNEFSIM_BUILD_BENCH=ON >/dev/null &&
        cmake --build "$BUILD" -j2 --target soak_run nefsim; }; then
  echo "run_soak.sh: build failed" >&2
  exit 2
fi

echo "== soak_run: 3600 simulated s of examples/cartpole_spiking_lqr.yaml, 60 chunks of 60 s"
"$BUILD/bin/soak_run"
run_status=$?
echo
echo "== soak_sweep.sh: 1000 rows of 0.05 s, 2 jobs"
NEFSIM=$BUILD/bin/nefsim "$ROOT/bench/soak_sweep.sh"
sweep_status=$?
exit $((run_status > sweep_status ? run_status : sweep_status))
