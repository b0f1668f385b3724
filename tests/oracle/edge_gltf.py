"""Small hand-built glTF files (JSON, base64 data: URI) for edge cases."""

import base64
import json
import math
import os
import struct


class Builder:
    def __init__(self):
        self.data = bytearray()
        self.doc = {"asset": {"version": "2.0"}, "buffers": [], "bufferViews": [],
                    "accessors": [], "nodes": [], "scenes": [{"nodes": []}], "scene": 0}

    def acc(self, rows, typ, ctype=5126):
        while len(self.data) % 4:
            self.data.append(0)
        off = len(self.data)
        flat = [float(x) for r in rows for x in (r if isinstance(r, (list, tuple)) else [r])]
        if ctype == 5126:
            self.data += struct.pack("<%df" % len(flat), *flat)
        else:  # normalized signed integers: round(v * max)
            fmt, mx = {5120: ("b", 127), 5122: ("h", 32767)}[ctype]
            self.data += struct.pack("<%d%s" % (len(flat), fmt), *[round(v * mx) for v in flat])
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": off,
                                        "byteLength": len(self.data) - off})
        a = {"bufferView": len(self.doc["bufferViews"]) - 1, "componentType": ctype,
             "count": len(rows), "type": typ}
        if ctype != 5126:
            a["normalized"] = True
        if typ == "SCALAR":
            a["min"], a["max"] = [min(rows)], [max(rows)]
        if typ == "VEC3":
            a["min"] = [min(r[i] for r in rows) for i in range(3)]
            a["max"] = [max(r[i] for r in rows) for i in range(3)]
        self.doc["accessors"].append(a)
        return len(self.doc["accessors"]) - 1

    def node(self, **kw):
        self.doc["nodes"].append(kw)
        return len(self.doc["nodes"]) - 1

    def mesh(self, positions):
        p = self.acc(positions, "VEC3")
        self.doc.setdefault("meshes", []).append({"primitives": [{"attributes": {"POSITION": p}}]})
        return len(self.doc["meshes"]) - 1

    def anim(self, channels, name=None):
        """channels: [(node, path, times, values, interpolation)]"""
        an = {"samplers": [], "channels": []}
        if name:
            an["name"] = name
        for ch in channels:
            node, path, times, values, interp = ch[:5]
            ctype = ch[5] if len(ch) > 5 else 5126
            typ = "VEC4" if path == "rotation" else "VEC3"
            an["samplers"].append({"input": self.acc(times, "SCALAR"),
                                   "output": self.acc(values, typ, ctype),
                                   "interpolation": interp})
            an["channels"].append({"sampler": len(an["samplers"]) - 1,
                                   "target": {"node": node, "path": path}})
        self.doc.setdefault("animations", []).append(an)

    def write(self, path):
        self.doc["buffers"] = [{"byteLength": len(self.data), "uri":
                                "data:application/octet-stream;base64,"
                                + base64.b64encode(bytes(self.data)).decode()}]
        with open(path, "w") as f:
            json.dump(self.doc, f, indent=1)
        return path


def qaxis(ax, deg):
    """glTF order [x, y, z, w]."""
    n = math.sqrt(sum(a * a for a in ax))
    s = math.sin(math.radians(deg) / 2)
    return [ax[0] / n * s, ax[1] / n * s, ax[2] / n * s, math.cos(math.radians(deg) / 2)]


TRI = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.2, 0.3, -1], [1, 1, 1], [0, -1, 2]]


