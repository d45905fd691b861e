#!/usr/bin/python3
"""numpy must read what mvfit writes: keys, dtypes, shapes of a saved model.
Usage: check_written.py FILE.npz"""
import sys

import numpy as np

z = np.load(sys.argv[1])
n = z["v_template"].shape[0]
b = z["shapedirs"].shape[2]
expect = {
    "v_template": ((n, 3), "<f8"), "shapedirs": ((n, 3, b), "<f8"),
    "posedirs": ((n, 3, 207), "<f8"), "J_regressor": ((24, n), "<f8"),
    "weights": ((n, 24), "<f8"), "kintree_table": ((2, 24), "<i4"),
    "f": ((z["f"].shape[0], 3), "<i4"),
}
for k, (shape, dt) in expect.items():
    a = z[k]
    assert a.shape == shape, (k, a.shape, shape)
    assert a.dtype.str == dt, (k, a.dtype.str, dt)
assert np.allclose(z["weights"].sum(axis=1), 1.0)
assert z["kintree_table"][0][0] == -1 and list(z["kintree_table"][1]) == list(range(24))
names = z["landmark_names"]
assert names.dtype.kind == "U", names.dtype
assert list(names) == ["nose", "left_heel", "right_heel"], list(names)
assert list(z["landmark_vertices"]) == [0, n // 2, n - 1]
# smplx's own derivation of parents works on our file
parents = z["kintree_table"][0].astype(np.int64)
parents[0] = -1
assert all(0 <= p < 24 for p in parents[1:])
print("numpy read", sys.argv[1], "n =", n, "b =", b, "keys =", sorted(z.files))
