"""Writers of build.py's outputs: take files, the embedded prior's C++ source, the limit
table, and the limit report. Constants chosen here are explained in tools/mocap/README.md."""
import numpy as np

import prior
import retarget

# Added to every covariance's diagonal: no axis gets a standard deviation below 0.05 rad
# (3 degrees). CMU's skeleton has fewer degrees of freedom than SMPL (1-dof knees, elbows,
# toes; 2-dof collars, hands), so without a floor those axes would be held at exactly the
# data's value, which another body, the retargeting and a real detector do not match.
VAR_FLOOR = 0.05 ** 2

# Where the data carry no information the hand-tuned prior's spread stays: axes the CMU
# skeleton lacks or that its takes hold still (standard deviation below LOCKED_SD: knee and
# toe side axes, the hands) and the collars, which CMU's subjects 01-03 barely move (subject
# 02's clavicles are exactly 0) while real shoulders shrug. Standard deviations (rad) of
# src/core/fit/builtin_prior.cpp, joints 1..23 x (x, y, z).
LOCKED_SD = 0.03
LOCKED_JOINTS = (13, 14)
HANDTUNED_SD = [0.8, 0.3, 0.4, 0.8, 0.3, 0.4, 0.35, 0.2, 0.2, 0.9, 0.08, 0.06, 0.9, 0.08, 0.06,
                0.35, 0.2, 0.2, 0.35, 0.12, 0.2, 0.35, 0.12, 0.2, 0.35, 0.2, 0.2, 0.15, 0.1, 0.1,
                0.15, 0.1, 0.1, 0.35, 0.4, 0.25, 0.1, 0.15, 0.2, 0.1, 0.15, 0.2, 0.3, 0.4, 0.25,
                0.4, 0.8, 0.8, 0.4, 0.8, 0.8, 0.3, 0.9, 0.08, 0.3, 0.9, 0.08, 0.3, 0.3, 0.4,
                0.3, 0.3, 0.4, 0.15, 0.15, 0.15, 0.15, 0.15, 0.15]


def variance_floor(X):
    """Per-axis variance added to every covariance: VAR_FLOOR, or the hand-tuned variance
    on the axes the data leave undetermined."""
    floor = np.full(69, VAR_FLOOR)
    locked = np.nanstd(X, 0) < LOCKED_SD  # NaN: a source that does not observe the axis
    for j in LOCKED_JOINTS:
        locked[3 * (j - 1):3 * j] = True
    floor[locked] = np.maximum(floor[locked], np.square(HANDTUNED_SD)[locked])
    return floor, locked


# Limits: the data's 0.1 to 99.9 % quantile range (mirrored training poses; beyond it are
# capture glitches) widened by 0.15 rad (~9 degrees: subject-to-subject variation, motions
# not captured), capped at +-3 rad (axis-angle components stay below pi: no wrap-around).
QUANTILE, MARGIN_ABS, MARGIN_REL, CAP = 0.001, 0.15, 0.0, 3.0
# Training frames with an ankle or toe rotation above this (rad) are capture glitches and
# dropped: in 01_12 the left foot is flipped by ~160 degrees for 298 frames.
GLITCH_FOOT = 1.6


def glitch_free(P):
    """Mask of frames (N x 72 poses) without a flipped foot."""
    ang = np.linalg.norm(P.reshape(-1, 24, 3)[:, [7, 8, 10, 11]], axis=2)
    return (ang < GLITCH_FOOT).all(1)
# Hinges bend one way: knee flexion (+x) never below -0.2 (a hyperextension of ~10 degrees;
# the data reach -0.13), the elbows' flexion axis (left -y, right +y) never past 0.1 the
# other way.
HINGES = {3 * (4 - 1): (-0.2, None), 3 * (5 - 1): (-0.2, None),
          3 * (18 - 1) + 1: (None, 0.1), 3 * (19 - 1) + 1: (-0.1, None)}

