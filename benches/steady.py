#!/usr/bin/env python3
"""W1 per frame at steady state, flipbook against the llvmpipe peer, interleaved.

usage: [FLIPBOOK=binary] python3 benches/steady.py ROUNDS THREADS SCENE[,SCENE…] PEER_DIR [OUT]

Each round runs, in turn, for each SCENE (comma-separated; all in the same rounds, so that
they see the same machine load): flipbook on all frames of the scene, and flipbook with
`--frames 0` (start-up, one frame, exit); then the llvmpipe peer (`peer_w1_moderngl.py`, run
with the venv's python from PEER_DIR, `LP_NUM_THREADS=THREADS`), which prints its own
`render_readback_per_frame_median_s` (PEER_DIR `-`: no peer). flipbook's steady-state frame is
(whole process, all N frames − whole process, `--frames 0`) / (N − 1). Prints min and median
over the rounds of each figure, the ratio of the medians to llvmpipe's, and, with several
scenes, each scene's steady-state frame against the first's.

The peer renders W1 untextured: against a scene that is not W1 (bench-w1-textured.toml) its
figure is a yardstick, not the same work.
"""
import json, os, statistics, subprocess, sys, time

rounds, threads = int(sys.argv[1]), int(sys.argv[2])
scenes, peer = sys.argv[3].split(","), sys.argv[4]
out = sys.argv[5] if len(sys.argv) > 5 else "/tmp/flipbook-steady"
fb = os.environ.get("FLIPBOOK") or os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "target", "release", "flipbook")


def wall(cmd, env=None):
    t0 = time.monotonic()
    p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, check=True)
    return time.monotonic() - t0, p.stdout


frames = {}
all_ = {s: [] for s in scenes}
zero = {s: [] for s in scenes}
lp = []
for r in range(rounds + 1):  # the first round warms the caches and is not counted
    for i, scene in enumerate(scenes):
        dest = f"{out}-{i}"
        base = [fb, "render", scene, "-o", dest, "-q", "--threads", str(threads)]
        t_all, _ = wall(base)
        t_zero, _ = wall(base + ["--frames", "0"])
        if scene not in frames:
            frames[scene] = len([f for f in os.listdir(dest) if f.endswith(".png")])
        if r:
            all_[scene].append(t_all)
            zero[scene].append(t_zero)
    if peer != "-":
        env = dict(os.environ, LP_NUM_THREADS=str(threads))
        _, text = wall([os.path.join(peer, "venv", "bin", "python"),
                        os.path.join(peer, "peer_w1_moderngl.py"), out + "-lp", "--no-png"], env)
        stats = json.loads(text.decode().strip().splitlines()[-1])
        if r:
            lp.append(stats["render_readback_per_frame_median_s"])
fmt = lambda xs: f"min {min(xs) * 1e3:8.2f} ms   median {statistics.median(xs) * 1e3:8.2f} ms"
steady = {}
for scene in scenes:
    n = frames[scene]
    steady[scene] = [(a - z) / (n - 1) for a, z in zip(all_[scene], zero[scene])]
    print(f"threads {threads}, {rounds} rounds, {n} frames, scene {scene}")
    print(f"  flipbook whole process ({n} frames)  {fmt(all_[scene])}")
    print(f"  flipbook --frames 0                 {fmt(zero[scene])}")
    print(f"  flipbook per frame, steady state    {fmt(steady[scene])}")
    if lp:
        print(f"  ratio of medians to llvmpipe: "
              f"{statistics.median(lp) / statistics.median(steady[scene]):.2f}x "
              f"(of minima {min(lp) / min(steady[scene]):.2f}x)")
if lp:
    print(f"llvmpipe render+readback per frame (W1)  {fmt(lp)}")
first = scenes[0]
for scene in scenes[1:]:
    print(f"{scene} / {first}, steady-state frame: "
          f"{statistics.median(steady[scene]) / statistics.median(steady[first]):.2f}x by medians "
          f"({min(steady[scene]) / min(steady[first]):.2f}x by minima)")
