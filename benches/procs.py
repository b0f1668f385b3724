#!/usr/bin/env python3
"""Two threads in one process against two one-thread processes: W1's frame, paired by round.

usage: [FLIPBOOK=binary] python3 benches/procs.py ROUNDS [SCENE]

Each round times, back to back: the whole scene at one thread (T1) and its `--frames 0`
(Z1); the whole scene at two threads (T2) and its `--frames 0` (Z2); and two one-thread
processes side by side, `--shard 1/2 --contiguous` and `--shard 2/2 --contiguous` (TP, the
wall time until both are done). With N frames, one thread's frame is F = (T1 − Z1)/(N − 1)
and the startup S = Z1 − F, so a frame of the two processes, each rendering N/2 frames, is
FP = (TP − S)/(N/2). Printed: the median over the rounds of 2F/FP (the two processes' speed-up,
which shares nothing but the machine: its caches, memory and host) and of
(T1 − Z1)/(T2 − Z2) (the two threads', as `scaling.py` measures it). Two threads near the
two processes' figure leave nothing to the threading; what is under 2× is the machine. The
first round warms the caches and is not counted.
"""
import os, statistics as st, subprocess, sys, time

rounds = int(sys.argv[1])
if rounds < 1:
    sys.exit("procs.py: ROUNDS must be at least 1 (the first round, which warms the caches, is not counted)")
here = os.path.dirname(os.path.abspath(__file__))
scene = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "..", "scenes", "bench-w1.toml")
fb = os.environ.get("FLIPBOOK") or os.path.join(here, "..", "target", "release", "flipbook")
out = "/tmp/flipbook-procs"


def timed(*cmds):
    """Wall time of the commands run side by side, until all are done."""
    t0 = time.monotonic()
    ps = [subprocess.Popen(c, stdout=subprocess.DEVNULL) for c in cmds]
    if any(p.wait() != 0 for p in ps):
        sys.exit(f"procs.py: {fb} failed")
    return time.monotonic() - t0


def render(dest, *args):
    return [fb, "render", scene, "-q", "-o", dest, *args]


speedup_procs, speedup_threads = [], []
for r in range(rounds + 1):
    t1 = timed(render(out + "/a", "--threads", "1"))
    z1 = timed(render(out + "/a", "--threads", "1", "--frames", "0"))
    t2 = timed(render(out + "/a", "--threads", "2"))
    z2 = timed(render(out + "/a", "--threads", "2", "--frames", "0"))
    tp = timed(*(render(f"{out}/{i}", "--threads", "1", "--shard", f"{i}/2", "--contiguous")
                 for i in (1, 2)))
    if r == 0:
        n = len([f for f in os.listdir(out + "/a") if f.endswith(".png")])
        if n < 2:
            sys.exit("procs.py: the scene needs at least two frames")
        continue
    f = (t1 - z1) / (n - 1)
    fp = (tp - (z1 - f)) / (n / 2)
    speedup_procs.append(2 * f / fp)
    speedup_threads.append((t1 - z1) / (t2 - z2))

for name, v in (("two one-thread processes", speedup_procs), ("two threads", speedup_threads)):
    print(f"{name}: median {st.median(v):.2f}x over {len(v)} rounds (range {min(v):.2f}x-{max(v):.2f}x)")