# The hand-written table the learned limits replace (joint_limits.cpp before), for the report.
OLD_LIMITS = {
    1: ((-2.5, -0.8, -0.6), (0.9, 0.8, 1.4)), 2: ((-2.5, -0.8, -1.4), (0.9, 0.8, 0.6)),
    3: ((-0.5, -0.6, -0.5), (1.0, 0.6, 0.5)), 4: ((-0.1, -0.3, -0.2), (2.7, 0.3, 0.2)),
    5: ((-0.1, -0.3, -0.2), (2.7, 0.3, 0.2)), 6: ((-0.5, -0.6, -0.5), (1.0, 0.6, 0.5)),
    7: ((-0.8, -0.5, -0.6), (1.0, 0.5, 0.6)), 8: ((-0.8, -0.5, -0.6), (1.0, 0.5, 0.6)),
    9: ((-0.5, -0.6, -0.5), (1.0, 0.6, 0.5)), 10: ((-0.6, -0.3, -0.3), (0.6, 0.3, 0.3)),
    11: ((-0.6, -0.3, -0.3), (0.6, 0.3, 0.3)), 12: ((-0.7, -0.9, -0.6), (0.9, 0.9, 0.6)),
    13: ((-0.4, -0.5, -0.4), (0.4, 0.5, 0.6)), 14: ((-0.4, -0.5, -0.6), (0.4, 0.5, 0.4)),
    15: ((-0.6, -0.9, -0.5), (0.7, 0.9, 0.5)), 16: ((-1.6, -2.2, -1.8), (1.6, 1.0, 1.8)),
    17: ((-1.6, -1.0, -1.8), (1.6, 2.2, 1.8)), 18: ((-1.2, -2.7, -0.3), (1.2, 0.1, 0.3)),
    19: ((-1.2, -0.1, -0.3), (1.2, 2.7, 0.3)), 20: ((-0.9, -0.7, -1.1), (0.9, 0.7, 1.1)),
    21: ((-0.9, -0.7, -1.1), (0.9, 0.7, 1.1)), 22: ((-0.6, -0.6, -0.6), (0.6, 0.6, 0.6)),
    23: ((-0.6, -0.6, -0.6), (0.6, 0.6, 0.6))}


def write_takes(path, takes):
    """takes: {name: (poses N x 72, trans N x 3, fps)} -> one .npz (README: file format)."""
    names = sorted(takes)
    counts = [len(takes[n][0]) for n in names]
    np.savez_compressed(
        path, names=np.array(names), fps=np.array([takes[n][2] for n in names], dtype=np.int32),
        offsets=np.concatenate([[0], np.cumsum(counts)]).astype(np.int32),
        pose=np.concatenate([takes[n][0] for n in names]).astype(np.float32),
        trans=np.concatenate([takes[n][1] for n in names]).astype(np.float32))


def _array(name, values, per_line):
    vals = [repr(float(v)) for v in np.asarray(values).ravel()]
    lines = [', '.join(vals[i:i + per_line]) for i in range(0, len(vals), per_line)]
    return f'const double {name}[] = {{\n    ' + ',\n    '.join(lines) + '};\n'


def write_prior_source(path, g):
    K = len(g['weights'])
    with open(path, 'w') as f:
        f.write('// GENERATED by tools/mocap/build.py from CMU motion capture (tools/mocap/README.md);\n'
                '// do not edit. The data used in this project was obtained from mocap.cs.cmu.edu.\n'
                '// The database was created with funding from NSF EIA-0196217.\n'
                '// The same mixture as data/mocap/cmu_prior.npz (means K x 69, covars K x 69 x 69,\n'
                '// weights K; float64, repr() round-trips exactly).\n'
                '#include "core/fit/learned_prior_data.hpp"\n\n'
                'namespace mvfit::fit::learned {\n\n'
                f'const int kComponents = {K};\n\n')
        f.write(_array('kWeights', g['weights'], 4))
        f.write(_array('kMeans', g['means'], 4))
        f.write(_array('kCovars', g['covars'], 4))
        f.write('\n}  // namespace mvfit::fit::learned\n')


# The collars' depression/elevation (z; left + up): CMU's clavicles hardly move (above), and a
# real take has the left collar at z = -0.63..-0.68 (issue 11), outside the hand-written
# (-0.4, 0.6): widened to +-0.9 (about 50 degrees, the clavicle's anatomical elevation).
COLLAR_Z = 0.9


