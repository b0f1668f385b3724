"""An independent reading of the glTF scene rules, for `flipbook poses`.

Written from the glTF 2.0 specification ("Animations", Appendix C "Interpolation")
and the poses rules stated in the README, sharing no code with flipbook. numpy only.
`oracle_gltf(path, animation, scene, camera, fps, space, matrix)` returns the rows
`(frame, time, name, values)` that `flipbook poses` should print.
"""

import base64
import json
import math
import os
import struct
import urllib.parse

import numpy as np

COMP = {5120: ("b", 1), 5121: ("B", 1), 5122: ("h", 2), 5123: ("H", 2), 5125: ("I", 4), 5126: ("f", 4)}
NCOMP = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
NORM = {5120: lambda c: np.maximum(c / 127.0, -1.0), 5121: lambda c: c / 255.0,
        5122: lambda c: np.maximum(c / 32767.0, -1.0), 5123: lambda c: c / 65535.0}


def load(path):
    raw = open(path, "rb").read()
    bin_chunk = None
    if raw[:4] == b"glTF":
        _, _, _length = struct.unpack_from("<4sII", raw, 0)
        off, doc = 12, None
        while off + 8 <= len(raw):
            clen, ctype = struct.unpack_from("<II", raw, off)
            data = raw[off + 8: off + 8 + clen]
            if ctype == 0x4E4F534A:
                doc = json.loads(data.decode("utf-8"))
            elif ctype == 0x004E4942 and bin_chunk is None:
                bin_chunk = data
            off += 8 + clen
    else:
        doc = json.loads(raw.decode("utf-8"))
    base = os.path.dirname(path)
    buffers = []
    for i, b in enumerate(doc.get("buffers", [])):
        uri = b.get("uri")
        if uri is None:
            buffers.append(bin_chunk)
        elif uri.startswith("data:"):
            head, data = uri.split(",", 1)
            buffers.append(base64.b64decode(data) if head.endswith(";base64")
                           else urllib.parse.unquote_to_bytes(data))
        else:
            buffers.append(open(os.path.join(base, urllib.parse.unquote(uri)), "rb").read())
    return doc, buffers


def accessor(doc, buffers, index):
    """The accessor's elements as float64, shape (count, ncomp)."""
    a = doc["accessors"][index]
    fmt, size = COMP[a["componentType"]]
    n = NCOMP[a["type"]]
    count = a["count"]

    def read(view_index, byte_offset, cnt, ctype, ncomp, mat_type=None):
        f, sz = COMP[ctype]
        view = doc["bufferViews"][view_index]
        buf = buffers[view.get("buffer", 0)]
        start = view.get("byteOffset", 0) + byte_offset
        # matrix columns start on 4-byte boundaries
        if mat_type in ("MAT2", "MAT3") and sz < 4 and not (mat_type == "MAT3" and sz == 4):
            rows = 2 if mat_type == "MAT2" else 3
            colbytes = (rows * sz + 3) // 4 * 4
            elem = colbytes * rows
            stride = view.get("byteStride", elem)
            out = np.zeros((cnt, ncomp))
            for e in range(cnt):
                for c in range(rows):
                    o = start + e * stride + c * colbytes
                    out[e, c * rows:(c + 1) * rows] = struct.unpack_from("<" + f * rows, buf, o)
            return out
        elem = sz * ncomp
        stride = view.get("byteStride", elem)
        out = np.zeros((cnt, ncomp))
        for e in range(cnt):
            out[e] = struct.unpack_from("<" + f * ncomp, buf, start + e * stride)
        return out

    if "bufferView" in a:
        vals = read(a["bufferView"], a.get("byteOffset", 0), count, a["componentType"], n, a["type"])
    else:
        vals = np.zeros((count, n))
    sp = a.get("sparse")
    if sp:
        idx = read(sp["indices"]["bufferView"], sp["indices"].get("byteOffset", 0), sp["count"],
                   sp["indices"]["componentType"], 1)[:, 0].astype(int)
        sv = read(sp["values"]["bufferView"], sp["values"].get("byteOffset", 0), sp["count"],
                  a["componentType"], n, a["type"])
        vals[idx] = sv
    if a.get("normalized") and a["componentType"] in NORM:
        vals = NORM[a["componentType"]](vals)
    return vals


# ---- quaternion / matrix helpers, [w, x, y, z] ----

def q_to_m(q):
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def m_to_q(m):
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    return q / np.linalg.norm(q)


def trs_matrix(t, q, s):
    m = np.eye(4)
    m[:3, :3] = q_to_m(q) @ np.diag(s)
    m[:3, 3] = t
    return m


