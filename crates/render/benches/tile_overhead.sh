#!/usr/bin/env bash
# Tile overhead: N tiles of a scene rendered one after another, each in its
# own process as farm nodes would (scene load, shadow plan and Gouraud
# subdivision repeated in every tile), against one whole render; both modes,
# N = 1, 2, 4, 8, interleaved in one run; medians over REPEATS rounds.
# Every round also assembles the tiles and checks the PNG against the whole
# render's (cmp).
#
# Usage (from the repository root, after `cargo build --release -p scanlux`):
#   crates/render/benches/tile_overhead.sh [REPEATS] [SCENE]
# TILE_ARGS adds options to every render, e.g.
#   TILE_ARGS='--interreflection off' for the room's direct light alone.
# Prints: mode N wall_sum_s cpu_sum_s wall_ratio cpu_ratio (ratio = N tiles
# over one whole render; cpu = user + sys of all processes).
set -euo pipefail
REPEAT=${1:-3}
SCENE=${2:-assets/room/scene.toml}
BIN=${SCANLUX:-target/release/scanlux}
read -r -a ARGS <<< "${TILE_ARGS:-}"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
LOG=$OUT/log

# Runs a command, adds its wall and CPU seconds to the totals W and C.
timed() {
    /usr/bin/time -f "%e %U %S" -o "$OUT/t" "$@"
    read -r e u s < "$OUT/t"
    W=$(echo "$W + $e" | bc -l)
    C=$(echo "$C + $u + $s" | bc -l)
}

for r in $(seq "$REPEAT"); do
    for mode in gouraud exact; do
        W=0 C=0
        timed "$BIN" render "$SCENE" --shading "$mode" "${ARGS[@]}" -o "$OUT/whole.png"
        echo "$mode 0 $W $C" >> "$LOG"
        for n in 1 2 4 8; do
            W=0 C=0
            rm -f "$OUT"/*.tile
            for i in $(seq 0 $((n - 1))); do
                timed "$BIN" render "$SCENE" --shading "$mode" "${ARGS[@]}" --tile "$i/$n" -o "$OUT/t$i.tile"
            done
            echo "$mode $n $W $C" >> "$LOG"
            "$BIN" assemble "$OUT"/t*.tile -o "$OUT/asm.png"
            cmp "$OUT/whole.png" "$OUT/asm.png"
        done
    done
done

echo "# $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $REPEAT rounds, $SCENE"
echo "mode     N  wall_sum_s  cpu_sum_s  wall_ratio  cpu_ratio"
python3 - "$LOG" <<'PY'
import sys, statistics as st
rows = [l.split() for l in open(sys.argv[1])]
data = {}
for mode, n, w, c in rows:
    data.setdefault((mode, int(n)), ([], []))
    data[(mode, int(n))][0].append(float(w))
    data[(mode, int(n))][1].append(float(c))
for mode in ("gouraud", "exact"):
    w0, c0 = (st.median(v) for v in data[(mode, 0)])
    for n in (0, 1, 2, 4, 8):
        w, c = (st.median(v) for v in data[(mode, n)])
        label = "whole" if n == 0 else str(n)
        print(f"{mode:8} {label:>5}  {w:10.3f}  {c:9.3f}  {w / w0:10.2f}  {c / c0:9.2f}")
PY
