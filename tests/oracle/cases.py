"""The cases the oracle runs: sample assets, hand-built glTF edge cases, TOML scenes."""

import glob
import os

import edge_gltf
import edge_toml

SPACES = [dict(space="world"), dict(space="local"), dict(space="world", matrix=True),
          dict(space="local", matrix=True)]

EXTRA = {
    "Cameras": [dict(camera="0"), dict(camera="1"), dict(camera="1", matrix=True)],
    "MultipleScenes": [dict(gltf_scene="0"), dict(gltf_scene="1"),
                       dict(gltf_scene="0", space="local")],
    "InterpolationTest": [dict(animation="0"), dict(animation="Linear Rotation"),
                          dict(animation="4"), dict(animation="Step Scale,CubicSpline Scale"),
                          dict(animation="2,7,8", fps=30), dict(fps=7.5),
                          dict(animation="Step Rotation", fps=60), dict(animation="6", fps=10)],
    "BoxAnimated": [dict(fps=30), dict(fps=1)],
    "RiggedSimple": [dict(fps=13)],
    "AnimatedCube": [dict(fps=50)],
}


def all_cases(samples, tmp):
    for path in sorted(glob.glob(os.path.join(samples, "*", "*", "*.gl*"))):
        asset = os.path.basename(os.path.dirname(os.path.dirname(path)))
        variant = os.path.basename(os.path.dirname(path))
        for opts in SPACES + EXTRA.get(asset, []):
            label = f"{asset}/{variant} " + " ".join(
                f"{k}={v}" for k, v in opts.items() if v is not True) + (
                " matrix" if opts.get("matrix") else "")
            yield label, "gltf", path, opts
    for name, path, opts in edge_gltf.cases(tmp):
        for o in SPACES:
            merged = dict(opts, **o)
            yield f"edge-gltf {name} {o['space']}{' matrix' if o.get('matrix') else ''}", \
                "gltf", path, merged
    for name, path, opts in edge_toml.cases(tmp, samples):
        for o in SPACES:
            merged = dict(opts, **o)
            yield f"toml {name} {o['space']}{' matrix' if o.get('matrix') else ''}", \
                "toml", path, merged
