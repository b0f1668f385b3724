"""An independent reading of the animation rules (README: scene format, poses) for TOML
scenes (translation, rotation, scale channels; step, linear, catmull-rom, bezier; reflect,
phantom, cyclic ends; parents; arcball keys; glTF models), sharing no code with flipbook.
numpy and tomllib only.
"""

import math
import os
import tomllib

import numpy as np

import spec_gltf

# ---- quaternions [w, x, y, z] ----


def qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                     w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def qinv(q):
    return np.array([q[0], -q[1], -q[2], -q[3]])


def short(q):
    return q if q[0] >= 0 else -q


def qpow(q, a):
    """q = [cos θ; sin θ k], θ in [0, π]."""
    v = q[1:]
    s = np.linalg.norm(v)
    theta = math.atan2(s, q[0])
    if s < 1e-12:
        return np.array([1.0, 0, 0, 0])
    k = v / s
    return np.concatenate([[math.cos(a * theta)], math.sin(a * theta) * k])


def slerp(q0, q1, a):
    return qmul(qpow(short(qmul(q1, qinv(q0))), a), q0)


def rotate(q, v):
    return qmul(qmul(q, np.concatenate([[0.0], v])), qinv(q))[1:]


def q_to_m(q):
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def m_to_q(m):
    tr = np.trace(m)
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


# ---- one channel ----

VEC = dict(lerp=lambda a, b, u: (1 - u) * a + u * b,
           d=lambda cm, c, cp, a: c + a * (cp - cm),
           e=lambda c, cp, cpp, b: cp - b * (cpp - c),
           d0=lambda c0, c1: c0 + (c1 - c0) / 3,
           en=lambda cm, cn: cn - (cn - cm) / 3)
ROT = dict(lerp=slerp,
           d=lambda cm, c, cp, a: qmul(qpow(short(qmul(cp, qinv(cm))), a), c),
           e=lambda c, cp, cpp, b: qmul(qpow(short(qmul(cpp, qinv(c))), -b), cp),
           d0=lambda c0, c1: qmul(qpow(short(qmul(c1, qinv(c0))), 1 / 3), c0),
           en=lambda cm, cn: qmul(qpow(short(qmul(cn, qinv(cm))), -1 / 3), cn))


def channel(keys, mode, ends, ops, t):
    """keys: [(t, value, out_control or None, in_control or None)]."""
    n = len(keys) - 1
    ts = [k[0] for k in keys]
    cs = [k[1] for k in keys]
    if n == 0:
        return cs[0]
    if ends == "cyclic":
        P = ts[n] - ts[0]
        t = ts[0] + ((t - ts[0]) % P)
        lo, hi = 0, n
    elif ends == "phantom":
        lo, hi = 1, n - 1
    else:
        lo, hi = 0, n
    if t <= ts[lo]:
        return cs[lo]
    if t >= ts[hi]:
        return cs[hi]
    i = max(j for j in range(lo, hi) if ts[j] <= t)
    h = ts[i + 1] - ts[i]
    u = (t - ts[i]) / h
    if mode == "step":
        return cs[i]
    if mode == "linear":
        return ops["lerp"](cs[i], cs[i + 1], u)

    def nb(j):  # neighbour value and time, wrapping for cyclic
        if 0 <= j <= n:
            return cs[j], ts[j]
        if ends == "cyclic":
            P = ts[n] - ts[0]
            return (cs[n - 1], ts[n - 1] - P) if j < 0 else (cs[1], ts[1] + P)
        return None

    prev, nxt = nb(i - 1), nb(i + 2)
    if prev is None:
        d = ops["d0"](cs[i], cs[i + 1])
    else:
        a = h / (3 * (ts[i + 1] - prev[1]))
        d = ops["d"](prev[0], cs[i], cs[i + 1], a)
    if nxt is None:
        e = ops["en"](cs[i], cs[i + 1])
    else:
        b = h / (3 * (nxt[1] - ts[i]))
        e = ops["e"](cs[i], cs[i + 1], nxt[0], b)
    if mode == "bezier":
        if keys[i][2] is not None:
            d = keys[i][2]
        if keys[i + 1][3] is not None:
            e = keys[i + 1][3]
    L = ops["lerp"]
    f, g, hh = L(cs[i], d, u), L(d, e, u), L(e, cs[i + 1], u)
    m, nn = L(f, g, u), L(g, hh, u)
    return L(m, nn, u)


# ---- scene ----


def rotation_value(r, translation):
    if "w" in r:
        q = np.array([r["w"], r["x"], r["y"], r["z"]], float)
        return q / np.linalg.norm(q)
    if "axis" in r:
        ax = np.array(r["axis"], float)
        ax /= np.linalg.norm(ax)
        a = math.radians(r["degrees"])
        return np.concatenate([[math.cos(a / 2)], math.sin(a / 2) * ax])
    if "look_at" in r:
        up = np.array(r.get("up", [0, 1, 0]), float)
        z = np.array(translation, float) - np.array(r["look_at"], float)
        z /= np.linalg.norm(z)
        x = np.cross(up, z)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        return m_to_q(np.column_stack([x, y, z]))
    raise ValueError(f"rotation form {r}")


def arcball_point(p, c, r):
    ex, ey = p[0] - c[0], c[1] - p[1]
    l2 = ex * ex + ey * ey
    if l2 > r * r:
        s = r / math.sqrt(l2)
        v = np.array([ex * s, ey * s, 0.0])
    else:
        v = np.array([ex, ey, math.sqrt(r * r - l2)])
    return v / np.linalg.norm(v)


