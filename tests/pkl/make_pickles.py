#!/usr/bin/python3
"""Writes synthetic .pkl model files with the structure of the official SMPL,
SMPL-H and SMPL-X pickles, each beside an .npz of the same arrays, and
malformed pickles, for test_pkl.c. No official file is used or needed.

The official files were written by Python 2 (cPickle, protocol 2) with numpy
arrays, chumpy `Ch` objects and scipy `csc_matrix` objects. chumpy and scipy are
not installed here: stand-in classes with the same module and class names and
the same pickled state (chumpy's Ch.__getstate__: the instance __dict__ without
_parents and _cache; scipy's csc_matrix: its __dict__, data / indices / indptr /
_shape / maxprint / format) make byte-for-byte the same opcodes. Py2Pickler
writes strings as Python 2's str (BINSTRING); Python 3's pickler at protocol 2
writes bytes through _codecs.encode(..., 'latin1'), at protocol 4 with
SHORT_BINBYTES / STACK_GLOBAL / MEMOIZE / FRAME: all three are covered.

Usage: make_pickles.py OUT_DIR. Also writes malformed.txt: one line per bad
file, "file code needle", the error mvfit_model_load must give."""
import copy
import io
import os
import pickle
import struct
import sys
import types

import numpy as np

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
rng = np.random.default_rng(2015)


def module(name):
    m = types.ModuleType(name)
    sys.modules[name] = m
    return m


class Ch(object):
    """chumpy.ch.Ch as it pickles: __new__ sets these attributes (ch.py)."""

    def __init__(self, x):
        self.__dict__.update(_dirty_vars=set(["x"]), _itr=None, _parents={}, _make_dense=False,
                             _make_sparse=False, _depends_on_deps={},
                             _cache={"r": None, "drs": {}}, x=np.asarray(x, np.float64))

    def __getstate__(self):  # chumpy's: drop the unpicklable weak dictionaries
        result = copy.copy(self.__dict__)
        del result["_parents"]
        del result["_cache"]
        return result


Ch.__module__, Ch.__qualname__ = "chumpy.ch", "Ch"
module("chumpy")
module("chumpy.ch").Ch = Ch


def csc_class(mod):
    class csc_matrix(object):
        def __init__(self, dense, old_scipy):
            cols = [np.nonzero(dense[:, c])[0] for c in range(dense.shape[1])]
            d = {"data": np.concatenate([dense[r, c] for c, r in enumerate(cols)]),
                 "indices": np.concatenate(cols).astype(np.int32),
                 "indptr": np.concatenate([[0], np.cumsum([len(r) for r in cols])]).astype(np.int32),
                 "maxprint": 50, "format": "csc"}
            d["shape" if old_scipy else "_shape"] = dense.shape
            self.__dict__.update(d)

    csc_matrix.__module__, csc_matrix.__qualname__ = mod, "csc_matrix"
    module(mod).csc_matrix = csc_matrix
    return csc_matrix


module("scipy")
module("scipy.sparse")
CscOld, CscNew = csc_class("scipy.sparse.csc"), csc_class("scipy.sparse._csc")


class Py2Pickler(pickle._Pickler):
    """Python 2's cPickle at protocol 2: str and bytes are BINSTRING."""
    dispatch = pickle._Pickler.dispatch.copy()

    def save_py2_str(self, obj):
        b = obj.encode("latin1") if isinstance(obj, str) else obj
        if len(b) < 256:
            self.write(pickle.SHORT_BINSTRING + bytes([len(b)]) + b)
        else:
            self.write(pickle.BINSTRING + struct.pack("<i", len(b)) + b)
        self.memoize(obj)

    dispatch[str] = save_py2_str
    dispatch[bytes] = save_py2_str
    # Booleans as protocol 2's NEWTRUE / NEWFALSE at every protocol (protocol 1
    # writes them as the text opcode INT, which mvfit does not read).
    dispatch[bool] = lambda self, obj: self.write(pickle.NEWTRUE if obj else pickle.NEWFALSE)


