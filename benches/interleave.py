#!/usr/bin/env python3
"""Interleaved whole-process timing for the README's peer comparisons (W1, W3).

usage: python3 benches/interleave.py ROUNDS WARMUP [NAME=]COMMAND ...

Each round runs every command once, in turn (through `sh -c`, so `cd … &&` works), so a
load change on the machine hits all commands alike; the first WARMUP rounds are not
counted. Like the peers' own timing script it discards stdout and stderr and reports
per command min / median / max wall ms, median user + sys CPU ms and median peak RSS
(os.wait4). NAME= is optional: a leading word without spaces, then '='.
"""
import os, re, statistics, subprocess, sys, time

rounds, warm = int(sys.argv[1]), int(sys.argv[2])
cmds = []
for a in sys.argv[3:]:
    m = re.match(r"^([A-Za-z0-9_.-]+)=(.*)$", a, re.S)
    cmds.append((m.group(1), m.group(2)) if m else (a.split()[0], a))


def one(cmd):
    t0 = time.monotonic()
    p = subprocess.Popen(["sh", "-c", cmd], stdin=subprocess.DEVNULL,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, ru = os.wait4(p.pid, 0)
    if os.waitstatus_to_exitcode(status) not in (0, 1, 22):  # diff tools exit 1/22 on a difference
        sys.exit(f"command failed: {cmd}")
    return time.monotonic() - t0, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024


res = {i: [] for i in range(len(cmds))}
for r in range(warm + rounds):
    for i, (_, c) in enumerate(cmds):
        m = one(c)
        if r >= warm:
            res[i].append(m)
print(f"{'command':14}{'min ms':>9}{'median':>9}{'max':>9}{'cpu med':>9}{'MiB':>7}"
      f"  (n={rounds}, warm-up {warm}, interleaved)")
for i, (n, _) in enumerate(cmds):
    ws = [x[0] * 1e3 for x in res[i]]
    cs = [x[1] * 1e3 for x in res[i]]
    ms = [x[2] for x in res[i]]
    print(f"{n:14}{min(ws):9.1f}{statistics.median(ws):9.1f}{max(ws):9.1f}"
          f"{statistics.median(cs):9.1f}{statistics.median(ms):7.0f}")