def limits(X):
    """The data's box (derive_limits), never narrower than the hand-written table (the
    takes do not cover every motion: a deep squat, a shrug) and the collars widened."""
    lo, hi = prior.derive_limits(X, QUANTILE, MARGIN_REL, MARGIN_ABS, HINGES)
    olo, ohi = _old_box()
    lo, hi = np.maximum(np.minimum(lo, olo), -CAP), np.minimum(np.maximum(hi, ohi), CAP)
    for j in LOCKED_JOINTS:
        i = 3 * (j - 1) + 2
        lo[i], hi[i] = min(lo[i], -COLLAR_Z), max(hi[i], COLLAR_Z)
    return lo, hi


def write_limits_table(path, lo, hi):
    with open(path, 'w') as f:
        f.write('// GENERATED by tools/mocap/build.py (tools/mocap/README.md): the %.1f-%.1f %% quantile\n'
                '// range of the mirrored CMU training poses widened by %.2f rad, hinges one way, never\n'
                '// narrower than the legacy table, collar z +-%.1f, within +-%.1f.\n'
                '// Rows: {joint, {lower x, y, z}, {upper x, y, z}} (rad).\n'
                % (100 * QUANTILE, 100 - 100 * QUANTILE, MARGIN_ABS, COLLAR_Z, CAP))
        for j in range(1, 24):
            s = slice(3 * (j - 1), 3 * j)
            f.write('    {%d, {%s}, {%s}},  // %s\n' % (
                j, ', '.join('%.2f' % v for v in np.floor(lo[s] * 100) / 100),
                ', '.join('%.2f' % v for v in np.ceil(hi[s] * 100) / 100), retarget.NAMES[j]))


def _old_box():
    lo, hi = np.zeros(69), np.zeros(69)
    for j, (a, b) in OLD_LIMITS.items():
        lo[3 * (j - 1):3 * j], hi[3 * (j - 1):3 * j] = a, b
    return lo, hi


def report_limits(H, lo, hi):
    olo, ohi = _old_box()
    for label, (a, b) in (('new', (lo, hi)), ('old', (olo, ohi))):
        out = (H < a) | (H > b)
        print(f'held-out outside {label} limits: {100 * out.any(1).mean():.1f} % of frames, '
              f'{100 * out.mean():.2f} % of values')
        worst = np.argsort(-out.mean(0))[:5]
        print('   most often: ' + ', '.join(
            f'{retarget.NAMES[i // 3 + 1]} {"xyz"[i % 3]} {100 * out[:, i].mean():.0f} %' for i in worst))


def limits_markdown(X):
    """docs/fitting.md's table: each bound with where it comes from (d: the data's quantile
    range + margin, l: the legacy table, h: the hinge rule, c: the collar rule, cap: +-3)."""
    dlo, dhi = prior.derive_limits(X, QUANTILE, MARGIN_REL, MARGIN_ABS, {})
    lo, hi = limits(X)
    olo, ohi = _old_box()
    rows = ['| joint | x (lo, hi) | y (lo, hi) | z (lo, hi) |', '|---|---|---|---|']

    def src(i, v, d, o, hinge_side):
        if abs(v) >= CAP - 1e-9:
            return 'cap'
        if i in HINGES and HINGES[i][hinge_side] is not None and abs(v - HINGES[i][hinge_side]) < 1e-9 \
                and abs(v - d) > 1e-9:
            return 'h'
        if i % 3 == 2 and i // 3 + 1 in LOCKED_JOINTS and abs(abs(v) - COLLAR_Z) < 1e-9:
            return 'c'
        return 'd' if abs(v - d) < 1e-9 else 'l'
    for j in range(1, 24):
        cells = []
        for c in range(3):
            i = 3 * (j - 1) + c
            a, b = np.floor(lo[i] * 100) / 100, np.ceil(hi[i] * 100) / 100
            cells.append(f'{a:.2f} ({src(i, lo[i], dlo[i], olo[i], 0)}), {b:.2f} ({src(i, hi[i], dhi[i], ohi[i], 1)})')
        rows.append(f'| {j} {retarget.NAMES[j]} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(rows)
