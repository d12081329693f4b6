#!/bin/bash
# The pair loops' lane blocks (`#pragma omp simd`, core/lanes.hpp) must vectorise: a scalar
# lane loop gives the same numbers at a fraction of the speed, so nothing else would notice.
# Compiles tests/lanes_vectorised.cpp with the project's own compile options and reads GCC's
# report: every lane loop of every variant vectorised, none missed. On x86-64 it compiles a
# second time tuned for AMD cores, where gathers are emulated and a load under a condition
# (a masked gather) keeps a loop scalar.
# Usage: check_vectorised.sh CXX SOURCE_DIR "OPTIONS..." [EXTRA_FLAGS...]
# Exit 77 (skipped) where the compiler is not GCC or the build does not optimise.
set -u
cxx=$1 src=$2 options=$3
shift 3
extra=("$@")
macros=$("$cxx" -dM -E -x c++ - </dev/null 2>/dev/null)
if ! grep -q "__GNUC__" <<<"$macros" || grep -q "__clang__" <<<"$macros"; then
  echo "skipped: the vectorisation report read here is GCC's"; exit 77
fi
if ! grep -qE -- "-O(2|3)" <<<"$options"; then
  echo "skipped: the build does not optimise (options: $options)"; exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
files=("$src/include/gransph/physics/forces.hpp" "$src/include/gransph/physics/rates.hpp"
  "$src/include/gransph/neighbours/neighbour_list.hpp")
variants=("")
[[ $(uname -m) == x86_64 ]] && variants+=("-march=x86-64-v3 -mtune=znver3")
# The variants compile side by side (ctest gives this test two processors).
for k in "${!variants[@]}"; do
  # shellcheck disable=SC2086  # the options are a list of words
  "$cxx" $options ${variants[$k]} "${extra[@]}" -std=c++20 -I"$src/include" -c "$src/tests/lanes_vectorised.cpp" \
    -o "$work/lanes$k.o" -fopt-info-vec-all="$work/report$k.txt" 2>"$work/errors$k.txt" &
  pids[$k]=$!
done
status=0
for k in "${!variants[@]}"; do
  variant=${variants[$k]}
  if ! wait "${pids[$k]}"; then
    echo "FAIL: tests/lanes_vectorised.cpp does not compile:"; head -20 "$work/errors$k.txt"; exit 1
  fi
  for f in "${files[@]}"; do
    name=${f#"$src"/}
    for pragma in $(grep -n "#pragma omp simd" "$f" | cut -d: -f1); do
      # GCC places a loop on its header or on the first statement of its body.
      line=$((pragma + 1))
      lines=$(grep -F -e "$f:$line:" -e "$f:$((line + 1)):" "$work/report$k.txt")
      done_=$(grep -c "optimized: loop vectorized" <<<"$lines")
      missed=$(grep -c "couldn't vectorize loop" <<<"$lines")
      echo "${variant:-project options}: $name:$line vectorised $done_ times, scalar $missed times (over its variants)"
      if [[ $done_ -eq 0 || $missed -ne 0 ]]; then
        status=1
        grep "missed: not vectorized" <<<"$lines" | sort | uniq -c | head -5
      fi
    done
  done
done
[[ $status -eq 0 ]] && echo "every lane loop vectorised" || echo "FAIL: a lane loop stays scalar"
exit $status
