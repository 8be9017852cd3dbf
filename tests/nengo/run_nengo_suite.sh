#!/usr/bin/env bash
# Nengo's own test suite against nefsim.nengo.Simulator, as nengo-ocl and nengo-loihi run it:
# `pytest --pyargs nengo` with the ini options of tests/nengo/pytest.ini (the simulator, and
# the tests it cannot pass, each with its reason). Nengo 4.0 and its pytest plugins come from
# ../shared/third_party (not pip-installable here); without them this says so and succeeds.
#   run_nengo_suite.sh BUILD_DIR [PYTEST ARGS...]
set -euo pipefail
build=$(realpath "$1"); shift
here=$(cd "$(dirname "$0")" && pwd)
# NENGO_THIRD_PARTY, else the shared/third_party beside the clone or one of its parents.
third=${NENGO_THIRD_PARTY:-}
if [ -z "$third" ]; then
  dir=$here
  while [ "$dir" != / ]; do
    dir=$(dirname "$dir")
    if [ -d "$dir/shared/third_party/nengo/nengo" ]; then third=$dir/shared/third_party; break; fi
  done
fi
if [ -z "$third" ] || [ ! -d "$third/nengo/nengo" ]; then
  echo "run_nengo_suite.sh: skipped: Nengo 4.0's source is not in a shared/third_party beside" \
       "this clone (set NENGO_THIRD_PARTY to the folder holding nengo/ and the pytest plugins)"
  exit 0
fi
export PYTHONPATH="$build/python:$third/nengo:$third/pytest-plt:$third/pytest-rng:$third/pytest-allclose"
# The plugins by name (nothing is pip-installed, so their entry points are not there); the
# cache tests, and test_pytest_nengo which reruns them, crash Debian's pytest 7.2
# (../shared/third_party/README.md), so they are deselected as on nengo.Simulator.
cd "$here"
exec /usr/bin/python3 -m pytest -c "$here/pytest.ini" --rootdir "$here" \
  -p pytest_plt.plugin -p pytest_rng.plugin -p pytest_allclose.plugin -p pytest_nengo \
  --pyargs nengo -q -p no:cacheprovider -k "not test_cache and not test_pytest_nengo" \
  -n "${JOBS:-2}" "$@"
