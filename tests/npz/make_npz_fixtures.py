#!/usr/bin/python3
"""Writes .npz files with numpy itself, so test_npz checks the reader against
what numpy really produces: every dtype we read (both byte orders), Fortran
order, .npy versions 1/2/3, deflated members, and malformed members.
Usage: make_npz_fixtures.py OUT_DIR"""
import io
import os
import sys
import zipfile

import numpy as np
from numpy.lib import format as npf

out = sys.argv[1]
os.makedirs(out, exist_ok=True)

zoo = {
    "f4": (np.arange(6, dtype="<f4").reshape(2, 3) * 0.5),
    "f8be": (np.arange(6).reshape(2, 3) - 2.5).astype(">f8"),
    "f4be": np.array([1.25, -3.5], dtype=">f4"),
    "i1": np.array([-128, 127, 0], dtype="i1"),
    "i2be": np.array([-2, 300], dtype=">i2"),
    "i4": np.array([[-7, 8], [2147483647, -2147483648]], dtype="<i4"),
    "i8": np.array([-(2**40), 2**40 + 1], dtype="<i8"),
    "i8be": np.array([-5, 6], dtype=">i8"),
    "u1": np.array([0, 255], dtype="u1"),
    "u2": np.array([65535], dtype="<u2"),
    "u4": np.array([4294967295, 1], dtype="<u4"),
    "u8be": np.array([2**33], dtype=">u8"),
    "b1": np.array([True, False, True]),
    "fortran": np.asfortranarray(np.arange(24, dtype="<f8").reshape(2, 3, 4)),
    "fortran_i4be": np.asfortranarray(np.arange(6, dtype=">i4").reshape(3, 2)),
    "uni": np.array(["nose", "left_big_toe", "\u00e9\u2713"]),
    "uni_be": np.array(["ab", "c"], dtype=">U2"),
    "bytes": np.array([b"ab", b"c"]),
    "uni_fortran": np.asfortranarray(np.array([["a", "bb"], ["ccc", "d"]])),
    "scalar": np.array(3.5),
    "empty": np.zeros((0, 3)),
}
np.savez(os.path.join(out, "dtypes.npz"), **zoo)
np.savez_compressed(os.path.join(out, "dtypes_deflated.npz"), **zoo)


def npy_bytes(arr, version=None, allow_pickle=False):
    b = io.BytesIO()
    npf.write_array(b, arr, version=version, allow_pickle=allow_pickle)
    return b.getvalue()


def write_zip(name, members, compression=zipfile.ZIP_STORED):
    with zipfile.ZipFile(os.path.join(out, name), "w", compression) as z:
        for k, v in members.items():
            z.writestr(k, v)


a = np.arange(12, dtype="<f8").reshape(3, 4)
write_zip("versions.npz", {"v1.npy": npy_bytes(a, (1, 0)), "v2.npy": npy_bytes(a, (2, 0)),
                           "v3.npy": npy_bytes(a, (3, 0)), "notes.txt": b"ignored"})
write_zip("complex.npz", {"c.npy": npy_bytes(np.array([1 + 2j]))})
write_zip("object.npz", {"o.npy": npy_bytes(np.array([{"a": 1}], dtype=object), allow_pickle=True)})
write_zip("structured.npz", {"s.npy": npy_bytes(np.zeros(2, dtype=[("x", "<f4"), ("y", "<i4")]))})
write_zip("bad_magic.npz", {"x.npy": b"hello, this is not an npy array"})
good = npy_bytes(a)
write_zip("bad_dict.npz", {"x.npy": good[:10] + good[10:].replace(b"'shape'", b"'shap3'", 1)})
write_zip("bad_version.npz", {"x.npy": good[:6] + b"\x07\x00" + good[8:]})
write_zip("short_member.npz", {"x.npy": good[:-9]})
write_zip("short_header.npz", {"x.npy": good[:40]})
write_zip("trailing.npz", {"x.npy": good + b"\x00" * 8})
write_zip("no_npy.npz", {"readme.txt": b"a zip without arrays"})
with open(os.path.join(out, "text.npz"), "w") as f:
    f.write("v_template = [[0, 0, 0]]\n")
print("fixtures written to", out)
