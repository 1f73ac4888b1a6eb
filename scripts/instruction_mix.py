#!/usr/bin/env python3
"""What one evaluation executes, by function and by kind of instruction.

Runs `time_evaluate ARGS --repeats N --rounds 1` under callgrind for two values of N
(with --dump-instr=yes, so costs are per instruction address), subtracts the two runs
(start-up, set-up and the final report cancel) and maps each address to its mnemonic
with objdump. Prints per evaluation: instructions by object and by function, and the
floating-point work (arithmetic instructions, flops, divisions and square roots) beside
the data movement (register copies, shuffles, vector loads and stores).

    python3 scripts/instruction_mix.py [TIME_EVALUATE_ARGS...]
    python3 scripts/instruction_mix.py --sensitivity --into
    python3 scripts/instruction_mix.py --batch-mix      # per batch sample, one thread

Needs valgrind, objdump and a profiling build (release with debug info) of the example
(scripts/bench.sh mix builds it). Used for docs/performance.md, "Where the time of one evaluation goes".
"""

import collections
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
BINARY = os.path.join(TARGET, "profiling", "examples", "time_evaluate")

SCALAR_ARITH = {"addsd", "subsd", "mulsd", "divsd", "sqrtsd", "minsd", "maxsd"}
PACKED_ARITH = {"addpd", "subpd", "mulpd", "divpd", "sqrtpd", "minpd", "maxpd"}
DIV_SQRT = {"divsd", "sqrtsd", "divpd", "sqrtpd"}
FP_COMPARE_LOGIC = {
    "ucomisd", "comisd", "cmpsd", "cmppd", "cmpunordsd", "cmpordsd", "cmpltsd",
    "cmplesd", "cmpeqsd", "cmpneqsd", "andpd", "andnpd", "orpd", "xorpd", "andps",
    "andnps", "orps", "xorps",
}
VECTOR_MOVES = {
    "movapd", "movaps", "movsd", "movupd", "movups", "movq", "movdqa", "movdqu",
    "movhpd", "movlpd", "movhps", "movlps", "movddup", "movlhps", "movhlps",
    "unpcklpd", "unpckhpd", "unpcklps", "unpckhps", "shufpd", "shufps", "pshufd",
    "blendpd", "blendvpd", "punpcklqdq", "punpckhqdq", "cvtsi2sd", "cvttsd2si",
}


def base_mnemonic(m):
    """`vaddsd` → `addsd` (AVX encodings count as their SSE forms)."""
    if m.startswith("v") and m[1:] in SCALAR_ARITH | PACKED_ARITH | FP_COMPARE_LOGIC | VECTOR_MOVES:
        return m[1:]
    return m


def run_callgrind(size, batch, args, out):
    """`time_evaluate` under callgrind: `size` evaluations, or a batch of `size` samples."""
    work = ["--batch", str(size)] if batch else ["--repeats", str(size)]
    cmd = [
        "valgrind", "--tool=callgrind", "--dump-instr=yes", f"--callgrind-out-file={out}",
        BINARY, *work, "--rounds", "1", *args,
    ]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def costs_by_address(path):
    """{(object, address): Ir} from a callgrind file written with --dump-instr=yes."""
    costs = collections.Counter()
    names, obj, last, skip = {}, None, 0, False
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if not line:
                continue
            m = re.match(r"(c?ob)=\((\d+)\)(?: (.*))?$", line)
            if m:
                if m.group(3):
                    names[m.group(2)] = m.group(3)
                if m.group(1) == "ob":
                    obj = names[m.group(2)]
                continue
            if line.startswith("calls="):
                skip = True  # the next cost line is the call's inclusive cost
                continue
            head = line.split(" ", 1)[0]
            if head.startswith("0x"):
                addr = int(head, 16)
            elif head[:1] in "+-" and head[1:].isdigit():
                addr = last + int(head)
            elif head == "*":
                addr = last
            else:
                continue
            last = addr
            if skip:
                skip = False
                continue
            parts = line.split()
            if len(parts) >= 3:
                costs[(obj, addr)] += int(parts[2])
    return costs