def dump(path, obj, style, edit=lambda b: b):
    with open(os.path.join(out, path), "wb") as f:
        if style in ("py2", "py2-protocol1"):
            b = io.BytesIO()
            Py2Pickler(b, protocol=2 if style == "py2" else 1).dump(obj)
            f.write(edit(b.getvalue()))
        else:
            pickle.dump(obj, f, protocol=style)
    with open(os.path.join(out, path), "rb") as f:  # a valid pickle, as smplx would load it
        back = pickle.load(f, encoding="latin1")
    assert sorted(back) == sorted(obj) and np.array_equal(back["v_template"], obj["v_template"])


# ---- models: smplx's trees ----
BODY = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19]
SMPL = BODY + [20, 21]


def hand(wrist, first):
    return [p for f in range(5) for p in (wrist, first + 3 * f, first + 3 * f + 1)]


SMPLH = BODY + hand(20, 22) + hand(21, 37)
SMPLX = BODY + [15, 15, 15] + hand(20, 25) + hand(21, 40)


def arrays(parents, n, b):
    """Dense arrays of a model, as the .npz gets them (J_regressor sparse-ish)."""
    nj = len(parents)
    jr = rng.uniform(0, 1, (nj, n)) * (rng.uniform(0, 1, (nj, n)) < 0.2)
    jr[:, 0] += 0.01  # every row has a non-zero
    w = rng.uniform(0.01, 1, (n, nj)) ** 6
    kt = np.array([parents, list(range(nj))], dtype=np.int64)
    kt[0, 0] = 4294967295
    return {"v_template": rng.uniform(-0.8, 0.8, (n, 3)),
            "shapedirs": 0.01 * rng.uniform(-1, 1, (n, 3, b)),
            "posedirs": 0.001 * rng.uniform(-1, 1, (n, 3, 9 * (nj - 1))),
            "J_regressor": jr / jr.sum(axis=1, keepdims=True),
            "weights": w / w.sum(axis=1, keepdims=True),
            "kintree_table": kt,
            "f": rng.integers(0, n, (2 * n, 3)).astype(np.uint32)}


def official(a, csc, old_scipy, fortran=False):
    """The dict an official .pkl holds for arrays `a`: shapedirs as a Ch, a
    sparse J_regressor (and prior), and the files' other members."""
    f = np.asfortranarray if fortran else (lambda x: x)
    n = len(a["v_template"])
    nj = a["J_regressor"].shape[0]
    return {"J_regressor_prior": csc(a["J_regressor"], old_scipy), "f": a["f"],
            "J_regressor": csc(a["J_regressor"], old_scipy), "kintree_table": a["kintree_table"],
            "J": a["J_regressor"] @ a["v_template"], "weights_prior": a["weights"].copy(),
            "weights": f(a["weights"]), "vert_sym_idxs": np.arange(n)[::-1].copy(),
            "posedirs": f(a["posedirs"]),
            "pose_training_info": {"nPoses": 1786, "lambda": np.float64(0.5), "nSubjects": 20},
            "bs_style": "lbs", "v_template": f(a["v_template"]), "shapedirs": Ch(f(a["shapedirs"])),
            "bs_type": "lrotmin", "joint_count": np.int32(nj)}


def write(name, a, pkl, style):
    np.savez(os.path.join(out, name + ".npz"), **a)
    dump(name + ".pkl", pkl, style)


# SMPL (24 joints, 10 betas) as Python 2 wrote it; the same at protocols 2 (py3) and 4.
smpl = arrays(SMPL, 300, 10)
write("smpl", smpl, official(smpl, CscOld, True), "py2")
dump("smpl_p2.pkl", official(smpl, CscNew, False), 2)
dump("smpl_p4.pkl", official(smpl, CscNew, False), 4)
dump("smpl_fortran.pkl", official(smpl, CscOld, True, fortran=True), "py2")
# Big-endian arrays.
big = official(smpl, CscOld, True)
big.update(v_template=smpl["v_template"].astype(">f8"), f=smpl["f"].astype(">u4"),
           shapedirs=Ch(smpl["shapedirs"].astype(">f8")))
dump("smpl_bigendian.pkl", big, "py2")
# numpy 2's module name for _reconstruct (aliased here for the load-back check under numpy 1).
if "numpy._core.multiarray" not in sys.modules:
    module("numpy._core")
    sys.modules["numpy._core.multiarray"] = np.core.multiarray
