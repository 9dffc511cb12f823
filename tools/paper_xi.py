#!/usr/bin/env python3
"""Edge counts of Alg. 3 as printed (no pruning, goal not absorbing) against the paper's |Xi|.

The paper's Table II lists |Xi| = 108, 220, 450, 714, 1064, 1512 for 4x4..9x9 with E_eps =
11, 13, 16, 18, 20, 21. This script enumerates Alg. 3 literally (a stack of states, one edge per
move with energy left >= 0) and finds the energies that reproduce those counts. See
docs/benchmarks.md. Usage: python3 tools/paper_xi.py
"""


def alg3_edges(n, energy, goal, absorbing):
    start = ((0, 0), energy)
    nodes, edges, stack = {start}, set(), [start]
    while stack:
        x, e = stack.pop()
        if absorbing and x == goal:
            continue
        for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            y = (x[0] + dr, x[1] + dc)
            if not (0 <= y[0] < n and 0 <= y[1] < n) or e - 1 < 0:
                continue
            v = (y, e - 1)
            if v not in nodes:
                nodes.add(v)
                stack.append(v)
            edges.add(((x, e), v))
    return len(edges)


PAPER = {4: (11, 108), 5: (13, 220), 6: (16, 450), 7: (18, 714), 8: (20, 1064), 9: (21, 1512)}

print("| grid | paper E_eps | paper Xi | Alg. 3 edges at E_eps | energies whose Alg. 3 count equals the paper's |")
print("|---|---|---|---|---|")
for n, (e_eps, xi) in PAPER.items():
    goal = (n - 1, n - 2)
    same = [e for e in range(0, e_eps + 1) if alg3_edges(n, e, goal, False) == xi]
    print(f"| {n}x{n} | {e_eps} | {xi} | {alg3_edges(n, e_eps, goal, False)} | {same} |")
