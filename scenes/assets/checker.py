"""Writes checker.png, the texture of ../bench-w1-textured.toml, to stdout:
   python3 scenes/assets/checker.py > scenes/assets/checker.png
"""
import struct, sys, zlib
# 256 x 256 8-bit greyscale: 8 x 8 squares of 32 px, 255 where (x // 32 + y // 32) is even, 128 elsewhere.
n, sq = 256, 32
rows = b"".join(b"\0" + bytes(255 if (x // sq + y // sq) % 2 == 0 else 128 for x in range(n)) for y in range(n))
chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
sys.stdout.buffer.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", n, n, 8, 0, 0, 0, 0))
                        + chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))