def decompose(m):
    """T, R, S with s_i = |column i|, s_x negative when det < 0 (README's choice)."""
    t = m[:3, 3].copy()
    a = m[:3, :3]
    s = np.linalg.norm(a, axis=0)
    if np.linalg.det(a) < 0:
        s[0] = -s[0]
    r = a / s
    if np.abs(r.T @ r - np.eye(3)).max() > 1e-6:
        # sheared: the rotation is not defined by the spec (only "exact without shear")
        return t, np.full(4, np.nan), s
    return t, m_to_q(r), s


# ---- Appendix C ----

def sample(times, values, interp, t, path):
    """One sampler at time t. values: (count, n); CUBICSPLINE as triplets a, v, b."""
    n = len(times)
    # A key counts as reached when t is within half an f32 ulp of it (t rounds to it in f32).
    t32 = float(np.float32(t))
    j = int(np.searchsorted(times, t32))
    if j < n and times[j] == t32:
        t = times[j]
    if interp == "CUBICSPLINE":
        vv = values[1::3]
    else:
        vv = values
    if t <= times[0]:
        out = vv[0].copy()
    elif t >= times[-1]:
        out = vv[-1].copy()
    else:
        k = int(np.searchsorted(times, t, side="right")) - 1
        td = times[k + 1] - times[k]
        u = (t - times[k]) / td
        if interp == "STEP":
            out = vv[k].copy()
        elif interp == "CUBICSPLINE":
            bk = values[3 * k + 2]
            ak1 = values[3 * (k + 1)]
            u2, u3 = u * u, u * u * u
            out = ((2 * u3 - 3 * u2 + 1) * vv[k] + td * (u3 - 2 * u2 + u) * bk
                   + (-2 * u3 + 3 * u2) * vv[k + 1] + td * (u3 - u2) * ak1)
        elif path == "rotation":
            q0, q1 = vv[k] / np.linalg.norm(vv[k]), vv[k + 1] / np.linalg.norm(vv[k + 1])
            d = float(np.dot(q0, q1))
            a = math.acos(min(1.0, abs(d)))
            s = 1.0 if d >= 0 else -1.0
            if a < 1e-9:
                out = (1 - u) * q0 + s * u * q1
            else:
                out = math.sin(a * (1 - u)) / math.sin(a) * q0 + s * math.sin(a * u) / math.sin(a) * q1
        else:
            out = (1 - u) * vv[k] + u * vv[k + 1]
    if path == "rotation":
        out = out / np.linalg.norm(out)
    return out


def pick(items, sel, what):
    """NAME|INDEX (a name first, then an index) -> index."""
    names = [it.get("name") for it in items]
    if sel in names:
        return names.index(sel)
    return int(sel)


def model(path, animation="all", scene=None):
    """The selected scene: node indices, names, the sequence end and `worlds(t, root)`
    giving per node (world matrix, (local matrix, local TRS or None))."""
    doc, buffers = load(path)
    nodes = doc.get("nodes", [])
    anims = doc.get("animations", [])
    if animation == "all":
        sel = list(range(len(anims)))
    else:
        sel = sorted({pick(anims, s.strip(), "animation") for s in animation.split(",")})
    # channels: (node, path) -> sampler of the highest selected animation index
    chans, end, first = {}, 0.0, math.inf
    for ai in sel:
        an = anims[ai]
        samplers = []
        for s in an["samplers"]:
            ti = accessor(doc, buffers, s["input"])[:, 0]
            vo = accessor(doc, buffers, s["output"])
            samplers.append((ti, vo, s.get("interpolation", "LINEAR")))
            end = max(end, float(ti.max()))
            first = min(first, float(ti.min()))
        for c in an["channels"]:
            tgt = c["target"]
            if "node" not in tgt or tgt["path"] not in ("translation", "rotation", "scale"):
                continue
            chans[(tgt["node"], tgt["path"])] = samplers[c["sampler"]]
    scenes = doc.get("scenes", [])
    if scene is not None:
        si = pick(scenes, scene, "scene")
    else:
        si = doc.get("scene", 0)
    parent = {}
    for i, nd in enumerate(nodes):
        for c in nd.get("children", []):
            parent[c] = i
    if scenes:
        roots = scenes[si].get("nodes", [])
    else:
        roots = [i for i in range(len(nodes)) if i not in parent]
    objs, stack = set(), list(roots)
    while stack:
        i = stack.pop()
        objs.add(i)
        stack.extend(nodes[i].get("children", []))
    objs = sorted(objs)
    names, used = {}, set()
    for i in objs:
        nm = nodes[i].get("name", f"node{i}")
        if nm in used:
            nm = f"{nm}#{i}"
        used.add(nm)
        names[i] = nm

    def local(i, t):
        nd = nodes[i]
        if "matrix" in nd:
            return np.array(nd["matrix"], dtype=float).reshape(4, 4).T, None
        tt = np.array(nd.get("translation", [0, 0, 0]), float)
        q = np.array(nd.get("rotation", [0, 0, 0, 1]), float)
        ss = np.array(nd.get("scale", [1, 1, 1]), float)
        for p in ("translation", "rotation", "scale"):
            if (i, p) in chans:
                v = sample(*chans[(i, p)], t, p)
                if p == "translation":
                    tt = v
                elif p == "rotation":
                    q = v
                else:
                    ss = v
        q = q / np.linalg.norm(q)
        qw = np.array([q[3], q[0], q[1], q[2]])
        return trs_matrix(tt, qw, ss), (tt, qw, ss)

    def worlds(t, root=None):
        w, l = {}, {}

        def get(i):
            if i not in w:
                m, trs = local(i, t)
                l[i] = (m, trs)
                w[i] = (get(parent[i]) if i in parent else
                        (np.eye(4) if root is None else root)) @ m
            return w[i]
        for i in objs:
            get(i)
        return w, l

    return dict(doc=doc, buffers=buffers, nodes=nodes, objs=objs, names=names, end=end,
                first=first, worlds=worlds)


