#!/usr/bin/env bash
# The installed CMake package, as a program of yours uses it: installs BUILD_DIR to a temporary
# prefix, builds examples/cpp against it with the compiler's default flags (no -march), and
# checks that the C++ flagship's run folder is the one `nefsim run` writes for
# examples/cartpole_spiking_lqr.yaml (apart from timings and the model's path), and that
# the other examples succeed; and that the installed Python package (if built) imports from
# the prefix and runs the flagship as the executable does.
#   check_installed_package.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "$1")
source=$(realpath "$2")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Flags from the environment would defeat the point: a default-flags program.
unset CXXFLAGS LDFLAGS

cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$source/examples/cpp" -B "$tmp/examples" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/examples" -j "$(nproc 2>/dev/null || echo 2)" >/dev/null

cd "$source"
"$tmp/examples/cartpole_spiking_lqr" "$tmp/cpp"
"$build/bin/nefsim" run examples/cartpole_spiking_lqr.yaml --out "$tmp/cli" >/dev/null
/usr/bin/python3 "$source/tests/package/compare_run_folders.py" "$tmp/cli" "$tmp/cpp"
"$tmp/examples/custom_plant"
"$tmp/examples/seed_sweep"

# The Python package from the prefix, where a build has it: the flagship's metrics are the
# executable's, and nefsim.sweep finds the installed executable beside the package.
site=$(ls -d "$tmp"/prefix/lib/python3*/site-packages 2>/dev/null || true)
if [ -n "$site" ]; then
  PYTHONPATH="$site" /usr/bin/python3 - "$tmp/cli/summary.json" "$tmp/prefix/bin/nefsim" <<'PY'
import json, sys
import nefsim
report = nefsim.run(nefsim.load("examples/cartpole_spiking_lqr.yaml"))
cli = json.load(open(sys.argv[1]))
assert report.summary["metrics"] == cli["metrics"], "the installed package's run differs"
assert nefsim._executable() == sys.argv[2], nefsim._executable()
PY
fi
