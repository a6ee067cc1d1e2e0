#!/usr/bin/env bash
# The browser player's screenshots in docs/ and its open times (docs/guide.md, "Browser player").
#
#   scripts/view_screenshots.sh [SBP] [OUT_DIR]
#
# Writes the pages with `sbp` (default target/release/sbp; build it first), takes the
# screenshots with headless Chromium (`$CHROMIUM`, default /usr/bin/chromium) into docs/, and
# prints each page's size and its open time: the page's own `ready_ms` (navigation start to the
# first frame drawn, read from its title with --dump-dom, without a virtual-time budget), the
# median of 5 openings, and the wall time of the whole Chromium run (startup and the DOM dump
# included) beside an empty page's; then the script time of one frame on the large pages. The
# pages stay in OUT_DIR (default a temporary directory).
set -euo pipefail
cd "$(dirname "$0")/.."
sbp=$(readlink -f "${1:-target/release/sbp}")
out=${2:-$(mktemp -d)}
chromium=${CHROMIUM:-/usr/bin/chromium}
mkdir -p "$out"

chrome() { # chrome PAGE HASH ARGS...: one headless run with a fresh profile
    local page=$1 hash=$2 prof
    shift 2
    prof=$(mktemp -d)
    "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --hide-scrollbars --force-device-scale-factor=1 --user-data-dir="$prof" \
        "$@" "file://$(readlink -f "$page")#$hash" 2> /dev/null
    rm -rf "$prof"
}
shot() { # shot PAGE HASH OUT.png W H
    chrome "$1" "$2" --virtual-time-budget=5000 --window-size="$4,$5" --screenshot="$3" > /dev/null
    echo "$3: $(stat -c %s "$3") bytes"
}
median() { sort -n | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
open_time() { # open_time PAGE: median ready_ms and wall seconds of 5 openings
    local ready=() wall=() t0 t1 title
    for _ in 1 2 3 4 5; do
        t0=$(date +%s.%N)
        title=$(chrome "$1" "" --dump-dom | grep -o '<title>[^<]*</title>' || true)
        t1=$(date +%s.%N)
        ready+=("$(grep -o 'ready_ms=[0-9]*' <<< "$title" | cut -d= -f2 || echo -)")
        wall+=("$(echo "$t1 - $t0" | bc)")
    done
    printf '%s: %s bytes, ready_ms %s, wall %s s\n' "$(basename "$1")" "$(stat -c %s "$1")" \
        "$(printf '%s\n' "${ready[@]}" | median)" "$(printf '%s\n' "${wall[@]}" | median)"
}
frame_time() { # frame_time PAGE: median over 3 openings of the script time of one frame
    # (seek one step and draw, over the first 300 steps; rasterizing the canvas not included),
    # measured by a copy of the page with a benchmark script after the player's.
    local copy="${1%.html}-bench.html" t=()
    grep -v -e '^</body>$' -e '^</html>$' "$1" > "$copy"
    cat >> "$copy" << 'JS'
<script>
(function () { const n = Math.min(300, sbp.state().steps), t0 = performance.now();
  for (let k = 1; k <= n; k++) sbp.seek(k);
  document.title = "bench ms_per_frame=" + ((performance.now() - t0) / n).toFixed(2); })();
</script>
</body>
</html>
JS
    for _ in 1 2 3; do
        t+=("$(chrome "$copy" "" --dump-dom | grep -o 'ms_per_frame=[0-9.]*' | cut -d= -f2)")
    done
    printf '%s: %s ms a frame\n' "$(basename "$1")" "$(printf '%s\n' "${t[@]}" | median)"
}

echo "commit $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src || echo ' (modified)'); $(uptime)"
"$sbp" solve puzzles/15-2blank.txt --view "$out/15-2blank.html" | tail -1
"$sbp" solve puzzles/walls-5x5.txt --view "$out/walls-5x5.html" | tail -1
"$sbp" mapf data/maps/random-32-32-10.map --scen data/maps/scen/random-32-32-10-random-1.scen \
    --agents 400 --view "$out/random-400.html" | grep -E '^(status|best|agents)'
"$sbp" mapf data/maps/large/den520d.map --scen data/maps/large/scen/den520d-seeded-1.scen \
    --agents 4000 --view "$out/den520d-4000.html" | grep -E '^(status|best|agents)'
"$sbp" gen --size 100x100 --blanks 2 --seed 1 --out "$out/100x100.txt"
"$sbp" solve "$out/100x100.txt" --planner hybrid --view "$out/100x100.html" | tail -1

shot "$out/15-2blank.html" "step=20&follow=4" docs/view-15-2blank.png 800 560
shot "$out/walls-5x5.html" "step=300&layer=usage" docs/view-walls-5x5.png 800 560
shot "$out/random-400.html" "step=25&follow=3" docs/view-mapf-400-random-32-32-10.png 680 644
shot "$out/den520d-4000.html" "step=200" docs/view-mapf-4000-den520d.png 800 800

echo '<!doctype html><title>empty</title>' > "$out/empty.html"
for page in empty 15-2blank random-400 den520d-4000 100x100; do
    open_time "$out/$page.html"
done
for page in random-400 den520d-4000 100x100; do
    frame_time "$out/$page.html"
done
uptime
