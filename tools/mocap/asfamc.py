"""Acclaim ASF/AMC reader and forward kinematics (CMU motion-capture database).

The format (Acclaim's public spec, as CMU writes it):
- ASF ``:units``: ``length L`` means file lengths are in units of 1/L inch (CMU: L = 0.45),
  ``angle deg|rad``. Root translations in the AMC use the same length unit.
- ``:root``: ``order`` lists the root's AMC channels (e.g. TX TY TZ RX RY RZ), ``axis``
  the Euler order of its ``orientation``, ``position`` its rest offset.
- ``:bonedata``: per bone a rest ``direction`` (unit, world frame of the rest pose),
  ``length``, ``axis ax ay az ORDER`` (the bone's local frame C in the world) and ``dof``
  (the AMC channels, in file order, of this bone).
- ``:hierarchy``: ``parent child child ...`` lines.
- AMC: after ``:DEGREES`` / ``:RADIANS``, frames ``N`` followed by ``bone v v ...`` lines.

Kinematics (column vectors): a bone's local motion M is the product of its dof rotations
applied in listed order (``rx ry rz`` gives M = Rz Ry Rx), expressed in its axis frame C:
world rotation G_b = G_parent C M C^-1 and the bone's end sits at
start + G_b * direction * length, start being the parent's end. The root: G = C M C^-1
from its ``axis``/``orientation`` and channels, its position the translation channels.
"""
import math

import numpy as np

INCH_M = 0.0254


class MocapError(ValueError):
    """Malformed or inconsistent ASF/AMC input (the message names the file and line)."""


def rot_axis(axis, angle):
    c, s = math.cos(angle), math.sin(angle)
    if axis == 'x':
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == 'y':
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def euler(order, angles):
    """Rotation applying the axes of `order` (e.g. 'XYZ') in sequence: R = R3 R2 R1."""
    r = np.eye(3)
    for ax, a in zip(order.lower(), angles):
        r = rot_axis(ax, a) @ r
    return r


class Bone:
    def __init__(self, name):
        self.name = name
        self.direction = np.zeros(3)
        self.length = 0.0
        self.axis = np.zeros(3)
        self.axis_order = 'XYZ'
        self.dof = []            # e.g. ['rx', 'ry', 'rz'] (root: channel order incl. tx..)
        self.parent = None
        self.children = []
        self.C = np.eye(3)


class Skeleton:
    """A parsed ASF: bones by name (the root is named 'root'), metres per file unit."""

    def __init__(self):
        self.bones = {}
        self.order = []          # bones parents-first
        self.length_to_m = INCH_M
        self.deg = True
        self.root_position = np.zeros(3)


def _floats(tok, n, where):
    if len(tok) < n:
        raise MocapError(f'{where}: expected {n} numbers, got {len(tok)}')
    try:
        vals = [float(t) for t in tok[:n]]
    except ValueError:
        raise MocapError(f'{where}: not a number in {" ".join(tok[:n])!r}') from None
    if not all(math.isfinite(v) for v in vals):
        raise MocapError(f'{where}: NaN or Inf')
    return vals


