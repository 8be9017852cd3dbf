#!/usr/bin/env bash
# Every public header compiles on its own (a program may include any one of them first):
#   headers_compile_alone.sh CXX SOURCE_DIR
# Each is compiled with -fsyntax-only against the include folders of the five libraries and
# Eigen, two at a time.
set -euo pipefail
cxx=$1
src=$2
includes=()
for lib in core models frontend backends run; do includes+=("-I$src/$lib/include"); done
includes+=(-I/usr/include/eigen3)
export cxx
export includes_text="${includes[*]}"
cd "$src"
find core/include models/include frontend/include backends/include run/include -name '*.hpp' | sort |
  sed 's|^[a-z]*/include/||' |
  xargs -P 2 -I{} bash -c 'echo "#include \"{}\"" | $cxx -std=c++20 -fsyntax-only -Wall -Wextra $includes_text -x c++ - 2>&1 | sed "s|^|{}: |"; exit ${PIPESTATUS[1]}' \
  && echo "every public header compiles alone"
