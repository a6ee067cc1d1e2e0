#!/usr/bin/env python3
"""Writes a MovingAI-format scenario for a map: N agents with distinct random starts and
distinct random goals, all in the map's largest 4-connected region, drawn by Python's seeded
`random.Random(seed)` (so the file is reproducible). The last column is the 4-connected
breadth-first distance (MovingAI's own files give the octile length there).

Usage: scripts/gen_scen.py MAP N SEED > OUT.scen
"""
import random
import sys
from collections import deque


def main():
    path, n, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    lines = open(path).read().split("\n")
    h = int(lines[1].split()[1])
    w = int(lines[2].split()[1])
    grid = lines[4:4 + h]
    ok = lambda x, y: 0 <= x < w and 0 <= y < h and grid[y][x] in ".GS"
    comp, best = {}, []
    for y in range(h):
        for x in range(w):
            if ok(x, y) and (x, y) not in comp:
                region, q = [(x, y)], deque([(x, y)])
                comp[(x, y)] = len(best)
                while q:
                    cx, cy = q.popleft()
                    for nx, ny in ((cx + 1, cy), (cx - 1, cy), (cx, cy + 1), (cx, cy - 1)):
                        if ok(nx, ny) and (nx, ny) not in comp:
                            comp[(nx, ny)] = 0
                            region.append((nx, ny))
                            q.append((nx, ny))
                if len(region) > len(best):
                    best = region
    rng = random.Random(seed)
    cells = sorted(best)
    starts = rng.sample(cells, n)
    goals = rng.sample(cells, n)
    name = path.rsplit("/", 1)[-1]
    out = ["version 1"]
    for i, (s, g) in enumerate(zip(starts, goals)):
        dist = {g: 0}
        q = deque([g])
        while q and s not in dist:
            cx, cy = q.popleft()
            for nx, ny in ((cx + 1, cy), (cx - 1, cy), (cx, cy + 1), (cx, cy - 1)):
                if ok(nx, ny) and (nx, ny) not in dist:
                    dist[(nx, ny)] = dist[(cx, cy)] + 1
                    q.append((nx, ny))
        out.append(f"{i // 10}\t{name}\t{w}\t{h}\t{s[0]}\t{s[1]}\t{g[0]}\t{g[1]}\t{dist[s]}")
    print("\n".join(out))


if __name__ == "__main__":
    main()
