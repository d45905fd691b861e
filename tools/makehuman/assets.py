"""Readers for the MakeHuman / MPFB2 assets (CC0) that the converter uses.

Formats (as shipped in MPFB2 and in naver/anny's src/anny/data/mpfb2):
- 3dobjs/base.obj: Wavefront OBJ, decimetres, y up, the person facing +z, +x the
  person's left. Group "body" is the skin (quads); "helper-*" groups are clothes
  proxies, eyes, teeth, tongue; "joint-*" groups are small cubes whose vertex
  centroid is a joint position. Every group's vertices move with the targets.
- targets/**/*.target.gz: gzip text, one line "vertex dx dy dz" (decimetres)
  per vertex the target moves.
- rigs/standard/rig.<name>.json: bone -> {parent, head, tail, roll}; head and
  tail are {"strategy": "CUBE", "cube_name": group} (centroid of a joint cube),
  {"strategy": "MEAN", "vertex_indices": [...]} or {"strategy": "VERTEX", ...}.
- rigs/standard/weights.<name>.json: {"weights": {bone: [[vertex, w], ...]}}.
"""
import gzip
import json
import os

import numpy as np

DM_TO_M = 0.1  # MakeHuman works in decimetres


class BaseMesh:
    """The base mesh: all vertices (metres) and each group's faces and vertices."""

    def __init__(self, vertices, group_faces):
        self.vertices = vertices            # (V, 3) float64, metres
        self.group_faces = group_faces      # name -> list of faces (vertex index lists)

    def group_vertices(self, name):
        faces = self.group_faces[name]
        return np.unique(np.concatenate([np.asarray(f) for f in faces]))


def read_obj(path):
    verts, groups, group = [], {}, None
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if line.startswith("v "):
                verts.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("g "):
                group = line.split()[1]
                groups.setdefault(group, [])
            elif line.startswith("f "):
                if group is None:
                    raise ValueError(f"{path}: face before any group")
                groups[group].append([int(t.split("/")[0]) - 1 for t in line.split()[1:]])
    v = np.asarray(verts, dtype=np.float64) * DM_TO_M
    for name, faces in groups.items():
        for f in faces:
            if min(f) < 0 or max(f) >= len(v):
                raise ValueError(f"{path}: group {name} has a face with a vertex out of range")
    return BaseMesh(v, groups)


def read_target(path, num_vertices):
    """Dense (num_vertices, 3) displacement in metres."""
    d = np.zeros((num_vertices, 3))
    with gzip.open(path, "rb") as fh:
        text = fh.read().decode("ascii")
    flat = np.fromstring(text, dtype=np.float64, sep=" ")  # C parser; newlines are whitespace
    lines = text.count("\n") + (0 if text.endswith("\n") or not text else 1)
    if flat.size != 4 * lines:  # also catches a token fromstring could not parse
        raise ValueError(f"{path}: expected lines of 'vertex dx dy dz'")
    a = flat.reshape(-1, 4)
    idx = a[:, 0].astype(np.int64)
    if len(a) and (idx.min() < 0 or idx.max() >= num_vertices or np.any(a[:, 0] != idx)):
        raise ValueError(f"{path}: vertex index out of range or not an integer")
    if len(np.unique(idx)) != len(idx):
        raise ValueError(f"{path}: a vertex appears twice")
    d[idx] = a[:, 1:4] * DM_TO_M
    return d, len(a)


def read_json(path):
    with open(path, encoding="utf-8") as fh:
        return json.load(fh)


class Rig:
    """Bones in parent-first order with head/tail definitions and sparse weights."""

    def __init__(self, rig_json, weights_json, mesh):
        roots = [b for b, d in rig_json.items() if d["parent"] == ""]
        if len(roots) != 1:
            raise ValueError(f"rig: expected one root bone, got {roots}")
        self.names, self.parent = [], []

        def visit(bone, parent):
            self.names.append(bone)
            self.parent.append(parent)
            me = len(self.names) - 1
            for child in sorted(b for b, d in rig_json.items() if d["parent"] == bone):
                visit(child, me)

        visit(roots[0], -1)
        if len(self.names) != len(rig_json):
            raise ValueError("rig: bones not reachable from the root")
        self.index = {b: i for i, b in enumerate(self.names)}
        # Each head/tail is the mean of a vertex set: a (2 * bones, V) averaging matrix.
        nv = len(mesh.vertices)
        self.head_sets = [self._vertex_set(rig_json[b]["head"], mesh) for b in self.names]
        self.tail_sets = [self._vertex_set(rig_json[b]["tail"], mesh) for b in self.names]
        self.weights = np.zeros((nv, len(self.names)))
        for bone, pairs in weights_json["weights"].items():
            if bone not in self.index:
                raise ValueError(f"weights: unknown bone {bone}")
            for v, w in pairs:
                self.weights[int(v), self.index[bone]] = w

    @staticmethod
    def _vertex_set(spec, mesh):
        s = spec["strategy"]
        if s == "CUBE":
            return mesh.group_vertices(spec["cube_name"])
        if s == "MEAN":
            return np.asarray(spec["vertex_indices"], dtype=np.int64)
        if s == "VERTEX":
            return np.asarray([spec["vertex_index"]], dtype=np.int64)
        raise ValueError(f"rig: unknown strategy {s}")

    def heads(self, vertices):
        return np.stack([vertices[s].mean(0) for s in self.head_sets])

    def tails(self, vertices):
        return np.stack([vertices[s].mean(0) for s in self.tail_sets])


def asset_path(root, rel):
    p = os.path.join(root, rel)
    if not os.path.isfile(p):
        raise FileNotFoundError(f"missing input {rel} under {root} (run fetch_assets.sh)")
    return p
