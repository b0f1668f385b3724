"""TOML scenes for the oracle: scale keys in every mode and end rule, parents, arcball keys."""

import os

SCALE_KEYS = """
  {{ t = 0.0, translation = [0, 0, 0], scale = [1, 1, 1], rotation = {{ axis = [0, 1, 0], degrees = 0 }} }},
  {{ t = 0.4, translation = [1, 2, 0], scale = [2, 0.5, 1], rotation = {{ axis = [0, 1, 0], degrees = 100 }} }},
  {{ t = 1.1, translation = [0, 1, 3], scale = 3, rotation = {{ axis = [1, 0, 0], degrees = 60 }} }},
  {{ t = 1.5, translation = [2, 0, 1], scale = [0.5, 2, 1.5], rotation = {{ w = 0.2, x = 0.1, y = -0.9, z = 0.3 }} }},
  {{ t = 2.25, translation = [0, 0, 0], scale = [1, 1, 1], rotation = {{ axis = [0, 1, 0], degrees = 0 }} }},
"""

SCENE = """
[render]
fps = {fps}

[camera]
interpolation = "linear"
keys = [ {{ t = 0.0, translation = [0, 1, 6] }}, {{ t = 2.0, translation = [1, 2, 7], rotation = {{ axis = [0, 1, 0], degrees = 20 }} }} ]

[[object]]
name = "base"
mesh = "cube"
scale = [2, 1, 0.5]
interpolation = "{mode}"
ends = "{ends}"
keys = [
{keys}]

[[object]]
name = "arm"
mesh = "cube"
parent = "base"
scale = 1.5
interpolation = "catmull-rom"
keys = [
  {{ t = 0.2, translation = [0, 1, 0], scale = [1, 2, 1] }},
  {{ t = 0.9, rotation = {{ axis = [0, 0, 1], degrees = 45 }}, scale = [2, 1, 1] }},
  {{ t = 1.7, translation = [0, 2, 0], rotation = {{ axis = [0, 0, 1], degrees = -30 }} }},
]

[[object]]
name = "hand"
mesh = "sphere"
parent = "arm"
keys = [ {{ t = 0.0, translation = [0.5, 0, 0], rotation = {{ look_at = [0, 0, 0] }} }} ]
"""

BEZIER_KEYS = """
  { t = 0.0, translation = [0, 0, 0], scale = [1, 1, 1], out = { translation = [0.5, 1, 0] } },
  { t = 0.7, translation = [1, 0, 0], scale = [2, 2, 2], in = { translation = [1, 1, 1], scale = [4, 0, 1] }, out = { scale = 0.5 } },
  { t = 2.0, translation = [3, 0, 0], scale = [1, 3, 1], rotation = { axis = [0, 0, 1], degrees = 90 } },
"""

ARCBALL = """
[render]
width = 320
height = 180
fps = 12

[camera]
keys = [ {{ t = 0.0, translation = [0, 0, 6], rotation = {{ axis = [0, 1, 0], degrees = 30 }} }},
         {{ t = 1.0, translation = [2, 0, 6], rotation = {{ axis = [1, 0, 0], degrees = -20 }} }} ]

[[object]]
name = "base"
mesh = "cube"
keys = [ {{ t = 0.0, rotation = {{ axis = [0, 0, 1], degrees = 40 }} }},
         {{ t = 1.0, rotation = {{ axis = [0, 1, 0], degrees = 70 }} }} ]

[[object]]
name = "ball"
mesh = "sphere"
parent = "base"
interpolation = "{mode}"
keys = [
  {{ t = 0.0, rotation = {{ arcball = {{ from = [160, 90], to = [200, 60] }} }} }},
  {{ t = 0.5, rotation = {{ arcball = {{ from = [10, 10], to = [300, 170], center = [150, 80], radius = 50 }} }} }},
  {{ t = 0.75, rotation = {{ arcball = {{ from = [100, 100], to = [100, 100] }} }} }},
  {{ t = 1.0, rotation = {{ arcball = {{ from = [160, 90], to = [160, 30], radius = 200 }} }} }},
]
"""


MODEL = """
[render]
fps = 10
end = 3.5

[[object]]
name = "truck"
model = "{model}"
scale = [1, 2, 0.5]
interpolation = "linear"
keys = [ {{ t = 0.0, translation = [1, 0, 0], scale = 2 }},
         {{ t = 1.0, translation = [0, 0, 2], rotation = {{ axis = [0, 1, 0], degrees = 90 }}, scale = [1, 3, 1] }} ]

[[object]]
name = "after"
mesh = "cube"
parent = "truck"
keys = [ {{ t = 0.5, translation = [0, 1, 0] }} ]
"""


