#!/usr/bin/env python3
"""Writes the scene used for the `flipbook poses` scale check in the README:
1000 objects (every tenth a root, the others its children), 10 keys each with translation
and rotation, catmull-rom, at fps 100 over FRAMES frames.

    python3 benches/big_scene.py 1000 > /tmp/big.toml
    /usr/bin/time -v target/release/flipbook poses /tmp/big.toml > /dev/null
"""
import math
import sys

frames = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
end = (frames - 1) / 100
print(f"[render]\nfps = 100\nstart = 0\nend = {end}\n")
for i in range(1000):
    print(f'[[object]]\nname = "o{i}"')
    if i % 10:
        print(f'parent = "o{i - i % 10}"')
    print("keys = [")
    for k in range(10):
        t = k * end / 9
        print(
            f"  {{ t = {t}, translation = [{math.sin(i + k):.3f}, {math.cos(i * k):.3f}, {k * 0.1:.2f}],"
            f" rotation = {{ axis = [{1 + i % 3}, {k % 2}, 1], degrees = {(i * 7 + k * 40) % 360} }} }},"
        )
    print("]")
