#!/usr/bin/env bash
# One entry point for developers and CI: installs what is missing, builds, runs.
#   ./dev.sh example         build and run the flagship example, the spiking-LQR cartpole, and
#                            draw its figures (writes out/cartpole_spiking_lqr and its figures/)
#   ./dev.sh test            build and run the whole test suite (with the installed-package check,
#                            tests/package/check_installed_package.sh)
#   ./dev.sh test-fast       build and run the unit tests only (CTest label unit: no CLI, sweep,
#                            every-example, plot or package test)
#   ./dev.sh test-nengo [ARGS] Nengo's own test suite against nefsim.nengo.Simulator, when
#                            Nengo's source is in ../shared/third_party (tests/nengo/)
#   ./dev.sh test-sanitize   the same under AddressSanitizer and UndefinedBehaviorSanitizer
#   ./dev.sh bench           build and run the benchmarks (bench/README.md)
#   ./dev.sh fuzz [SECONDS]  build the libFuzzer targets (fuzz/) with clang++ under ASan and UBSan
#                            into build-fuzz/ and run each for SECONDS (default 60; 0: replay
#                            the corpus and saved bug inputs only, as CI does)
#   ./dev.sh format          rewrite every C++ file of the project in place with .clang-format
#   ./dev.sh format-check    fail if a C++ file is not formatted, listing them (CI runs this)
#   ./dev.sh lint            format-check, then clang-tidy's checks (.clang-tidy) over every
#                            translation unit, recording the ones that pass in
#                            .ci/lint-clean.txt (commit it)
#   ./dev.sh lint-changed    clang-tidy over the translation units not recorded as passed, by
#                            their content and their headers' (CI runs this; .ci/lint_cache.py)
set -euo pipefail
cd "$(dirname "$0")"

packages=(cmake g++ libeigen3-dev libboost-graph-dev libboost-program-options-dev libyaml-cpp-dev
          libopenblas-dev libsleef-dev libmuparser-dev nlohmann-json3-dev libgtest-dev googletest
          libbenchmark-dev python3-matplotlib pybind11-dev python3-dev python3-numpy python3-pytest)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "dev.sh: installing ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
  fi
}

jobs=$(nproc 2>/dev/null || echo 2)

# The project's C++ files, tracked or new (git's ignores keep build*/ and out/ out): what
# `format` rewrites and `lint` checks.
cpp_files() {
  local dirs=(core models frontend backends run tests bench examples/cpp fuzz)
  if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git ls-files --cached --others --exclude-standard -- "${dirs[@]}" | grep -E '\.(cpp|hpp|h)$'
  else
    find "${dirs[@]}" -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) | sort
  fi
}

