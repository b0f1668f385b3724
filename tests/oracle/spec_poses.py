"""Conformance check of `flipbook poses` against an independent implementation of the specs.

Usage (numpy needed):
    python3 tests/oracle/spec_poses.py [--flipbook target/release/flipbook] [--samples DIR] [-v]

Runs every case (the glTF sample assets in all variants and options, hand-built glTF edge
cases, TOML scenes with scale keys), compares flipbook's numbers with the oracle's row by
row (quaternions up to sign) and prints a table: case, rows, max error, verdict.
Exit status 1 when any case mismatches.
"""

import argparse
import csv
import io
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import spec_gltf  # noqa: E402
import spec_toml  # noqa: E402
import cases  # noqa: E402

TOL = 2e-5  # relative to max(1, |value|): f32 printing plus f32 arithmetic


def run_flipbook(exe, scene, args):
    p = subprocess.run([exe, "poses", scene] + args, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"flipbook exit {p.returncode}: {p.stderr.strip()}")
    rd = list(csv.reader(io.StringIO(p.stdout)))
    return rd[0], rd[1:]


def json_check(exe, scene, args, header, got):
    """`--format json` carries the same rows and numbers as the CSV."""
    p = subprocess.run([exe, "poses", scene, "--format", "json"] + args,
                       capture_output=True, text=True)
    rows = json.loads(p.stdout)
    if len(rows) != len(got):
        raise RuntimeError(f"--format json: {len(rows)} rows, CSV {len(got)}")
    for r, g in zip(rows, got):
        vals = [r[h] for h in header]
        if str(vals[0]) != g[0] or vals[2] != g[2] or any(
                float(v) != float(x) for v, x in zip(vals[3:] + [vals[1]], g[3:] + [g[1]])):
            raise RuntimeError(f"--format json row {r} differs from CSV {g}")


def compare(header, got, want, matrix):
    """Max error over all numbers; the first mismatching row described."""
    if len(got) != len(want):
        return math.inf, f"{len(got)} rows, expected {len(want)}"
    worst, first = 0.0, None
    for g, (k, t, name, vals) in zip(got, want):
        if int(g[0]) != k or g[2] != name:
            return math.inf, f"row {g[:3]} expected frame {k} object {name}"
        if abs(float(g[1]) - t) > 1e-9:
            return math.inf, f"row {g[:3]} time {g[1]} expected {t}"
        gv = np.array([float(x) for x in g[3:]])
        if len(gv) == 7 and len(vals) == 10 and header[-1] == "qz":
            vals = vals[:7]  # a build without the scale columns
        if len(gv) != len(vals):
            return math.inf, f"row {g[:3]} has {len(gv)} numbers, expected {len(vals)}"
        skip = np.isnan(vals)  # not defined by the spec (a sheared world's rotation)
        vals = np.where(skip, gv, vals)
        err = np.abs(gv - vals) / np.maximum(1.0, np.abs(vals))
        if not matrix:
            alt = np.abs(gv[3:7] + vals[3:7]) / np.maximum(1.0, np.abs(vals[3:7]))
            if alt.max() < err[3:7].max():
                err[3:7] = alt
        e = float(err.max()) if np.all(np.isfinite(gv)) else math.inf
        if e > worst:
            worst = e
        if e > TOL and first is None:
            first = (f"frame {k} {name}: got {' '.join(g[3:])}\n"
                     f"      expected {' '.join(f'{v:.7g}' for v in vals)}")
    return worst, first


def main():
    ap = argparse.ArgumentParser()
    root = os.path.dirname(os.path.dirname(HERE))
    ap.add_argument("--flipbook", default=os.path.join(root, "target", "release", "flipbook"))
    ap.add_argument("--samples", default=os.path.join(root, "..", "shared", "gltf-samples"))
    ap.add_argument("-k", default="", help="only cases whose label contains this")
    ap.add_argument("-v", action="store_true")
    ap.add_argument("--f32-time", action="store_true",
                    help="sample glTF animations at the frame time rounded to f32 (the former rule)")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="flipbook-oracle-")
    bad = 0
    print(f"{'case':70} {'rows':>6} {'max err':>9}  verdict")
    for label, kind, scene, opts in cases.all_cases(a.samples, tmp):
        if a.k not in label:
            continue
        args = []
        for key in ("animation", "gltf_scene", "camera", "fps", "space"):
            if opts.get(key) is not None:
                args += ["--" + key.replace("_", "-"), str(opts[key])]
        if opts.get("matrix"):
            args.append("--matrix")
        try:
            header, got = run_flipbook(a.flipbook, scene, args)
            json_check(a.flipbook, scene, args, header, got)
            if kind == "gltf":
                want = spec_gltf.oracle_gltf(
                    scene, animation=opts.get("animation", "all"), scene=opts.get("gltf_scene"),
                    camera=opts.get("camera"), fps=float(opts.get("fps", 24)),
                    space=opts.get("space", "world"), matrix=opts.get("matrix", False),
                    time_f32=a.f32_time)
            else:
                want = spec_toml.oracle_toml(
                    scene, fps=opts.get("fps"), space=opts.get("space", "world"),
                    matrix=opts.get("matrix", False))
            err, why = compare(header, got, want, opts.get("matrix", False))
        except Exception as e:  # noqa: BLE001 - report and go on
            err, why, got = math.inf, f"{type(e).__name__}: {e}", []
        ok = err <= TOL
        bad += not ok
        print(f"{label:70} {len(got):6} {err:9.2e}  {'ok' if ok else 'MISMATCH'}")
        if not ok or a.v:
            if why:
                print("      " + str(why))
    print(f"{bad} mismatching case(s)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
