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
#   FUZZ_JOBS=2 scripts/fuzz.sh 3600 structured     # two fuzzers sharing one corpus
#
# `structured` is built without libFuzzer's comparison tracing (--no-trace-compares, its
# own build in fuzz/target/no-trace-compares/): its input is `arbitrary`-derived, so the
# magic values that tracing finds are enum tags and lengths that edge coverage already
# tells apart, and the tracing callbacks (every integer comparison, every slice iterator
# step) took 2.2x the time of the target itself. The byte-level targets keep it (key
# names, number syntax).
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

ALL=(grasp_file spatial_file constant_force_file structured cli_specs)
if [ $# -gt 0 ]; then TARGETS=("$@"); else TARGETS=("${ALL[@]}"); fi

# FUZZ_JOBS fuzzers per target at once, on one corpus directory (each reloads what the
# others add, libFuzzer's -reload). Not libFuzzer's -fork: its restarts and merges gave
# half the executions per CPU second here.
JOBS=${FUZZ_JOBS:-1}
if ! [[ "$JOBS" =~ ^[0-9]+$ ]] || [ "$JOBS" -lt 1 ]; then
    echo "FUZZ_JOBS must be a whole number of processes >= 1, got '$JOBS'" >&2
    exit 2
fi

# The build flags of target $1 (see the top of this file).
build_flags() {
    # -a: debug assertions and overflow checks on, as in the test profile.
    local flags=(-s "$SANITIZER" -a)
    if [ "$1" = structured ]; then
        flags+=(--no-trace-compares --target-dir target/no-trace-compares)
    fi
    echo "${flags[@]}"
}
for t in "${TARGETS[@]}"; do
    # shellcheck disable=SC2046
    cargo +nightly fuzz build $(build_flags "$t") "$t"
done

failed=()
mkdir -p target/logs
for t in "${TARGETS[@]}"; do
    mkdir -p "target/corpus/$t" "corpus/$t" "artifacts/$t"
    rm -f "target/logs/$t".*.log
    echo "== $t: ${SECS}s, $JOBS process(es) (logs target/logs/$t.*.log)"
    pids=()
    for j in $(seq 1 "$JOBS"); do
        # shellcheck disable=SC2046
        cargo +nightly fuzz run $(build_flags "$t") "$t" "target/corpus/$t" "corpus/$t" -- \
            -max_total_time="$SECS" -timeout="$TIMEOUT" -report_slow_units=1 \
            -rss_limit_mb=2048 -print_final_stats=1 \
            > "target/logs/$t.$j.log" 2>&1 &
        pids+=($!)
    done
    found=0
    for j in "${!pids[@]}"; do
        log="target/logs/$t.$((j + 1)).log"
        if wait "${pids[$j]}"; then
            grep -E '^#[0-9]+.*(DONE|pulse)' "$log" | tail -1 || true
            grep -E '^Slowest unit' "$log" | tail -3 || true
        else
            echo "!! $t: a finding (see $log and fuzz/artifacts/$t/)" >&2
            grep -E 'panicked|ERROR|Test unit written' "$log" | head -5 >&2 || true
            found=1
        fi
    done
    cat "target/logs/$t".*.log | awk '/stat::number_of_executed_units/ { n += $2 }
        /stat::peak_rss_mb/ { if ($2 > rss) rss = $2 }
        END { printf "executions: %d, peak RSS %d MB\n", n, rss }'
    if [ "$found" -ne 0 ]; then failed+=("$t"); fi
done
if [ ${#failed[@]} -gt 0 ]; then
    echo "findings in: ${failed[*]}" >&2
    exit 1
fi
echo "no findings"