def cases(tmp):
    out = []
    # 1. matrix nodes, negative determinant, non-uniform scale hierarchy (no shear)
    b = Builder()
    m = b.mesh(TRI)
    c = 0.6, 0.8
    mat = [-2 * c[0], 0, -2 * c[1], 0, 0, 3, 0, 0, 0.5 * c[1], 0, -0.5 * c[0], 0, 1, 2, 3, 1]
    r = b.node(name="mirror", matrix=mat, children=[1, 2], mesh=m)
    b.node(name="child", translation=[1, 0, 0], scale=[2, 2, 2], mesh=m, children=[3])
    b.node(scale=[1, -2, 1], rotation=qaxis([0, 0, 1], 90))
    b.node(matrix=[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 4, 5, 6, 1], name="leaf")
    b.doc["scenes"][0]["nodes"] = [r]
    out.append(("negdet-matrix", b.write(os.path.join(tmp, "negdet.gltf")), {}))

    # 2. duplicate names, unnamed nodes, a name equal to another node's default name
    b = Builder()
    m = b.mesh(TRI)
    b.node(name="a", children=[1, 2, 3], mesh=m)
    b.node(name="a", translation=[1, 0, 0])
    b.node(translation=[0, 1, 0])
    b.node(name="a", translation=[0, 0, 1])
    b.node(name="node2")
    b.node(name="")
    b.doc["scenes"][0]["nodes"] = [0, 4, 5]
    out.append(("names", b.write(os.path.join(tmp, "names.gltf")), {}))

    # 3. animation: slerp sign flip, inputs after 0, later animation wins, cubic rotation,
    #    step, scale, clamping
    b = Builder()
    m = b.mesh(TRI)
    b.node(name="spin", children=[1], mesh=m)
    b.node(name="kid", translation=[0, 1, 0], scale=[1, 3, 1], mesh=m)
    q0 = qaxis([0, 1, 0], 10)
    q1 = [-x for x in qaxis([0, 1, 0], 170)]
    q2 = qaxis([1, 0, 0], 120)
    b.anim([(0, "rotation", [0.5, 1.25, 2.0], [q0, q1, q2], "LINEAR"),
            (0, "translation", [0.3, 0.9], [[0, 0, 0], [1, 2, 3]], "STEP"),
            (1, "scale", [0.1, 0.7, 1.6], [[1, 1, 1], [2, 0.5, 1], [1, 1, 3]], "LINEAR")],
           name="first")
    tang = [0.3, -0.2, 0.5, 0.1]
    cub = []
    for q in (qaxis([0, 0, 1], 0), qaxis([0, 0, 1], 80), qaxis([1, 1, 0], 200)):
        cub += [tang, q, [-x for x in tang]]
    b.anim([(0, "rotation", [0.2, 1.0, 2.3], cub, "CUBICSPLINE"),
            (1, "translation", [0.0, 0.4, 1.1],
             [[0, 0, 0], [0, 1, 0], [1, 0, 0], [0.5, 0.5, 0], [1, 1, 1], [0, 2, 0],
              [0, 0, 1], [2, 0, 0], [0, 0, 0]], "CUBICSPLINE")], name="second")
    b.doc["scenes"][0]["nodes"] = [0]
    p = b.write(os.path.join(tmp, "anim.gltf"))
    out += [("anim all", p, {}), ("anim first", p, dict(animation="first")),
            ("anim 1", p, dict(animation="1")), ("anim 1,0 fps7", p, dict(animation="1,0", fps=7)),
            ("anim fps29.97", p, dict(fps=29.97))]

    # 4. camera node under a scaled, rotated parent; and a second camera
    b = Builder()
    m = b.mesh(TRI)
    b.doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.1}},
                        {"type": "orthographic",
                         "orthographic": {"xmag": 2, "ymag": 1, "znear": 0.1, "zfar": 9}}]
    b.node(name="rig", scale=[2, 3, 4], rotation=qaxis([1, 2, 3], 40), children=[1, 2], mesh=m)
    b.node(name="eye", camera=0, translation=[0, 0, 5], rotation=qaxis([0, 1, 0], 30))
    b.node(name="side", camera=1, translation=[3, 0, 0], rotation=qaxis([0, 1, 0], 90))
    b.anim([(0, "translation", [0, 1], [[0, 0, 0], [1, 0, 0]], "LINEAR")])
    b.doc["scenes"][0]["nodes"] = [0]
    p = b.write(os.path.join(tmp, "camera.gltf"))
    out += [("camera default", p, {}), ("camera 1", p, dict(camera="1")),
            ("camera side", p, dict(camera="side"))]

    # 5. automatic camera over a moving mesh, no scenes list member `scene`
    b = Builder()
    m = b.mesh([[-1, -1, -1], [3, 0.5, 0], [0, 2, 1]])
    b.node(name="mover", mesh=m)
    b.node(name="still", mesh=m, translation=[-4, 0, 0])
    b.anim([(0, "translation", [0, 2], [[0, 0, 0], [0, 0, 6]], "LINEAR")])
    b.doc["scenes"][0]["nodes"] = [0, 1]
    del b.doc["scene"]
    out.append(("autocam moving", b.write(os.path.join(tmp, "autocam.gltf")), {}))
    # 6. quantized rotation outputs (normalized BYTE and SHORT), one of them a cubic spline
    b = Builder()
    m = b.mesh(TRI)
    b.node(name="short", mesh=m)
    b.node(name="byte", mesh=m)
    qs = [qaxis([0, 1, 0], 0), qaxis([0, 1, 1], 130), qaxis([1, 0, 0], -70)]
    b.anim([(0, "rotation", [0, 0.6, 1.3], qs, "LINEAR", 5122),
            (1, "rotation", [0.1, 0.9, 1.2],
             [v for q in qs for v in ([0.1, 0.2, -0.1, 0.0], q, [0.0, -0.3, 0.2, 0.1])],
             "CUBICSPLINE", 5120)])
    b.doc["scenes"][0]["nodes"] = [0, 1]
    out.append(("quantized rotations", b.write(os.path.join(tmp, "quant.gltf")), {}))

    # 7. roots listed out of order, children with lower indices than their parents, two
    #    scenes with an animation on the other scene's node, one-key samplers
    b = Builder()
    m = b.mesh(TRI)
    b.node(name="late-root", mesh=m, translation=[0, 0, 1])
    b.node(name="kid-of-3", translation=[1, 0, 0], rotation=qaxis([0, 1, 0], 45))
    b.node(name="other-scene", mesh=m)
    b.node(name="root3", children=[1, 4], scale=[1, 2, 1], mesh=m)
    b.node(name="grandkid", translation=[0, 1, 0])
    b.doc["scenes"] = [{"nodes": [3, 0], "name": "main"}, {"nodes": [2], "name": "aside"}]
    b.anim([(2, "translation", [0, 3.0], [[0, 0, 0], [0, 9, 0]], "LINEAR")], name="far")
    b.anim([(4, "rotation", [0.5], [qaxis([1, 0, 0], 33)], "LINEAR"),
            (1, "scale", [0.25], [[1, 1, 1], [2, 3, 4], [0, 0, 0]], "CUBICSPLINE"),
            (0, "translation", [0.2, 1.0], [[0, 0, 0], [5, 5, 5]], "STEP")], name="near")
    p = b.write(os.path.join(tmp, "order.gltf"))
    out += [("order all", p, {}), ("order scene aside", p, dict(gltf_scene="aside")),
            ("order near", p, dict(animation="near")), ("order scene 1 near", p,
                                                         dict(gltf_scene="1", animation="near"))]
    return out
