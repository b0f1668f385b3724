#!/usr/bin/env python3
"""Interleaved whole-process timing (README, Performance, Rendering).

usage: python3 benches/interleave.py ROUNDS WARMUP "CMD A" "CMD B" ...

Runs each command once per round, in turn, so that a busy machine slows all of them alike;
the first WARMUP rounds are not counted. Prints min / median / max wall seconds and the
median user + sys CPU seconds of each command (stdout and stderr discarded).
"""
import os, subprocess, sys, time, statistics

rounds = int(sys.argv[1]); warm = int(sys.argv[2]); cmds = sys.argv[3:]
res = {c: [] for c in cmds}; cpu = {c: [] for c in cmds}
for r in range(warm + rounds):
    for c in cmds:
        t0 = time.perf_counter(); u0 = os.times()
        subprocess.run(c, shell=True, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        t1 = time.perf_counter(); u1 = os.times()
        if r >= warm:
            res[c].append(t1 - t0)
            cpu[c].append((u1.children_user - u0.children_user) + (u1.children_system - u0.children_system))
for c in cmds:
    v = res[c]
    print(f"min {min(v):.3f}  median {statistics.median(v):.3f}  max {max(v):.3f}  "
          f"cpu {statistics.median(cpu[c]):.3f}  n={len(v)}  {c}")
