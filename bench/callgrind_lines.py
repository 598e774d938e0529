"""Instructions of one function of a callgrind profile, by the source line they come from in this
repository: each executed address is mapped through its inline chain (addr2line -i) to the first
frame in a file of the repository, so the arithmetic of an inlined generated function counts
against its generated line, not against avxintrin.h. callgrind_annotate cannot do that: it books
an inlined intrinsic on the system header.

Needs a build with debug lines and the same code (Release flags plus -g), and a profile taken with
--dump-instr=yes, for example:

    cmake -S . -B build-g -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -g -DNDEBUG" \
          -DBACKSUB_BUILD_PYTHON=OFF -DBACKSUB_BUILD_TESTS=OFF -DBACKSUB_BUILD_APPS=OFF
    cmake --build build-g --target backsub_bench -j2
    valgrind --tool=callgrind --dump-instr=yes --callgrind-out-file=cg.out \\
        --toggle-collect='backsub::batchRollout*' build-g/bench/backsub_bench \\
        --benchmark_filter='ClosedLoop/Batch/avx2/threads:1/metrics:2/' --benchmark_min_time=0.01
    /usr/bin/python3 bench/callgrind_lines.py cg.out 'detail::totalEnergy<' build-g/bench/backsub_bench

Prints the function's own instructions (callees excluded) and the 40 largest lines.
"""

import collections
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) + os.sep
NAME = re.compile(r"^c?fn=\((\d+)\)(?: (.*))?$")
COST = re.compile(r"^(0x[0-9a-f]+|\+[0-9a-f]+|-[0-9a-f]+|\*)\s+\S+\s+(\d+)")


def own_costs(profile, pattern):
    """address -> instructions executed there by functions whose name contains `pattern`."""
    counts, names, current, address, inclusive = collections.Counter(), {}, "", 0, False
    with open(profile) as f:
        for line in f:
            m = NAME.match(line)
            if m:  # names are compressed: spelled at their first use, by fn= or cfn=
                if m.group(2):
                    names[m.group(1)] = m.group(2)
                if line.startswith("fn="):
                    current = names.get(m.group(1), "")
                continue
            if line.startswith("calls="):
                inclusive = True  # the next cost line is the call's inclusive cost
                continue
            m = COST.match(line)
            if not m:
                continue
            a = m.group(1)
            if a.startswith("0x"):
                address = int(a, 16)
            elif a[0] in "+-":
                address += int(a, 16)
            if inclusive:
                inclusive = False
            elif pattern in current:
                counts[address] += int(m.group(2))
    return counts


def repository_lines(binary, addresses):
    """address -> 'path:line function' of the first inline frame in this repository."""
    out = subprocess.run(["addr2line", "-a", "-i", "-f", "-C", "-e", binary] + [hex(a) for a in addresses],
                         capture_output=True, text=True, check=True).stdout.splitlines()
    where, address, i = {}, None, 0
    while i < len(out):
        if out[i].startswith("0x"):
            address = int(out[i], 16)
            i += 1
            continue
        function, location = out[i], out[i + 1] if i + 1 < len(out) else ""
        if address not in where and location.startswith(ROOT):
            where[address] = f"{location[len(ROOT):].split(' ')[0]} {function[:70]}"
        i += 2
    return where


def main(profile, pattern, binary):
    counts = own_costs(profile, pattern)
    where = repository_lines(binary, sorted(counts))
    by_line = collections.Counter()
    for address, n in counts.items():
        by_line[where.get(address, "(outside the repository)")] += n
    print(f"{sum(counts.values()):,} instructions in functions matching {pattern!r}")
    for line, n in by_line.most_common(40):
        print(f"{n:>14,}  {line}")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
