#!/usr/bin/env python3
"""Two threads against one: W1's steady-state frame at each thread count, paired by round.

usage: [FLIPBOOK=binary] python3 benches/scaling.py ROUNDS [SCENE] [--procs]

The steady-state frame at a thread count is (whole process, all N frames − whole process,
`--frames 0`) / (N − 1), as in steady.py. Each round measures it at one thread and at two
threads, back to back, in the order 1, 2, 2, 1 (even rounds) or 2, 1, 1, 2 (odd rounds), and
averages the two measurements of each count, so that a host whose speed drifts within a round
hits both counts alike; the round's ratio is one thread's frame over two threads'. Printed:
the median of the rounds' ratios with its quartiles (the figure to report: each ratio is taken
within one second of host time), the ratio of the two counts' median frames over all rounds
(the older, unpaired figure), and the CPU time (user + system, of the children) of the
all-frames runs: a ratio below 2 with equal CPU time is idle time, with more CPU time at two
threads it is work that two threads do twice or slower (shared cache, memory or host). The
first round warms the caches and is not counted.

With --procs, each round also times two one-thread processes side by side (`--shard 1/2
--contiguous` and `--shard 2/2 --contiguous`, the wall time until both are done, TP): with
the round's one-thread frame F and startup S (`--frames 0` − F), a frame of the two
processes, each rendering N/2 frames, is FP = (TP − S)/(N/2), and the round's ratio 2F/FP is
the speed-up of two processes that share nothing but the machine (its caches, memory and
host). Two threads near it leave nothing to the threading: what is under 2× is the machine.
"""
import os, resource, statistics as st, subprocess, sys, time

args = [a for a in sys.argv[1:] if a != "--procs"]
procs = len(args) < len(sys.argv) - 1
rounds = int(args[0])
if rounds < 1:
    sys.exit("scaling.py: ROUNDS must be at least 1 (the first round, which warms the caches, is not counted)")
scene = args[1] if len(args) > 1 else os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "bench-w1.toml")
fb = os.environ.get("FLIPBOOK") or os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "target", "release", "flipbook")
out = "/tmp/flipbook-scaling"


def run(*cmds):
    """Wall time of the commands run side by side until all are done, and their CPU time."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    ps = [subprocess.Popen(c, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for c in cmds]
    if any(p.wait() != 0 for p in ps):
        sys.exit(f"scaling.py: {fb} failed")
    t = time.monotonic() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return t, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def measure(t):
    """One steady-state measurement at `t` threads: (all-frames wall, --frames 0 wall, CPU)."""
    base = [fb, "render", scene, "-o", out, "-q", "--threads", str(t)]
    whole, cpu = run(base)
    zero, _ = run(base + ["--frames", "0"])
    return whole, zero, cpu


def two_processes():
    """Wall time of two one-thread processes, each rendering one half of the frames."""
    return run(*([fb, "render", scene, "-o", f"{out}-{i}", "-q", "--threads", "1",
                  "--shard", f"{i}/2", "--contiguous"] for i in (1, 2)))[0]


samples = {1: [], 2: []}  # (whole, zero, cpu) per measurement
ratios, proc_ratios = [], []
for r in range(rounds + 1):
    order = (1, 2, 2, 1) if r % 2 == 0 else (2, 1, 1, 2)
    got = {1: [], 2: []}
    for t in order:
        got[t].append(measure(t))
    tp = two_processes() if procs else None
    if r == 0:
        n = len([f for f in os.listdir(out) if f.endswith(".png")])
        continue
    frame = {}
    for t in (1, 2):
        samples[t] += got[t]
        frame[t] = st.mean((w - z) / (n - 1) for w, z, _ in got[t])
    ratios.append(frame[1] / frame[2])
    if procs:
        startup = st.mean(z for _, z, _ in got[1]) - frame[1]
        proc_ratios.append(2 * frame[1] / ((tp - startup) / (n / 2)))

med = {}
for t in (1, 2):
    whole = [s[0] for s in samples[t]]
    zero = [s[1] for s in samples[t]]
    cpu = [s[2] for s in samples[t]]
    med[t] = (st.median(whole) - st.median(zero)) / (n - 1)
    print(f"threads {t}, {len(whole)} runs, {n} frames: whole process median "
          f"{st.median(whole) * 1e3:.0f} ms (min {min(whole) * 1e3:.0f}), --frames 0 median "
          f"{st.median(zero) * 1e3:.1f} ms, CPU time median {st.median(cpu) * 1e3:.0f} ms; "
          f"steady-state frame median {med[t] * 1e3:.2f} ms")
q = st.quantiles(ratios, n=4) if len(ratios) > 1 else [ratios[0]] * 3
print(f"1 thread / 2 threads, paired by round: median {st.median(ratios):.2f}x over "
      f"{len(ratios)} rounds (quartiles {q[0]:.2f}x-{q[2]:.2f}x); by the medians of all "
      f"rounds {med[1] / med[2]:.2f}x; CPU time 2 threads / 1 thread "
      f"{st.median(s[2] for s in samples[2]) / st.median(s[2] for s in samples[1]):.3f}")
if procs:
    q = st.quantiles(proc_ratios, n=4) if len(proc_ratios) > 1 else [proc_ratios[0]] * 3
    print(f"two one-thread processes / one, paired by round: median {st.median(proc_ratios):.2f}x "
          f"(quartiles {q[0]:.2f}x-{q[2]:.2f}x)")