def parse_asf(text, name='<asf>'):
    sk = Skeleton()
    root = Bone('root')
    sk.bones['root'] = root
    section, cur, hier = None, None, []
    lines = text.splitlines()
    for ln, raw in enumerate(lines, 1):
        line = raw.split('#', 1)[0].strip()
        if not line:
            continue
        where = f'{name}:{ln}'
        tok = line.split()
        if tok[0].startswith(':'):
            section = tok[0]
            if section in (':units', ':root', ':bonedata', ':hierarchy', ':documentation', ':version',
                           ':name', ':skin'):
                continue
            raise MocapError(f'{where}: unknown section {section}')
        if section == ':units':
            if tok[0] == 'length':
                (l,) = _floats(tok[1:], 1, where)
                if l <= 0:
                    raise MocapError(f'{where}: length unit must be > 0')
                sk.length_to_m = INCH_M / l
            elif tok[0] == 'angle':
                if len(tok) < 2 or tok[1].lower() not in ('deg', 'rad'):
                    raise MocapError(f'{where}: angle unit must be deg or rad')
                sk.deg = tok[1].lower() == 'deg'
        elif section == ':root':
            if tok[0] == 'order':
                root.dof = [t.lower() for t in tok[1:]]
                bad = [t for t in root.dof if t not in ('tx', 'ty', 'tz', 'rx', 'ry', 'rz')]
                if bad:
                    raise MocapError(f'{where}: unknown root channel {bad[0]}')
            elif tok[0] == 'axis':
                root.axis_order = _order(tok[1:], where)
            elif tok[0] == 'position':
                sk.root_position = np.array(_floats(tok[1:], 3, where))
            elif tok[0] == 'orientation':
                root.axis = np.array(_floats(tok[1:], 3, where))
        elif section == ':bonedata':
            if tok[0] == 'begin':
                cur = Bone('')
            elif tok[0] == 'end':
                if cur is None or not cur.name:
                    raise MocapError(f'{where}: bone without a name')
                if cur.name in sk.bones:
                    raise MocapError(f'{where}: bone {cur.name} defined twice')
                sk.bones[cur.name] = cur
                cur = None
            elif cur is None:
                raise MocapError(f'{where}: {tok[0]} outside begin/end')
            elif tok[0] == 'name':
                cur.name = tok[1] if len(tok) > 1 else ''
            elif tok[0] == 'direction':
                d = np.array(_floats(tok[1:], 3, where))
                n = np.linalg.norm(d)
                if n < 1e-9:
                    raise MocapError(f'{where}: zero bone direction')
                cur.direction = d / n
            elif tok[0] == 'length':
                (cur.length,) = _floats(tok[1:], 1, where)
                if cur.length < 0:
                    raise MocapError(f'{where}: negative bone length')
            elif tok[0] == 'axis':
                cur.axis = np.array(_floats(tok[1:], 3, where))
                cur.axis_order = _order(tok[4:], where)
            elif tok[0] == 'dof':
                cur.dof = [t.lower() for t in tok[1:]]
                bad = [t for t in cur.dof if t not in ('rx', 'ry', 'rz', 'l')]
                if bad:
                    raise MocapError(f'{where}: unsupported dof {bad[0]}')
        elif section == ':hierarchy':
            if tok[0] in ('begin', 'end'):
                continue
            hier.append((tok, where))
    if cur is not None:
        raise MocapError(f'{name}: bone {cur.name or "?"} has no end')
    for tok, where in hier:
        p = tok[0]
        if p not in sk.bones:
            raise MocapError(f'{where}: unknown bone {p} in hierarchy')
        for c in tok[1:]:
            if c not in sk.bones:
                raise MocapError(f'{where}: unknown bone {c} in hierarchy')
            if sk.bones[c].parent is not None:
                raise MocapError(f'{where}: bone {c} has two parents')
            sk.bones[c].parent = p
            sk.bones[p].children.append(c)
    unit = math.pi / 180 if sk.deg else 1.0
    for b in sk.bones.values():
        b.C = euler(b.axis_order, b.axis * unit)
    # Parents first (a breadth-first walk from the root); a cycle or an orphan is an error.
    sk.order, queue = [], ['root']
    while queue:
        b = queue.pop(0)
        sk.order.append(b)
        queue.extend(sk.bones[b].children)
    missing = set(sk.bones) - set(sk.order)
    if missing:
        raise MocapError(f'{name}: bones not reachable from the root: {", ".join(sorted(missing))}')
    return sk


def _order(tok, where):
    if not tok or sorted(tok[0].upper()) != ['X', 'Y', 'Z']:
        raise MocapError(f'{where}: axis order must be a permutation of XYZ')
    return tok[0].upper()


def parse_amc(text, sk, name='<amc>'):
    """Returns {bone: array (frames, len(dof))} in file units (angles as written)."""
    frames, cur, started, frame_no = [], None, False, 0
    deg = sk.deg
    for ln, raw in enumerate(text.splitlines(), 1):
        line = raw.split('#', 1)[0].strip()
        if not line:
            continue
        where = f'{name}:{ln}'
        if line.startswith(':'):
            u = line.upper()
            if u == ':DEGREES':
                deg = True
            elif u == ':RADIANS':
                deg = False
            started = True
            continue
        tok = line.split()
        if len(tok) == 1 and tok[0].isdigit():
            if frames and int(tok[0]) != frame_no + 1:
                raise MocapError(f'{where}: frame {tok[0]} follows frame {frame_no}')
            frame_no = int(tok[0])
            cur = {}
            frames.append(cur)
            started = True
            continue
        if not started:
            continue
        if cur is None:
            raise MocapError(f'{where}: bone values before the first frame number')
        b = tok[0]
        if b not in sk.bones:
            raise MocapError(f'{where}: unknown bone {b}')
        n = len(sk.bones[b].dof)
        if len(tok) - 1 != n:
            raise MocapError(f'{where}: {b} needs {n} values, got {len(tok) - 1}')
        cur[b] = _floats(tok[1:], n, where)
    if not frames:
        raise MocapError(f'{name}: no frames')
    out = {}
    for b in sk.order:
        n = len(sk.bones[b].dof)
        if n == 0:
            continue
        arr = np.empty((len(frames), n))
        for i, f in enumerate(frames):
            if b not in f:
                raise MocapError(f'{name}: frame {i + 1} has no values for {b}')
            arr[i] = f[b]
        out[b] = arr
    out['__deg__'] = deg
    return out


def forward(sk, motion, frame):
    """World rotations G (bone -> 3x3) and bone end positions (metres) for one frame.

    'root' maps to the root's rotation and position."""
    unit = math.pi / 180 if motion['__deg__'] else 1.0
    G, end = {}, {}
    for b in sk.order:
        bone = sk.bones[b]
        vals = motion[b][frame] if b in motion else []
        rot = np.eye(3)
        t = np.zeros(3)
        for ch, v in zip(bone.dof, vals):
            if ch[0] == 'r':
                rot = rot_axis(ch[1], v * unit) @ rot
            elif ch[0] == 't':
                t['xyz'.index(ch[1])] = v
        local = bone.C @ rot @ bone.C.T
        if b == 'root':
            G[b] = local
            end[b] = (sk.root_position + t) * sk.length_to_m
            continue
        p = bone.parent
        G[b] = G[p] @ local
        end[b] = end[p] + G[b] @ bone.direction * (bone.length * sk.length_to_m)
    return G, end