dump("smpl_numpy2.pkl", official(smpl, CscOld, True), "py2",
     lambda b: b.replace(b"cnumpy.core.multiarray\n_reconstruct\n", b"cnumpy._core.multiarray\n_reconstruct\n"))
# Protocol 1's objects (Ch through copy_reg._reconstructor, tuples by MARK) after a PROTO 2.
dump("smpl_reconstructor.pkl", official(smpl, CscOld, True), "py2-protocol1", lambda b: b"\x80\x02" + b)
# float32 arrays (chumpy's x stays float64, as Ch makes it).
smpl32 = {k: (v.astype(np.float32) if v.dtype == np.float64 else v) for k, v in smpl.items()}
write("smpl32", smpl32, official(smpl32, CscOld, True), 4)

# SMPL-H (52 joints, 16 betas, hand PCA).
smplh = arrays(SMPLH, 320, 16)
h = official(smplh, CscOld, True)
h.update(hands_componentsl=rng.normal(size=(45, 45)), hands_componentsr=rng.normal(size=(45, 45)),
         hands_meanl=rng.normal(size=45), hands_meanr=rng.normal(size=45))
write("smplh", smplh, h, "py2")

# SMPL-X (55 joints, 300 shape + 100 expression columns, landmark embedding).
smplx = arrays(SMPLX, 400, 400)
smplx["lmk_faces_idx"] = rng.integers(0, 800, 51).astype(np.int64)
bary = rng.uniform(0, 1, (51, 3))
smplx["lmk_bary_coords"] = bary / bary.sum(axis=1, keepdims=True)  # barycentric: rows sum to 1
smplx["dynamic_lmk_faces_idx"] = rng.integers(0, 800, (79, 17))
dyn = rng.uniform(0, 1, (79, 17, 3))
smplx["dynamic_lmk_bary_coords"] = dyn / dyn.sum(axis=2, keepdims=True)
x = official(smplx, CscNew, False)
x["shapedirs"] = smplx["shapedirs"]  # a plain array in SMPL-X's files
x.update({k: smplx[k] for k in ("lmk_faces_idx", "lmk_bary_coords", "dynamic_lmk_faces_idx",
                                "dynamic_lmk_bary_coords")})
x.update(joint2num=np.array({"pelvis": 0}, dtype=object), part2num={"global": 0},
         hands_componentsl=rng.normal(size=(45, 45)), hands_meanl=rng.normal(size=45),
         vt=rng.uniform(0, 1, (500, 2)), ft=rng.integers(0, 500, (800, 3)))
write("smplx", smplx, x, 4)

# ---- malformed ----
bad = []


def malformed(name, data, code, needle):
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)
    bad.append("%s %s %s" % (name, code, needle))


tiny = arrays([-1, 0], 4, 2)
tiny_pkl = official(tiny, CscOld, True)
buf = io.BytesIO()
Py2Pickler(buf, protocol=2).dump(tiny_pkl)
tiny_bytes = buf.getvalue()
with open(os.path.join(out, "tiny.pkl"), "wb") as f:  # every prefix is cut short
    f.write(tiny_bytes)
np.savez(os.path.join(out, "tiny.npz"), **tiny)
dump("tiny_p4.pkl", tiny_pkl, 4)


class Call(object):
    def __init__(self, f, *args):
        self.f, self.args = f, args

    def __reduce__(self):
        return (self.f, self.args)


marker = os.path.join(out, "PWNED")
malformed("os_system.pkl", pickle.dumps({"v_template": Call(os.system, "touch " + marker)}, protocol=2),
          "MVFIT_EFORMAT", "global 'posix.system' is refused")
malformed("os_system_p0.pkl", b"\x80\x02cos\nsystem\n(S'touch " + marker.encode() + b"'\ntR.",
          "MVFIT_EFORMAT", "global 'os.system' is refused")
malformed("eval_p4.pkl", pickle.dumps(Call(eval, "1"), protocol=4), "MVFIT_EFORMAT",
          "global 'builtins.eval' is refused")
malformed("call_ndarray.pkl", pickle.dumps(Call(np.ndarray, (2,)), protocol=2), "MVFIT_EFORMAT",
          "'ndarray' cannot be called")
malformed("unknown_opcode.pkl", tiny_bytes[:2] + b"\xff" + tiny_bytes[2:], "MVFIT_EFORMAT",
          "offset 2 (opcode 0xff): unknown opcode")
