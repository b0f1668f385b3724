#!/usr/bin/env python3
"""Two threads against one: W1's steady-state frame at each thread count, interleaved.

usage: [FLIPBOOK=binary] python3 benches/scaling.py ROUNDS [SCENE]

Each round runs, in turn, `render SCENE --threads 1` on all frames and with `--frames 0`,
then the same with `--threads 2`, so that machine load hits both thread counts alike. The
steady-state frame at each count is (whole process, all N frames − whole process,
`--frames 0`) / (N − 1), as in steady.py; printed with the ratio one thread / two threads,
of the medians and of the minima over the rounds (after one warm-up round). CPU time (user +
system, of the children) is printed too: a ratio below 2 with equal CPU time is idle time,
with more CPU time at two threads it is work that two threads do twice or slower.
"""
import os, resource, statistics as st, subprocess, sys, time

rounds = int(sys.argv[1])
scene = sys.argv[2] if len(sys.argv) > 2 else os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "bench-w1.toml")
fb = os.environ.get("FLIPBOOK") or os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "target", "release", "flipbook")
out = "/tmp/flipbook-scaling"


def run(args):
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t = time.monotonic() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return t, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


res = {}
for r in range(rounds + 1):  # the first round warms the caches and is not counted
    for t in (1, 2):
        for zero in (False, True):
            base = [fb, "render", scene, "-o", out, "-q", "--threads", str(t)]
            x = run(base + (["--frames", "0"] if zero else []))
            if r:
                res.setdefault((t, zero), []).append(x)
n = len([f for f in os.listdir(out) if f.endswith(".png")])
steady = {}
for t in (1, 2):
    w_all = [x[0] for x in res[(t, False)]]
    w_zero = [x[0] for x in res[(t, True)]]
    cpu = [x[1] for x in res[(t, False)]]
    med = (st.median(w_all) - st.median(w_zero)) / (n - 1)
    low = (min(w_all) - min(w_zero)) / (n - 1)
    steady[t] = (med, low)
    print(f"threads {t}, {rounds} rounds, {n} frames: whole process median {st.median(w_all) * 1e3:.0f} ms "
          f"(min {min(w_all) * 1e3:.0f}), --frames 0 median {st.median(w_zero) * 1e3:.1f} ms, "
          f"CPU time median {st.median(cpu) * 1e3:.0f} ms; steady-state frame median {med * 1e3:.2f} ms "
          f"(from minima {low * 1e3:.2f} ms)")
print(f"1 thread / 2 threads: {steady[1][0] / steady[2][0]:.2f}x by medians, "
      f"{steady[1][1] / steady[2][1]:.2f}x by minima")
