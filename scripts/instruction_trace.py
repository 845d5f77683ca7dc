#!/usr/bin/env python3
"""Exact instructions per tick of a Cortex-M firmware image, from QEMU's trace of every
executed instruction: the independent check of the SysTick figures the image prints.

The firmware reads SysTick twice a tick, at the start and at the end of the counted interval.
Under `-icount` every memory-mapped I/O read is executed twice by QEMU (once to find that it
touches I/O, once more with I/O allowed), so in a `-singlestep -d exec` trace, where each line
is one instruction, such a read shows as the same address on two consecutive lines. The reads
that happen exactly once a tick are the counter's; consecutive pairs of them (start, end) bound
the ticks of one replay, and the distance between them, duplicates removed, is the number of
instructions from the start read to the end read: what the SysTick difference measures.

    python3 scripts/instruction_trace.py --ticks 375 -- qemu-system-arm -cpu cortex-m4 ... -kernel ELF

prints one line per replay, in the order the image runs them:
    replay=<k> ticks=<n> instructions_per_step=<mean, 3 decimals>
"""

import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

# `Trace 0: 0x7f.. [00800408/00000400/00000110/ff020201] Reset`: the second field is the PC.
LINE = re.compile(rb"^Trace \d+: \S+ \[[0-9a-f]+/([0-9a-f]+)/")


def executed_pcs(log_path):
    """The PC of every executed instruction, in order, with QEMU's repeated I/O lines kept."""
    pcs = []
    with open(log_path, "rb") as log:
        for line in log:
            m = LINE.match(line)
            if m:
                pcs.append(int(m.group(1), 16))
    return pcs


def per_tick(pcs, ticks):
    """Mean instructions between the counter's two reads of each tick, per replay."""
    # An instruction shown on two consecutive lines is an I/O access executed twice.
    repeated = collections.Counter(a for a, b in zip(pcs, pcs[1:]) if a == b)
    counter_reads = {pc for pc, n in repeated.items() if n == ticks}
    deduped = [pcs[0]] if pcs else []
    for pc in pcs[1:]:
        if pc != deduped[-1]:
            deduped.append(pc)
    reads = [(i, pc) for i, pc in enumerate(deduped) if pc in counter_reads]
    if len(reads) % 2:
        raise SystemExit(f"instruction_trace: {len(reads)} counter reads, not start/end pairs")
    replays = []  # [start pc, end pc, ticks, instructions]
    for (i, start), (j, end) in zip(reads[::2], reads[1::2]):
        if not replays or replays[-1][:2] != [start, end]:
            replays.append([start, end, 0, 0])
        replays[-1][2] += 1
        replays[-1][3] += j - i
    for start, end, n, _ in replays:
        if n != ticks:
            raise SystemExit(
                f"instruction_trace: replay at {start:#x}..{end:#x} has {n} ticks, not {ticks}"
            )
    return [total / n for _, _, n, total in replays]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ticks", type=int, required=True, help="ticks per replay (the trace's)")
    ap.add_argument("qemu", nargs=argparse.REMAINDER, help="-- and the QEMU command line")
    args = ap.parse_args()
    cmd = args.qemu[1:] if args.qemu[:1] == ["--"] else args.qemu
    if not cmd:
        ap.error("no QEMU command after --")
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "exec.log")
        run = subprocess.run(
            cmd + ["-singlestep", "-d", "exec,nochain", "-D", log],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            timeout=600,
        )
        if run.returncode != 0:
            sys.stderr.write(run.stderr.decode(errors="replace"))
            raise SystemExit(f"instruction_trace: QEMU exited with {run.returncode}")
        means = per_tick(executed_pcs(log), args.ticks)
    if not means:
        raise SystemExit("instruction_trace: no counter reads found in the trace")
    for k, mean in enumerate(means):
        print(f"replay={k} ticks={args.ticks} instructions_per_step={mean:.3f}")


if __name__ == "__main__":
    main()