WINDOW = """
[render]
fps = 30
start = 0.35
end = 1.9

[[object]]
name = "keyless"
mesh = "cube"
scale = 0.25

[[object]]
name = "onescale"
mesh = "cube"
parent = "keyless"
keys = [ { t = 3.0, scale = [1, 2, 3] } ]

[[object]]
name = "mixed"
mesh = "cube"
interpolation = "catmull-rom"
ends = "cyclic"
keys = [ { t = 0.5, scale = [1, 1, 1], translation = [0, 0, 0] },
         { t = 0.8, scale = [2, 1, 1] },
         { t = 1.0, translation = [1, 0, 0] },
         { t = 1.6, scale = [1, 1, 4], translation = [0, 2, 0] },
         { t = 2.0, scale = [1, 1, 1], translation = [0, 0, 0] } ]
"""


ARCBALL2 = """
[render]
fps = 8

[camera]
interpolation = "linear"
keys = [ { t = 0.0, translation = [0, 2, 6], rotation = { look_at = [0, 0, 0] } },
         { t = 2.0, translation = [6, 2, 0], rotation = { look_at = [0, 0, 0] } } ]

[[object]]
name = "root"
mesh = "cube"
interpolation = "linear"
keys = [ { t = 0.0, rotation = { arcball = { from = [320, 180], to = [420, 180] } } },
         { t = 2.0, rotation = { axis = [1, 1, 0], degrees = 50 } } ]

[[object]]
name = "mid"
mesh = "cube"
parent = "root"
keys = [ { t = 0.3, rotation = { axis = [0, 0, 1], degrees = 30 }, translation = [1, 0, 0] },
         { t = 0.9, rotation = { arcball = { from = [0, 0], to = [640, 360] } } },
         { t = 1.4, rotation = { arcball = { from = [320, 18], to = [420, 120], radius = 162 } } } ]

[[object]]
name = "tip"
mesh = "sphere"
parent = "mid"
interpolation = "step"
keys = [ { t = 0.1, rotation = { arcball = { from = [300, 100], to = [330, 120], center = [310, 110], radius = 20 } } },
         { t = 1.1, rotation = { arcball = { from = [330, 120], to = [300, 100], center = [310, 110], radius = 20 } } },
         { t = 1.7, rotation = { arcball = { from = [320, 180], to = [320, 180] } } } ]
"""


def cases(tmp, samples=None):
    out = []
    if samples:
        for rel in ("BoxAnimated/glTF-Binary/BoxAnimated.glb", "RiggedSimple/glTF/RiggedSimple.gltf",
                    "InterpolationTest/glTF/InterpolationTest.gltf"):
            model = os.path.join(os.path.abspath(samples), rel)
            if os.path.exists(model):
                p = os.path.join(tmp, "model-" + os.path.basename(rel) + ".toml")
                with open(p, "w") as f:
                    f.write(MODEL.format(model=os.path.relpath(model, tmp)))
                out.append((f"model {os.path.basename(rel)}", p, {}))
                p2 = p.replace(".toml", "-late.toml")
                with open(p2, "w") as f:
                    f.write(MODEL.format(model=os.path.relpath(model, tmp))
                            .replace("end = 3.5\n", "").replace("t = 0.0,", "t = 1.5,")
                            .replace("t = 1.0,", "t = 2.0,"))
                out.append((f"model {os.path.basename(rel)} late keys, default end", p2, {}))
    for mode in ("step", "linear", "catmull-rom", "bezier"):
        for ends in ("reflect", "phantom", "cyclic"):
            if ends == "phantom" and mode in ("step", "linear"):
                continue
            keys = SCALE_KEYS
            if ends == "cyclic":  # the last key closes the loop already
                pass
            p = os.path.join(tmp, f"scale-{mode}-{ends}.toml")
            with open(p, "w") as f:
                f.write(SCENE.format(fps=24, mode=mode, ends=ends, keys=keys.format()))
            out.append((f"scale {mode} {ends}", p, {}))
    p = os.path.join(tmp, "scale-fps.toml")
    with open(p, "w") as f:
        f.write(SCENE.format(fps=24, mode="catmull-rom", ends="reflect", keys=SCALE_KEYS.format()))
    out.append(("scale --fps 7", p, dict(fps=7)))
    p = os.path.join(tmp, "bezier.toml")
    with open(p, "w") as f:
        f.write(SCENE.format(fps=24, mode="bezier", ends="reflect", keys=BEZIER_KEYS))
    out.append(("bezier controls", p, {}))
    p = os.path.join(tmp, "window.toml")
    with open(p, "w") as f:
        f.write(WINDOW)
    out.append(("start/end window, keyless, one key", p, {}))
    p = os.path.join(tmp, "arcball-chain.toml")
    with open(p, "w") as f:
        f.write(ARCBALL2)
    out.append(("arcball chain, rim, look_at camera", p, {}))
    for mode in ("linear", "catmull-rom"):
        p = os.path.join(tmp, f"arcball-{mode}.toml")
        with open(p, "w") as f:
            f.write(ARCBALL.format(mode=mode))
        out.append((f"arcball {mode}", p, {}))
    return out