class Track:
    def __init__(self, spec, name):
        self.name = name
        self.mode = spec.get("interpolation", "catmull-rom")
        self.ends = spec.get("ends", "reflect")
        sc = spec.get("scale", 1.0)
        self.static = np.array([sc] * 3 if isinstance(sc, (int, float)) else sc, float)
        self.parent = spec.get("parent")
        self.keys = spec.get("keys", [])
        self.tr, self.rot, self.sc = [], [], []

    def build_vectors(self):
        for k in self.keys:
            o, i = k.get("out", {}), k.get("in", {})
            if "translation" in k:
                self.tr.append((k["t"], np.array(k["translation"], float),
                                _v(o.get("translation")), _v(i.get("translation"))))
            if "scale" in k:
                s = k["scale"]
                self.sc.append((k["t"], np.array([s] * 3 if isinstance(s, (int, float)) else s, float),
                                _v(o.get("scale")), _v(i.get("scale"))))

    def t_at(self, t):
        return channel(self.tr, self.mode, self.ends, VEC, t) if self.tr else np.zeros(3)

    def r_at(self, t):
        return channel(self.rot, self.mode, self.ends, ROT, t) if self.rot else np.array([1.0, 0, 0, 0])

    def s_at(self, t):
        return self.static * (channel(self.sc, self.mode, self.ends, VEC, t) if self.sc else 1.0)


def _v(x):
    return None if x is None else np.array(x, float)


def oracle_toml(path, fps=None, space="world", matrix=False):
    doc = tomllib.load(open(path, "rb"))
    render = doc.get("render", {})
    width, height = render.get("width", 640), render.get("height", 360)
    objs = [Track(o, o["name"]) for o in doc.get("object", [])]
    cam = Track(doc.get("camera", {}), "camera")
    by_name = {o.name: o for o in objs}
    for o, spec in zip(objs, doc.get("object", [])):
        o.model = None
        if "model" in spec:
            o.model = spec_gltf.model(os.path.join(os.path.dirname(path), spec["model"]),
                                      spec.get("animation", "all"), spec.get("gltf_scene"))
    cam.model = None
    for tr in objs + [cam]:
        tr.build_vectors()

    def world_r(tr, t):
        r = tr.r_at(t)
        while tr.parent:
            tr = by_name[tr.parent]
            r = qmul(tr.r_at(t), r)
        return r

    # rotation keys, resolving arcball drags in dependency order (camera first, then parents)
    done = set()

    def build_rot(tr):
        if tr.name in done:
            return
        done.add(tr.name)
        if tr is not cam:
            build_rot(cam)
            if tr.parent:
                build_rot(by_name[tr.parent])
        prev = np.array([1.0, 0, 0, 0])
        for k in tr.keys:
            if "rotation" not in k:
                continue
            r = k["rotation"]
            if "arcball" in r:
                ab = r["arcball"]
                c = ab.get("center", [width / 2, height / 2])
                rad = ab.get("radius", 0.45 * min(width, height))
                v1, v2 = arcball_point(ab["from"], c, rad), arcball_point(ab["to"], c, rad)
                q = np.concatenate([[np.dot(v1, v2)], np.cross(v1, v2)])
                reye = world_r(cam, k["t"]) if tr is not cam else np.array([1.0, 0, 0, 0])
                rpar = world_r(by_name[tr.parent], k["t"]) if tr.parent else np.array([1.0, 0, 0, 0])
                qw = qmul(qmul(reye, q), qinv(reye))
                val = qmul(qmul(qmul(qinv(rpar), qw), rpar), prev)
            else:
                val = rotation_value(r, k.get("translation"))
            o, i = k.get("out", {}), k.get("in", {})
            oc = rotation_value(o["rotation"], None) if "rotation" in o else None
            ic = rotation_value(i["rotation"], None) if "rotation" in i else None
            tr.rot.append((k["t"], val, oc, ic))
            prev = val

    for tr in [cam] + objs:
        build_rot(tr)

    times_all = [k["t"] for tr in objs + [cam] for k in tr.keys]
    for tr in objs:  # a placed model's sequence, [0, end] as a glTF file's, counts too
        if tr.model is not None and tr.model["first"] != math.inf:
            times_all += [0.0, tr.model["end"]]
    start = render.get("start", min(times_all) if times_all else 0.0)
    end = render.get("end", max(times_all) if times_all else 0.0)
    f = fps if fps is not None else render.get("fps", 24)
    f = float(f)
    nframes = int(math.floor((end - start) * f + 1e-9)) + 1

    def world(tr, t):
        tt, r = tr.t_at(t), tr.r_at(t)
        p = tr.parent
        while p:
            pt = by_name[p]
            pr = pt.r_at(t)
            tt = pt.t_at(t) + rotate(pr, tt)
            r = qmul(pr, r)
            p = pt.parent
        return tt, r

    rows = []
    for k in range(nframes):
        t = start + k / f
        for tr in objs + [cam]:
            if space == "world" or tr is cam:
                tt, r = world(tr, t)
            else:
                tt, r = tr.t_at(t), tr.r_at(t)
            s = tr.s_at(t) if tr is not cam else np.ones(3)
            if matrix:
                m = np.eye(4)
                m[:3, :3] = q_to_m(r) @ np.diag(s)
                m[:3, 3] = tt
                vals = m.T.reshape(16)
            else:
                vals = np.concatenate([tt, r, s])
            rows.append((k, t, tr.name, vals))
            if tr.model is not None:
                md = tr.model
                wt, wr = world(tr, t)
                root = np.eye(4)
                root[:3, :3] = q_to_m(wr) @ np.diag(tr.s_at(t))
                root[:3, 3] = wt
                w, l = md["worlds"](float(np.float32(t)), root)
                for i in md["objs"]:
                    rows.append((k, t, f"{tr.name}/{md['names'][i]}",
                                 spec_gltf.node_vals(w, l, i, space, matrix)))
    return rows
