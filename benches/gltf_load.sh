#!/bin/sh
# Whole-process load figures for the .glb of benches/gltf_load.rs (benches/README.md,
# "glTF load time"): wall time and peak RSS of `check` (frame 0 against its golden) and
# `render --frames 0`, each run ROUNDS times in turn, medians printed.
#
#   cargo build --release && GLTF_BENCH_GLB=/tmp/glb/load.glb cargo bench --bench gltf_load
#   sh benches/gltf_load.sh target/release/flipbook /tmp/glb/load.glb 7
set -eu
F=$1 GLB=$2 ROUNDS=${3:-7}
DIR=$(mktemp -d)
# The golden of frame 0 (the blessing run exits 1 by design).
"$F" check "$GLB" --golden "$DIR/g" --frames 0 --update -q >/dev/null || true
i=0
while [ "$i" -lt "$ROUNDS" ]; do
    /usr/bin/time -v "$F" check "$GLB" --golden "$DIR/g" --frames 0 -q >/dev/null 2>>"$DIR/check.txt"
    /usr/bin/time -v "$F" render "$GLB" --frames 0 -o "$DIR/out" -q 2>>"$DIR/render.txt"
    i=$((i + 1))
done
for c in check render; do
    python3 - "$DIR/$c.txt" "$c" <<'PY'
import re, statistics, sys
text = open(sys.argv[1]).read()
def secs(s):
    parts = [float(p) for p in s.split(":")]
    return sum(p * 60 ** i for i, p in enumerate(reversed(parts)))
wall = [secs(m) for m in re.findall(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", text)]
rss = [int(m) / 1024 for m in re.findall(r"Maximum resident set size \(kbytes\): (\d+)", text)]
cpu = [float(u) + float(s) for u, s in zip(re.findall(r"User time \(seconds\): (\S+)", text),
                                            re.findall(r"System time \(seconds\): (\S+)", text))]
print(f"{sys.argv[2]}: {len(wall)} runs, wall median {statistics.median(wall)*1000:.0f} ms "
      f"(min {min(wall)*1000:.0f}), CPU median {statistics.median(cpu)*1000:.0f} ms, "
      f"peak RSS median {statistics.median(rss):.0f} MiB")
PY
done
rm -rf "$DIR"
