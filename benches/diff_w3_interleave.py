#!/usr/bin/env python3
"""Interleaved whole-process timer for `flipbook diff` against the W3 peers (README,
Performance): W warm-up rounds, then R rounds; each round runs every command once, in
order, so a load change on the machine hits all commands alike. Prints min / median / max
wall ms, median user+sys ms and peak RSS per command (like ../shared/peers/common/time_runs.py,
stdout/stderr discarded).

usage: diff_w3_interleave.py ROUNDS WARMUP 'name=command args' ...
"""
import os, shlex, statistics, subprocess, sys, time
rounds, warm = int(sys.argv[1]), int(sys.argv[2])
cmds = [(a.split('=', 1)[0], shlex.split(a.split('=', 1)[1])) for a in sys.argv[3:]]
def one(cmd):
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, st, ru = os.wait4(p.pid, 0)
    return time.monotonic() - t0, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024
res = {n: [] for n, _ in cmds}
for r in range(warm + rounds):
    for n, c in cmds:
        w = one(c)
        if r >= warm:
            res[n].append(w)
print(f"{'command':14}{'min ms':>9}{'median':>9}{'max':>9}{'cpu med':>9}{'MiB':>7}  (n={rounds}, warm-up {warm}, interleaved)")
for n, _ in cmds:
    ws = [x[0] * 1e3 for x in res[n]]; cs = [x[1] * 1e3 for x in res[n]]; ms = [x[2] for x in res[n]]
    print(f"{n:14}{min(ws):9.1f}{statistics.median(ws):9.1f}{max(ws):9.1f}{statistics.median(cs):9.1f}{statistics.median(ms):7.0f}")
