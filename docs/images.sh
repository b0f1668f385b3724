#!/usr/bin/env bash
# Makes the pictures of README.md and GUIDE.md with flipbook itself:
#   bash docs/images.sh [FLIPBOOK]      (default: target/release/flipbook)
# Run from the repository root; it rewrites docs/*.{gif,png} below and nothing else.
set -euo pipefail
cd "$(dirname "$0")/.."
fb=${1:-target/release/flipbook}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The README's top picture: the robot arm, 3 s at 12 fps, as a looping GIF.
"$fb" render scenes/robot-arm.toml --size 320x180 --fps 12 --video docs/robot-arm.gif --loop -q

# A glTF frame: the skinned, morphed tube at frame 12.
"$fb" render scenes/assets/bending-tube.gltf -o "$tmp/tube" --frames 12 --size 480x270 -q
cp "$tmp/tube/frame_0012.png" docs/gltf-frame.png

# A channel plot: the bouncing ball's height, keys and Bezier controls.
"$fb" plot --scene scenes/timing.toml --channel ball.translation.y --width 480 --height 270 \
  -o docs/channel-plot.png

# The guide's plot of the cyclic loop.
"$fb" plot --scene scenes/loop.toml --channel runner.translation.x -o docs/guide-loop-x.png

# The HTML report's slider view (docs/report-slider.png) is a headless-Chromium screenshot
# of the report `flipbook check` writes for scenes/robot-arm.toml with the bone recoloured:
sed 's/#e07a5f/#40c040/' scenes/robot-arm.toml > "$tmp/arm-green.toml"
"$fb" check "$tmp/arm-green.toml" --golden golden/scenes/robot-arm --size 160x90 -q \
  --out "$tmp/check" --report "$tmp/report.html" || true
if command -v chromium >/dev/null; then
  chromium --headless --no-sandbox --disable-gpu --no-first-run --window-size=900,560 \
    --virtual-time-budget=3000 --user-data-dir="$tmp/profile" \
    --screenshot="$tmp/shot.png" "file://$tmp/report.html#view=slider&pos=50" 2>/dev/null
  cp "$tmp/shot.png" docs/report-slider.png
else
  echo "chromium not installed: docs/report-slider.png kept as it is" >&2
fi
ls -l docs/*.gif docs/*.png