def node_vals(w, l, i, space, matrix):
    """The printed numbers of node i."""
    if space == "world":
        m = w[i]
        return m.T.reshape(16) if matrix else np.concatenate(decompose(m))
    m, trs = l[i]
    if matrix:
        return m.T.reshape(16)
    if trs is None:
        return np.concatenate(decompose(m))
    return np.concatenate(trs)


def oracle_gltf(path, animation="all", scene=None, camera=None, fps=24.0, space="world",
                matrix=False, time_f32=False, size=(640, 360)):
    md = model(path, animation, scene)
    doc, buffers, nodes, objs, names, end, worlds = (
        md["doc"], md["buffers"], md["nodes"], md["objs"], md["names"], md["end"], md["worlds"])

    nframes = int(math.floor(end * fps + 1e-9)) + 1
    times = [k / fps for k in range(nframes)]
    st = [float(np.float32(t)) if time_f32 else t for t in times]

    # camera
    cam_nodes = [i for i in objs if "camera" in nodes[i]]
    cam_node = None
    if camera is not None:
        nm = [nodes[i].get("name") for i in range(len(nodes))]
        if camera in nm:
            cam_node = nm.index(camera)
        else:
            ci = int(camera)
            cam_node = next(i for i in objs if nodes[i].get("camera") == ci)
    elif cam_nodes:
        cam_node = cam_nodes[0]
    auto = None
    if cam_node is None:
        lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
        allpts = []
        mesh_pos = {}
        for k in range(nframes):
            w, _ = worlds(st[k])
            for i in objs:
                if "mesh" not in nodes[i]:
                    continue
                mi = nodes[i]["mesh"]
                if mi not in mesh_pos:
                    ps = [accessor(doc, buffers, p["attributes"]["POSITION"])
                          for p in doc["meshes"][mi]["primitives"]
                          if p.get("mode", 4) in (4, 5, 6) and "POSITION" in p["attributes"]]
                    mesh_pos[mi] = np.concatenate(ps) if ps else np.zeros((0, 3))
                p = mesh_pos[mi]
                pw = p @ w[i][:3, :3].T + w[i][:3, 3]
                allpts.append(pw)
        pts = np.concatenate(allpts) if allpts else np.zeros((1, 3))
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        c = (lo + hi) / 2
        r = float(np.max(np.linalg.norm(pts - c, axis=1)))
        wdt, hgt = size
        alpha = math.atan(0.9 * math.tan(math.radians(22.5)) * min(1.0, wdt / hgt))
        d = r / math.sin(alpha)
        z = np.array([1, 0.6, 1.6]) / np.linalg.norm([1, 0.6, 1.6])
        x = np.cross([0, 1, 0], z)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        rm = np.column_stack([x, y, z])
        auto = np.eye(4)
        auto[:3, :3] = rm
        auto[:3, 3] = c + d * z

    rows = []
    for k in range(nframes):
        w, l = worlds(st[k])
        for i in objs:
            rows.append((k, times[k], names[i], node_vals(w, l, i, space, matrix)))
        if auto is not None:
            cm = auto
        else:
            wm = w[cam_node]
            t, q, _ = decompose(wm)
            a = wm[:3, :3]
            if np.isnan(q[0]):
                q = m_to_q(a / np.linalg.norm(a, axis=0))
            # the eye: scale dropped; a mirrored camera keeps its rotation part
            u, _, vt = np.linalg.svd(a)
            cm = np.eye(4)
            cm[:3, :3] = q_to_m(q) if np.linalg.det(a) > 0 else (a / np.linalg.norm(a, axis=0))
            cm[:3, 3] = t
        if matrix:
            vals = cm.T.reshape(16)
        else:
            vals = np.concatenate([cm[:3, 3], m_to_q(cm[:3, :3]) if np.linalg.det(cm[:3, :3]) > 0
                                   else decompose(cm)[1], [1, 1, 1]])
        rows.append((k, times[k], "camera", vals))
    return rows
