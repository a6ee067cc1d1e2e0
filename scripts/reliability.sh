#!/bin/bash
# The measurements of docs/reliability.md (issue 22): peak memory of large outputs and every
# --time-limit on large maps and table builds. Run from the repository root after
# `cargo build --release`; B names the binary, T a scratch directory (about 1.7 GB of output).
set -u
B=${B:-target/release/sbp}
T=${T:-/tmp/sbp-reliability}; mkdir -p $T
# Open grids with 100 random agents (distinct start and goal cells).
python3 - "$T" <<'PY'
import random, sys
t = sys.argv[1]
for n, seed in [(4000, 1), (1024, 2)]:
    name = f"open{n}"
    with open(f"{t}/{name}.map", "w") as f:
        f.write(f"type octile\nheight {n}\nwidth {n}\nmap\n")
        row = "." * n + "\n"
        for _ in range(n):
            f.write(row)
    r, used = random.Random(seed), set()
    with open(f"{t}/{name}.scen", "w") as f:
        f.write("version 1\n")
        for i in range(100):
            cells = []
            for _ in range(2):
                while (c := (r.randrange(n), r.randrange(n))) in used:
                    pass
                used.add(c)
                cells.append(c)
            (sx, sy), (gx, gy) = cells
            f.write(f"{i // 10}\t{name}.map\t{n}\t{n}\t{sx}\t{sy}\t{gx}\t{gy}\t{abs(sx - gx) + abs(sy - gy)}\n")
PY
m() { # label, command...
  local label=$1; shift
  local up; up=$(uptime | sed 's/.*load average: //')
  /usr/bin/time -f "%e %M %x" -o $T/time "$@" > $T/out 2> $T/err
  read wall kb code < <(tail -1 $T/time)
  printf '| %s | %s s | %d MB | %s | %s |\n' "$label" "$wall" $((kb/1024)) "${code}" "$up"
}
$B gen --size 200x200 --blanks 2 --seed 1 > $T/b200.txt
$B gen --size 20x20 --blanks 2 --seed 1 > $T/b20.txt
echo "## memory"
m "solve 200×200 --planner hybrid (text)" sh -c "$B solve $T/b200.txt --planner hybrid > /dev/null"
m "solve 200×200 --planner hybrid --format json" sh -c "$B solve $T/b200.txt --planner hybrid --format json > /dev/null"
m "solve 200×200 (default auto, text)" sh -c "$B solve $T/b200.txt > /dev/null"
m "solve 200×200 (default auto) --format json" sh -c "$B solve $T/b200.txt --format json > /dev/null"
m "solve 20×20 --planner hybrid --animate --cast" sh -c "$B solve $T/b20.txt --planner hybrid --animate --cast $T/c.cast > /dev/null"
m "solve 20×20 (default auto) --animate --cast" sh -c "$B solve $T/b20.txt --animate --cast $T/c.cast > /dev/null"
echo "## time limits"
M4=$T/open4000.map; S4=$T/open4000.scen; M1=$T/open1024.map; S1=$T/open1024.scen
for tl in 1 5; do
  m "solve 4000×4000 map, 10 agents, --time-limit $tl (refused: above 2^20 cells)" $B solve $M4 --scen $S4 --agents 10 --time-limit $tl
  m "solve 1024×1024 map, 100 agents, --time-limit $tl" sh -c "$B solve $M1 --scen $S1 --agents 100 --time-limit $tl > /dev/null"
  m "mapf 4000×4000 map, 10 agents, --time-limit $tl" $B mapf $M4 --scen $S4 --agents 10 --time-limit $tl
  m "mapf 4000×4000 map, 100 agents, --time-limit $tl" $B mapf $M4 --scen $S4 --agents 100 --time-limit $tl
  m "batch mapf 4000×4000 map, 10 agents, --guide distance, --time-limit $tl (one run)" $B batch mapf --map $M4 --scen $S4 --agents 10 --guide distance --time-limit $tl
  rm -rf $T/pdb; mkdir -p $T/pdb
  m "solve 15-puzzle --planner optimal --partition 7-8 --time-limit $tl (fresh --pdb-dir)" $B solve puzzles/15-1blank.txt --planner optimal --partition 7-8 --time-limit $tl --pdb-dir $T/pdb
  rm -rf $T/pdb; mkdir -p $T/pdb
  m "pdb build 15-puzzle --partition 7-8 --time-limit $tl (fresh --pdb-dir)" $B pdb build puzzles/15-1blank.txt --partition 7-8 --time-limit $tl --pdb-dir $T/pdb
  rm -rf $T/cache; mkdir -p $T/cache
  m "solve 24-puzzle (default auto) --time-limit $tl (fresh cache)" env XDG_CACHE_HOME=$T/cache $B solve puzzles/24-2blank.txt --time-limit $tl
done