# Fails listing every C++ file the formatter would change.
check_format() {
  local unformatted=()
  while read -r f; do
    clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || unformatted+=("$f")
  done < <(cpp_files)
  if ((${#unformatted[@]})); then
    printf '  %s\n' "${unformatted[@]}"
    echo "dev.sh: ${#unformatted[@]} files are not formatted (./dev.sh format rewrites them)"
    return 1
  fi
}

# configure DIR [cmake args...]; each command then builds only the targets it runs.
configure() {
  local dir=$1; shift
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
}

# clang-tidy reads the compile commands of a build of its own, configured but not built: build/'s
# commands include GCC's precompiled headers, which clang cannot read, so this one turns them
# off. It has every target but the fuzz targets (clang-only; their entry functions,
# fuzz/entries.cpp, are in the tests).
tidy_dirs="core|models|frontend|backends|run|tests|bench|fuzz|examples"
configure_tidy() {
  configure build-tidy -DNEFSIM_PCH=OFF -DNEFSIM_BUILD_BENCH=ON
}

case "${1:-}" in
  example)
    install_missing
    configure build
    cmake --build build -j "$jobs" --target nefsim nefsim_plot
    build/bin/nefsim run examples/cartpole_spiking_lqr.yaml --out out/cartpole_spiking_lqr
    build/bin/nefsim plot out/cartpole_spiking_lqr
    ;;
  test)
    install_missing
    # Everything but the benchmarks (bench/run_benchmarks.sh turns them back on in build/).
    configure build -DNEFSIM_BUILD_BENCH=OFF
    cmake --build build -j "$jobs"
    ctest --test-dir build --output-on-failure -j "$jobs"
    ;;
  test-nengo)
    packages+=(python3-pytest-xdist python3-scipy)  # Nengo's suite in parallel, and its scipy tests
    install_missing
    configure build -DNEFSIM_BUILD_BENCH=OFF
    cmake --build build -j "$jobs" --target nefsim_python
    shift
    tests/nengo/run_nengo_suite.sh build "$@"
    ;;
  test-fast)
    install_missing
    # The unit half only (tests/unit, label unit): the libraries, the unit test executable and
    # the nefsim executable (two unit tests run it: nefsim map --json, a run under ulimit -v).
    configure build -DNEFSIM_BUILD_BENCH=OFF
    cmake --build build -j "$jobs" --target nefsim_unit_tests
    ctest --test-dir build --output-on-failure -j "$jobs" -L unit
    ;;
  test-sanitize)
    install_missing
    # -O1 with line tables only (-g1): the sanitizers' reports keep file:line, and the
    # Eigen-heavy tests compile in half the time of -O2 -g. UBSan's pointer checks (null,
    # alignment, object-size, vptr) are left to ASan, which reports null and out-of-bounds
    # accesses itself; instrumenting every Eigen member access for them costs 40 % of the
    # build. UBSan keeps its arithmetic checks (signed overflow, shifts, float casts, bounds).
    # The Python package is left out: its module would need the sanitizers' runtime preloaded
    # into the interpreter. Its tests run in ./dev.sh test.
    configure build-sanitize -DNEFSIM_SANITIZE=address,undefined -DNEFSIM_BUILD_BENCH=OFF \
      -DNEFSIM_BUILD_PYTHON=OFF \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG -fno-sanitize=null,alignment,object-size,vptr"
    cmake --build build-sanitize -j "$jobs"
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --test-dir build-sanitize --output-on-failure -j "$jobs"
    ;;
  bench)
    install_missing
    bench/run_benchmarks.sh
    ;;
  fuzz)
    packages+=(clang libclang-rt-14-dev)  # libFuzzer; only this command needs them
    install_missing
    seconds=${2:-60}
    # -O1 with line tables, as for test-sanitize: reports keep file:line, the build stays short.
    configure build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DNEFSIM_FUZZ=ON -DNEFSIM_SANITIZE=address,undefined \
      -DNEFSIM_BUILD_TESTS=OFF -DNEFSIM_BUILD_BENCH=OFF -DNEFSIM_BUILD_PYTHON=OFF \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG"
    cmake --build build-fuzz -j "$jobs" --target fuzz_all
    # Each target over its corpus (which keeps what earlier runs found) and the inputs of the bugs
    # it found before. A crash, leak, timeout or huge allocation leaves its input in
    # build-fuzz/artifacts/<target>/; the command fails once every target has run.
    failed=()
    for t in model_file sweep_spec chip_profile decoder_cache; do
      dirs=("build-fuzz/corpus/$t")
      [ -d "fuzz/regressions/$t" ] && dirs+=("fuzz/regressions/$t")
      dict=()
      [ "$t" = decoder_cache ] || dict=(-dict=fuzz/yaml.dict)
      mkdir -p "build-fuzz/artifacts/$t"
      log="build-fuzz/fuzz_$t.log"
      # 0 seconds: replay the corpus and the saved bug inputs only, the same inputs every time
      # (what CI runs); otherwise explore for that long.
      budget=(-max_total_time="$seconds")
      [ "$seconds" = 0 ] && budget=(-runs=0)
      if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 "build-fuzz/bin/fuzz_$t" \
           "${budget[@]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "${dict[@]}" \
           -artifact_prefix="build-fuzz/artifacts/$t/" "${dirs[@]}" >"$log" 2>&1; then
        echo "dev.sh: fuzz_$t: $(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$') runs in ${seconds} s, no failure"
      else
        tail -n 40 "$log"
        echo "dev.sh: fuzz_$t FAILED (log: $log, input: build-fuzz/artifacts/$t/)"
        failed+=("$t")
      fi
    done
    ((${#failed[@]} == 0))
    ;;
  format)
    packages=(clang-format)
    install_missing
    cpp_files | xargs -r clang-format -i
    ;;
  format-check)
    packages=(clang-format)
    install_missing
    check_format
    ;;
  lint)
    packages+=(clang-format clang-tidy)
    install_missing
    # Formatting first; clang-tidy runs either way, so that one run shows both, and the command
    # fails at the end.
    failed=()
    check_format || failed+=(format)
    configure_tidy
    if run-clang-tidy -p build-tidy -j "$jobs" -quiet "$PWD/($tidy_dirs)/"; then
      .ci/lint_cache.py record build-tidy
    else
      failed+=(clang-tidy)
    fi
    if ((${#failed[@]})); then
      echo "dev.sh: lint FAILED: ${failed[*]}"
      exit 1
    fi
    ;;
  lint-changed)
    packages+=(clang-tidy)
    install_missing
    configure_tidy
    mapfile -t pending < <(.ci/lint_cache.py pending build-tidy | grep -E "^$PWD/($tidy_dirs)/" || true)
    if ((${#pending[@]} == 0)); then
      echo "dev.sh: every translation unit is recorded as passing clang-tidy (.ci/lint-clean.txt)"
      exit 0
    fi
    echo "dev.sh: clang-tidy over ${#pending[@]} translation units not recorded as passing"
    run-clang-tidy -p build-tidy -j "$jobs" -quiet "${pending[@]}"
    .ci/lint_cache.py record build-tidy "${pending[@]}"
    ;;
  *)
    echo "usage: ./dev.sh example|test|test-fast|test-nengo|test-sanitize|bench|fuzz [SECONDS]|format|format-check|lint|lint-changed" >&2
    exit 2
    ;;
esac
