#!/usr/bin/env python3
"""W1 per frame at steady state, flipbook against the llvmpipe peer, interleaved.

usage: [FLIPBOOK=binary] python3 benches/steady.py ROUNDS THREADS SCENE PEER_DIR [OUT]

Each round runs, in turn: flipbook on all frames of SCENE, flipbook with `--frames 0`
(start-up, one frame, exit), and the llvmpipe peer (`peer_w1_moderngl.py`, run with the
venv's python from PEER_DIR, `LP_NUM_THREADS=THREADS`), which prints its own
`render_readback_per_frame_median_s`. flipbook's steady-state frame is
(whole process, all N frames − whole process, `--frames 0`) / (N − 1). Prints min and
median over the rounds of each figure and the ratio of the medians.
"""
import json, os, statistics, subprocess, sys, time

rounds, threads, scene, peer = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4]
out = sys.argv[5] if len(sys.argv) > 5 else "/tmp/flipbook-steady"
fb = os.environ.get("FLIPBOOK") or os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "target", "release", "flipbook")


def wall(cmd, env=None):
    t0 = time.monotonic()
    p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, check=True)
    return time.monotonic() - t0, p.stdout


frames = None
all_, zero, lp = [], [], []
for r in range(rounds + 1):  # the first round warms the caches and is not counted
    base = [fb, "render", scene, "-o", out, "-q", "--threads", str(threads)]
    t_all, _ = wall(base)
    t_zero, _ = wall(base + ["--frames", "0"])
    env = dict(os.environ, LP_NUM_THREADS=str(threads))
    _, text = wall([os.path.join(peer, "venv", "bin", "python"),
                    os.path.join(peer, "peer_w1_moderngl.py"), out + "-lp", "--no-png"], env)
    stats = json.loads(text.decode().strip().splitlines()[-1])
    if frames is None:
        frames = len([f for f in os.listdir(out) if f.endswith(".png")])
    if r:
        all_.append(t_all)
        zero.append(t_zero)
        lp.append(stats["render_readback_per_frame_median_s"])
steady = [(a - z) / (frames - 1) for a, z in zip(all_, zero)]
fmt = lambda xs: f"min {min(xs) * 1e3:8.2f} ms   median {statistics.median(xs) * 1e3:8.2f} ms"
print(f"threads {threads}, {rounds} rounds, {frames} frames, scene {scene}")
print(f"flipbook whole process ({frames} frames)  {fmt(all_)}")
print(f"flipbook --frames 0                 {fmt(zero)}")
print(f"flipbook per frame, steady state    {fmt(steady)}")
print(f"llvmpipe render+readback per frame  {fmt(lp)}")
print(f"ratio of medians: {statistics.median(lp) / statistics.median(steady):.2f}x "
      f"(of minima {min(lp) / min(steady):.2f}x)")