def disassemble(binary):
    """{address: (function, mnemonic, operands)} of the binary's text."""
    out = subprocess.run(
        ["objdump", "-d", "--no-show-raw-insn", "--demangle", binary],
        check=True, capture_output=True, text=True,
    ).stdout
    table, function = {}, "?"
    for line in out.splitlines():
        m = re.match(r"([0-9a-f]+) <(.*)>:$", line)
        if m:
            function = re.sub(r"::h[0-9a-f]{16}$", "", m.group(2))
            continue
        m = re.match(r"\s+([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if m:
            table[int(m.group(1), 16)] = (function, m.group(2), m.group(3))
    return table


def main():
    args = sys.argv[1:]
    batch = "--batch-mix" in args
    if batch:
        # Per batch sample on one thread: `--batch N` replaces `--repeats N`.
        args = [a for a in args if a != "--batch-mix"]
        small, large = 10_000, 30_000
    else:
        small, large = 1_000, 3_000
    n = large - small
    # One thread: the batch's per-sample count, without rayon's scheduling in it.
    os.environ["RAYON_NUM_THREADS"] = "1"
    with tempfile.TemporaryDirectory() as tmp:
        files = []
        for repeats in (small, large):
            out = os.path.join(tmp, f"cg.{repeats}")
            run_callgrind(repeats, batch, args, out)
            files.append(costs_by_address(out))
    a, b = files
    diff = {k: b.get(k, 0) - a.get(k, 0) for k in set(a) | set(b)}
    table = disassemble(BINARY)

    per_object = collections.Counter()
    per_function = collections.Counter()
    per_mnemonic = collections.Counter()
    flops = 0
    binary_name = os.path.basename(BINARY)
    for (obj, addr), count in diff.items():
        if not count:
            continue
        per_object[os.path.basename(obj or "?")] += count
        if not obj or os.path.basename(obj) != binary_name:
            continue
        function, mnemonic, operands = table.get(addr, ("?", "?", ""))
        per_function[function] += count
        base = base_mnemonic(mnemonic)
        per_mnemonic[base] += count
        lanes = 4 if "%ymm" in operands else 2
        if base in SCALAR_ARITH:
            flops += count
        elif base in PACKED_ARITH:
            flops += lanes * count
        elif base.startswith("vfmadd") or base.startswith("vfmsub") or base.startswith("vfnm"):
            flops += 2 * count * (1 if base.endswith("sd") else lanes)

    what = "batch sample (one thread)" if batch else "evaluation"
    print(f"per {what}, {n} of them ({' '.join(args) or 'evaluate'}):")
    total = sum(per_object.values())
    print(f"  instructions: {total / n:.0f}")
    for obj, count in per_object.most_common():
        print(f"    {count / n:8.0f}  {obj}")
    print("  by function (in the binary):")
    for function, count in per_function.most_common(12):
        if count / n < 0.5:
            break
        print(f"    {count / n:8.0f}  {function[:110]}")
    inside = sum(per_mnemonic.values())

    def share(names):
        return sum(per_mnemonic[m] for m in names) / n

    groups = [
        ("floating-point arithmetic, scalar", SCALAR_ARITH),
        ("floating-point arithmetic, packed (2 lanes)", PACKED_ARITH),
        ("  of which divisions and square roots", DIV_SQRT),
        ("floating-point compares and sign/abs masks", FP_COMPARE_LOGIC),
        ("vector register copies, loads, stores, shuffles", VECTOR_MOVES),
    ]
    print("  by kind (in the binary):")
    for label, names in groups:
        print(f"    {share(names):8.0f}  {label}")
    counted = SCALAR_ARITH | PACKED_ARITH | FP_COMPARE_LOGIC | VECTOR_MOVES
    rest = (inside - sum(c for m, c in per_mnemonic.items() if m in counted)) / n
    print(f"    {rest:8.0f}  integer, address, compare and branch instructions")
    print(f"  flops (scalar + lanes of packed arithmetic): {flops / n:.0f}")
    print("  most executed mnemonics:")
    for m, count in per_mnemonic.most_common(12):
        print(f"    {count / n:8.0f}  {m}")


if __name__ == "__main__":
    main()