malformed("text_opcode.pkl", b"\x80\x02I1\n.", "MVFIT_EFORMAT", "INT (text protocol 0)")
malformed("inst_opcode.pkl", b"\x80\x02(ichumpy.ch\nCh\n.", "MVFIT_EFORMAT", "INST")
malformed("protocol5.pkl", pickle.dumps({}, protocol=5), "MVFIT_EFORMAT", "protocol 5 is not supported")
malformed("memo.pkl", b"\x80\x02}q\x00h\x05.", "MVFIT_EFORMAT", "memo index 5 was never stored")
malformed("nested.pkl", b"\x80\x02" + b"]" * 150 + b"a" * 149 + b".", "MVFIT_EFORMAT",
          "nested deeper than 100")
malformed("marks.pkl", b"\x80\x02" + b"(" * 300, "MVFIT_EFORMAT", "more than 256 nested MARKs")
malformed("self.pkl", b"\x80\x02]q\x00h\x00a.", "MVFIT_EFORMAT", "a container holds itself")
malformed("huge_length.pkl", b"\x80\x04\x8e" + struct.pack("<Q", 1 << 62) + b"ab.", "MVFIT_ETRUNCATED",
          "needs 4611686018427387904 bytes, the file has 3 left")
malformed("trailing.pkl", tiny_bytes + b"\x00", "MVFIT_EFORMAT", "1 bytes after STOP")
malformed("list_root.pkl", pickle.dumps([1, 2], protocol=2), "MVFIT_EFORMAT", "holds a list, not a dict")
malformed("empty_stack.pkl", b"\x80\x02a.", "MVFIT_EFORMAT", "stack underflow")


def edited(name, style, code, needle, drop=(), **changes):
    d = dict(tiny_pkl)
    d.update(changes)
    for k in drop:
        del d[k]
    b = io.BytesIO()
    (Py2Pickler(b, protocol=2) if style == "py2" else pickle.Pickler(b, protocol=style)).dump(d)
    malformed(name, b.getvalue(), code, needle)


edited("shape_vt.pkl", "py2", "MVFIT_ESHAPE", "'v_template' must have shape (N, 3)",
       v_template=np.zeros((4, 2)))
edited("shape_jr.pkl", 4, "MVFIT_ESHAPE", "csc_matrix of shape (2, 5)",
       J_regressor=CscNew(np.ones((2, 5)) / 5, False))
no_x = Ch(np.zeros((4, 3, 2)))
del no_x.__dict__["x"]
edited("ch_no_x.pkl", "py2", "MVFIT_EMISSING", "a chumpy Ch without its array 'x'", shapedirs=no_x)
edited("object_array.pkl", 4, "MVFIT_ESHAPE", "a numpy array of Python objects",
       f=np.array([None] * 3, dtype=object))
edited("list_member.pkl", 2, "MVFIT_ESHAPE", "key 'weights' is a list",
       weights=[[0.5, 0.5]] * 4)
edited("missing_weights.pkl", 2, "MVFIT_EMISSING", "required key 'weights' is missing", drop=["weights"])
edited("sparse_weights.pkl", 2, "MVFIT_ESHAPE", "only J_regressor may be sparse",
       weights=CscNew(np.full((4, 2), 0.5), False))
edited("nan.pkl", "py2", "MVFIT_ENONFINITE", "v_template",
       v_template=np.full((4, 3), np.nan))


class Rebuilt(object):
    """An object pickled as numpy pickles an array: REDUCE, then BUILD with `state`."""

    def __init__(self, state):
        self.state = state

    def __reduce__(self):
        return (np.core.multiarray._reconstruct, (np.ndarray, (0,), b"b"), self.state)


edited("short_data.pkl", 4, "MVFIT_ESHAPE", "has 8 bytes, shape (3, 3) of '<f8' needs 72",
       f=Rebuilt((1, (3, 3), np.dtype("f8"), False, b"\0" * 8)))
edited("struct_dtype.pkl", 4, "MVFIT_EFORMAT", "numpy dtype 'V16' is not supported",
       f=np.zeros(2, dtype=[("a", "f8"), ("b", "f8")]))

with open(os.path.join(out, "malformed.txt"), "w") as f:
    f.write("\n".join(bad) + "\n")
