#!/usr/bin/env bash
# Performance measurements of graspstab (see docs/performance.md).
#
#   scripts/bench.sh criterion [FILTER]  criterion benches, short runs (wall clock)
#   scripts/bench.sh callgrind           instructions per evaluation (stable on a busy machine)
#   scripts/bench.sh mix [ARGS]          the same by function and kind of instruction
#                                        (scripts/instruction_mix.py; e.g. --batch-mix)
#   scripts/bench.sh numpy               the NumPy comparison (scripts/compare_numpy.py)
#
# Wall-clock figures on a shared machine move by ±20 %; compare commits with `callgrind`.
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"

# Instructions executed by `time_evaluate ARGS... --repeats N --rounds 1`.
instructions() {
  local n="$1"
  shift
  local out
  out="$(mktemp)"
  valgrind --tool=callgrind --callgrind-out-file="$out" \
    "$target/profiling/examples/time_evaluate" --repeats "$n" --rounds 1 "$@" >/dev/null 2>&1
  awk '/^(summary|totals):/ { print $2; exit }' "$out"
  rm -f "$out"
}

case "${1:-criterion}" in
  criterion)
    shift || true
    cargo bench --bench evaluate -- --warm-up-time 1 --measurement-time 3 "$@"
    ;;
  callgrind)
    command -v valgrind >/dev/null || { echo "valgrind is required" >&2; exit 1; }
    cargo build --quiet --profile profiling --example time_evaluate
    # The difference of two runs removes start-up, set-up and the final report.
    for mode in "" "--sensitivity" "--sensitivity --into"; do
      small=$(instructions 1000 $mode)
      large=$(instructions 11000 $mode)
      echo "instructions per evaluation${mode:+ with $mode}: $(( (large - small) / 10000 ))"
    done
    ;;
  mix)
    shift
    command -v valgrind >/dev/null || { echo "valgrind is required" >&2; exit 1; }
    cargo build --quiet --profile profiling --example time_evaluate
    python3 scripts/instruction_mix.py "$@"
    ;;
  numpy)
    python3 scripts/compare_numpy.py
    ;;
  *)
    echo "usage: $0 [criterion [FILTER] | callgrind | mix [ARGS] | numpy]" >&2
    exit 2
    ;;
esac
