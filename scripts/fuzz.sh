#!/usr/bin/env bash
# Coverage-guided fuzzing (cargo-fuzz / libFuzzer) of every input path: runs each target of
# fuzz/fuzz_targets/ for SECONDS from its committed corpus fuzz/corpus/<target>/, one
# target at a time, with a 1 s timeout per input and a 2 GB memory limit. Exits non-zero
# when any target found a crash, an oracle failure, a timeout or an out-of-memory; the
# input that did it is in fuzz/artifacts/<target>/. docs/fuzzing.md explains the targets.
#
#   scripts/fuzz.sh 60                 # every target 60 s
#   scripts/fuzz.sh 600 structured     # one target
#   FUZZ_SANITIZER=address scripts/fuzz.sh 60   # with AddressSanitizer (slower)
#   FUZZ_TIMEOUT=10 nice -n 19 scripts/fuzz.sh 3600  # on a loaded machine (see below)
#
# The timeout is wall-clock time: on a machine busy with other work a niced fuzzer can be
# descheduled for over a second, which libFuzzer reports as a timeout. FUZZ_TIMEOUT raises
# it; an input slower than 1 s is still reported ("Slowest unit" in the log, the input in
# fuzz/artifacts/<target>/slow-unit-*), to replay unloaded.
#
# New inputs go to fuzz/target/corpus/<target>/ (not committed); `cargo +nightly fuzz cmin`
# folds them into the committed corpus (docs/fuzzing.md).
set -euo pipefail

usage="usage: scripts/fuzz.sh SECONDS [TARGET...]"
SECS=${1:?$usage}
shift
if ! [[ "$SECS" =~ ^[0-9]+$ ]] || [ "$SECS" -lt 1 ]; then
    echo "$usage (SECONDS a whole number >= 1, got '$SECS')" >&2
    exit 2
fi
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT/fuzz"
SANITIZER=${FUZZ_SANITIZER:-none}
TIMEOUT=${FUZZ_TIMEOUT:-1}
if ! [[ "$TIMEOUT" =~ ^[0-9]+$ ]] || [ "$TIMEOUT" -lt 1 ]; then
    echo "FUZZ_TIMEOUT must be a whole number of seconds >= 1, got '$TIMEOUT'" >&2
    exit 2
fi

# What it needs: the nightly toolchain and cargo-fuzz.
if ! rustup toolchain list | grep -q '^nightly'; then
    rustup toolchain install nightly --profile minimal
fi
if ! command -v cargo-fuzz > /dev/null; then
    cargo install cargo-fuzz --locked
fi

ALL=(grasp_file constant_force_file structured cli_specs)
if [ $# -gt 0 ]; then TARGETS=("$@"); else TARGETS=("${ALL[@]}"); fi

# -a: debug assertions and overflow checks on, as in the test profile.
cargo +nightly fuzz build -s "$SANITIZER" -a

failed=()
mkdir -p target/logs
for t in "${TARGETS[@]}"; do
    mkdir -p "target/corpus/$t" "corpus/$t" "artifacts/$t"
    log="target/logs/$t.log"
    echo "== $t: ${SECS}s (log $log)"
    if cargo +nightly fuzz run -s "$SANITIZER" -a "$t" "target/corpus/$t" "corpus/$t" -- \
        -max_total_time="$SECS" -timeout="$TIMEOUT" -report_slow_units=1 \
        -rss_limit_mb=2048 -print_final_stats=1 \
        > "$log" 2>&1; then
        grep -E '^#[0-9]+.*(DONE|pulse)' "$log" | tail -1 || true
        grep -E 'stat::number_of_executed_units|stat::peak_rss_mb' "$log" || true
        grep -E '^Slowest unit' "$log" | tail -3 || true
    else
        echo "!! $t: a finding (see $log and fuzz/artifacts/$t/)" >&2
        grep -E 'panicked|ERROR|Test unit written' "$log" | head -5 >&2 || true
        failed+=("$t")
    fi
done
if [ ${#failed[@]} -gt 0 ]; then
    echo "findings in: ${failed[*]}" >&2
    exit 1
fi
echo "no findings"
