#!/bin/sh
# Deliverable benchmarks on W1 (scenes/bench-w1.toml: 24 frames, 1280×720), every pair timed
# interleaved in the same run (benches/interleave.py): encode to mp4 against ffmpeg reading
# the PNGs with the same codec settings, GIF against ImageMagick (and ffmpeg's palettegen),
# render --video against render-then-encode, and the cost of --fsync.
#
# usage: sh benches/deliver.sh [ROUNDS]     (from the repository root, after
#        cargo build --release; needs ffmpeg, and ImageMagick's convert for the GIF peer)
set -eu
R=${1:-5}
FB=${FB:-$(pwd)/target/release/flipbook}
W=${W:-/tmp/flipbook-deliver}
IM=$(command -v convert-im6.q16 || command -v convert)
rm -rf "$W"
mkdir -p "$W"
"$FB" render scenes/bench-w1.toml -o "$W/frames" -q
I="python3 benches/interleave.py"
echo "== encode W1 → mp4 (libx264 medium, crf 23, yuv420p, faststart)"
$I "$R" 1 \
  "flipbook=$FB encode $W/frames -o $W/a.mp4 --fps 24 -q" \
  "ffmpeg=ffmpeg -loglevel error -y -framerate 24 -i $W/frames/frame_%04d.png -c:v libx264 -preset medium -crf 23 -pix_fmt yuv420p -movflags +faststart $W/b.mp4"
echo "== encode W1 → GIF (looping)"
$I "$R" 1 \
  "flipbook=$FB encode $W/frames -o $W/a.gif --fps 24 --loop -q" \
  "flipbook_dith=$FB encode $W/frames -o $W/d.gif --fps 24 --loop --dither -q" \
  "imagemagick=$IM -delay 4 -loop 0 $W/frames/frame_*.png $W/b.gif" \
  "ffmpeg_pal=ffmpeg -loglevel error -y -framerate 24 -i $W/frames/frame_%04d.png -filter_complex 'split[a][b];[a]palettegen=stats_mode=single[p];[b][p]paletteuse=new=1' -loop 0 $W/c.gif"
echo "== render W1 with video: while rendering vs render, then encode"
$I "$R" 1 \
  "video_only=$FB render scenes/bench-w1.toml --video $W/v.mp4 -q" \
  "png_and_video=rm -rf $W/pv && $FB render scenes/bench-w1.toml -o $W/pv --video $W/pv.mp4 -q" \
  "then_encode=rm -rf $W/r && $FB render scenes/bench-w1.toml -o $W/r -q && $FB encode $W/r -o $W/r.mp4 --fps 24 -q"
echo "== render W1 PNGs: --fsync cost"
$I "$R" 1 \
  "plain=rm -rf $W/n && $FB render scenes/bench-w1.toml -o $W/n -q" \
  "fsync=rm -rf $W/s && $FB render scenes/bench-w1.toml -o $W/s -q --fsync"
ls -l "$W"/*.mp4 "$W"/*.gif
