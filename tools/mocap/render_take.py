#!/usr/bin/env python3
"""Draws retargeted frames on the model next to CMU's own skeleton, to look at:

  python3 tools/mocap/render_take.py MODEL.npz SUBJECTS_DIR TAKE OUT.png [FRAME ...]

MODEL.npz: `mvfit model export`; TAKE e.g. 02_06; FRAMEs at 120 frames/s (default: five
spread over the take). Each frame is a column: front view (looking along -z) above a side
view (looking along +x); the model's skinned mesh as grey points, CMU's bones in red
(shifted to the model's pelvis). numpy only (a minimal PNG writer)."""
import os
import struct
import sys
import zlib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import asfamc  # noqa: E402
import retarget  # noqa: E402

PX, SIZE = 260, 2.3  # pixels per cell side, metres per cell side


def write_png(path, img):
    h, w, _ = img.shape
    raw = b''.join(b'\x00' + img[y].tobytes() for y in range(h))

    def chunk(t, d):
        return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
    png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0))
    open(path, 'wb').write(png + chunk(b'IDAT', zlib.compress(raw, 6)) + chunk(b'IEND', b''))


def skin(m, pose, J):
    X, G = retarget.smpl_fk(pose, J)
    V = m['v_template']
    out = np.zeros_like(V)
    for k in range(24):
        out += m['weights'][:, k:k + 1] * ((V - J[k]) @ G[k].T + X[k])
    return out, X


def draw(img, ox, oy, pts, axes, color, depth_axis, radius=1):
    u = ((pts[:, axes[0]] * axes[2] + SIZE / 2) / SIZE * PX).astype(int) + ox
    v = ((SIZE - 0.1 - pts[:, 1]) / SIZE * PX).astype(int) + oy
    shade = np.clip(0.55 + 2.0 * pts[:, depth_axis] * axes[3], 0.25, 1.0)
    for a, b, s in zip(u, v, shade):
        img[max(b - radius, 0):b + radius + 1, max(a - radius, 0):a + radius + 1] = (np.array(color) * s).astype(np.uint8)


def line(img, ox, oy, p, q, axes, color):
    for t in np.linspace(0, 1, 40):
        draw(img, ox, oy, (p + t * (q - p))[None], axes, color, 2, radius=1)


def main():
    model_npz, src, take, out = sys.argv[1:5]
    m = np.load(model_npz)
    J = m['J_regressor'] @ m['v_template']
    subj = take.split('_')[0]
    sk = asfamc.parse_asf(open(os.path.join(src, subj, subj + '.asf'), encoding='latin-1').read())
    mo = asfamc.parse_amc(open(os.path.join(src, subj, take + '.amc'), encoding='latin-1').read(), sk)
    n = len(mo['root'])
    frames = [int(f) for f in sys.argv[5:]] or list(np.linspace(0, n - 1, 5).astype(int))
    rt = retarget.Retargeter(sk, J)
    img = np.full((2 * PX, PX * len(frames), 3), 255, np.uint8)
    for c, f in enumerate(frames):
        G, ends = asfamc.forward(sk, mo, f)
        pose, root = rt.frame(G, ends)
        pose[:3] = 0  # the model and the skeleton both shown without the global rotation...
        R0 = G['root']
        V, X = skin(m, pose, J)
        for row, axes in enumerate([(0, 1, -1, 1), (2, 1, 1, -1)]):  # front, side
            ox, oy = c * PX, row * PX
            draw(img, ox, oy, V - J[0] + [0, 1.0, 0], axes, (150, 150, 150), 2 if row == 0 else 0)
            for b in sk.order:  # ...so CMU's bones get the root's inverse rotation
                if b == 'root':
                    continue
                p = sk.bones[b].parent
                a_, b_ = [R0.T @ (ends[x] - ends['root']) + [0, 1.0, 0] for x in (p, b)]
                line(img, ox, oy, a_ + [0.0, 0, 0], b_, axes, (220, 30, 30))
    write_png(out, img)
    print(f'wrote {out}: frames {frames} of {n}')


if __name__ == '__main__':
    main()
