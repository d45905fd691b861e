"""Biovision BVH reader and forward kinematics (CMU takes in a BVH conversion).

The format: ``HIERARCHY`` then ``ROOT name { OFFSET x y z  CHANNELS n ch...  JOINT ... }``
(``End Site { OFFSET ... }`` closes a chain), then ``MOTION``, ``Frames: N``, ``Frame Time: t``
and N lines of the channels' values in hierarchy order. A joint's OFFSET is its position in
its parent's frame; its rotation channels, in the order listed, are intrinsic rotations
(``Zrotation Yrotation Xrotation``: L = Rz Ry Rx, degrees), so the world frame of joint j is
W_j = W_parent L_j and its position p_j = p_parent + W_parent (offset_j + t_j), t_j its
position channels (the root's, usually).

Malformed input (unknown keywords or channels, unbalanced braces, a wrong value count, NaN,
fewer or more frame lines than ``Frames:``) raises ``asfamc.MocapError`` naming file and line.
"""
import math

import numpy as np

from asfamc import MocapError

CHANNELS = ('Xposition', 'Yposition', 'Zposition', 'Xrotation', 'Yrotation', 'Zrotation')


class Joint:
    def __init__(self, name, parent):
        self.name = name
        self.parent = parent     # index, -1 for the root
        self.offset = np.zeros(3)
        self.channels = []       # e.g. ['Zrotation', 'Yrotation', 'Xrotation']
        self.first = 0           # index of its first value on a frame line


class Motion:
    """A parsed BVH: joints parents-first, values (frames x channels), seconds per frame."""

    def __init__(self):
        self.joints = []
        self.index = {}
        self.values = None
        self.frame_time = 0.0

    def fps(self):
        return 1.0 / self.frame_time


def _numbers(tok, n, where):
    if len(tok) != n:
        raise MocapError(f'{where}: expected {n} numbers, got {len(tok)}')
    try:
        vals = [float(t) for t in tok]
    except ValueError:
        raise MocapError(f'{where}: not a number in {" ".join(tok)!r}') from None
    if not all(math.isfinite(v) for v in vals):
        raise MocapError(f'{where}: NaN or Inf')
    return vals


def parse_bvh(text, name='<bvh>'):
    m = Motion()
    lines = text.splitlines()
    stack = []          # joint index per open brace (None: an End Site)
    pending = None      # the joint (or None for End Site) whose '{' comes next
    nch, ln = 0, 0
    for ln, raw in enumerate(lines, 1):
        tok = raw.split()
        if not tok:
            continue
        where = f'{name}:{ln}'
        key = tok[0]
        if ln == 1 or key == 'HIERARCHY':
            if key != 'HIERARCHY':
                raise MocapError(f'{where}: expected HIERARCHY')
            continue
        if key in ('ROOT', 'JOINT'):
            if len(tok) != 2:
                raise MocapError(f'{where}: {key} needs one name')
            if (key == 'ROOT') != (not stack) or (stack and stack[-1] is None):
                raise MocapError(f'{where}: {key} {tok[1]} in the wrong place')
            if tok[1] in m.index:
                raise MocapError(f'{where}: joint {tok[1]} defined twice')
            j = Joint(tok[1], stack[-1] if stack else -1)
            m.index[j.name] = len(m.joints)
            m.joints.append(j)
            pending = len(m.joints) - 1
        elif key == 'End':
            if not stack or stack[-1] is None:
                raise MocapError(f'{where}: End Site outside a joint')
            pending = None
        elif key == '{':
            stack.append(pending)
            pending = 'used'
        elif key == '}':
            if not stack:
                raise MocapError(f'{where}: unbalanced }}')
            stack.pop()
        elif key == 'OFFSET':
            if not stack:
                raise MocapError(f'{where}: OFFSET outside a joint')
            if stack[-1] is not None:
                m.joints[stack[-1]].offset = np.array(_numbers(tok[1:], 3, where))
            else:
                _numbers(tok[1:], 3, where)
        elif key == 'CHANNELS':
            if not stack or stack[-1] is None:
                raise MocapError(f'{where}: CHANNELS outside a joint')
            (n,) = _numbers(tok[1:2], 1, where)
            chans = tok[2:]
            if n != len(chans) or n != int(n):
                raise MocapError(f'{where}: CHANNELS {tok[1]} lists {len(chans)} channels')
            bad = [c for c in chans if c not in CHANNELS]
            if bad:
                raise MocapError(f'{where}: unknown channel {bad[0]}')
            j = m.joints[stack[-1]]
            j.channels, j.first = chans, nch
            nch += len(chans)
        elif key == 'MOTION':
            if stack or not m.joints:
                raise MocapError(f'{where}: MOTION before the hierarchy is closed')
            break
        else:
            raise MocapError(f'{where}: unknown keyword {key}')
    else:
        raise MocapError(f'{name}: no MOTION section')
    rest = [(i, l) for i, l in enumerate(lines[ln:], ln + 1) if l.strip()]
    if len(rest) < 2 or not rest[0][1].strip().startswith('Frames:') \
            or not rest[1][1].strip().startswith('Frame Time:'):
        raise MocapError(f'{name}:{ln + 1}: expected "Frames:" and "Frame Time:" after MOTION')
    (nf,) = _numbers(rest[0][1].split()[1:], 1, f'{name}:{rest[0][0]}')
    (m.frame_time,) = _numbers(rest[1][1].split()[2:], 1, f'{name}:{rest[1][0]}')
    if nf < 1 or nf != int(nf):
        raise MocapError(f'{name}:{rest[0][0]}: no frames')
    if m.frame_time <= 0:
        raise MocapError(f'{name}:{rest[1][0]}: frame time must be > 0')
    body = rest[2:]
    if len(body) != int(nf):
        raise MocapError(f'{name}: Frames: says {int(nf)}, the file has {len(body)} frame lines')
    m.values = np.empty((int(nf), nch))
    for f, (i, l) in enumerate(body):
        m.values[f] = _numbers(l.split(), nch, f'{name}:{i}')
    return m


def _rot(axis, ang):
    """Batched rotations about one axis: (N,) radians -> (N, 3, 3)."""
    c, s = np.cos(ang), np.sin(ang)
    R = np.zeros(ang.shape + (3, 3))
    a, b = {'X': (1, 2), 'Y': (2, 0), 'Z': (0, 1)}[axis]
    k = 3 - a - b
    R[:, k, k] = 1
    R[:, a, a], R[:, a, b], R[:, b, a], R[:, b, b] = c, -s, s, c
    return R


def forward(m, frames=None):
    """World rotations W (J, N, 3, 3) and positions P (J, N, 3), file units, for the frames
    (an index array; all by default)."""
    vals = m.values if frames is None else m.values[frames]
    n = len(vals)
    W = np.empty((len(m.joints), n, 3, 3))
    P = np.empty((len(m.joints), n, 3))
    for j, jt in enumerate(m.joints):
        L = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
        t = np.zeros((n, 3))
        for c, ch in enumerate(jt.channels):
            v = vals[:, jt.first + c]
            if ch.endswith('position'):
                t[:, 'XYZ'.index(ch[0])] = v
            else:
                L = L @ _rot(ch[0], np.radians(v))  # intrinsic: listed order, right-multiplied
        off = jt.offset + t
        if jt.parent < 0:
            W[j], P[j] = L, off
        else:
            W[j] = W[jt.parent] @ L
            P[j] = P[jt.parent] + np.einsum('nab,nb->na', W[jt.parent], off)
    return W, P
