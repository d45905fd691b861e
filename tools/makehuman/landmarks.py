"""Named landmark vertices for the keypoint layouts (docs/layouts.md): nose,
eyes, ears, head top, big and small toes, heels.

Chosen on the mean body in the T-pose from the rig's joint cubes (eye centres,
toe joints, ankles) and the surface, for the left side; the right side is the
mirror vertex (the base mesh's mirror table), so the pairs are exact mirrors.
"""
import numpy as np

EYEBALL_RADIUS = 0.0145  # MakeHuman's eye helper: the pupil sits this far in front
NAMES = ("nose", "left_eye", "right_eye", "left_ear", "right_ear", "head_top",
         "left_big_toe", "left_small_toe", "left_heel",
         "right_big_toe", "right_small_toe", "right_heel")

# Reference points (left side) the converter averages over the sampled bodies:
# name -> joint cube of the base mesh.
CUBES = {"eye": "joint-l-eye", "big_toe": "joint-l-toe-1-3", "small_toe": "joint-l-toe-5-4",
         "ankle": "joint-l-ankle"}


def _nearest(v, ids, p):
    return int(ids[np.argmin(np.linalg.norm(v[ids] - p, axis=1))])


def choose(v, ref, weights, joint_index, mirror):
    """v (N, 3) mean T-pose skin; ref: CUBES name -> mean point; weights (N, 24);
    joint_index: SMPL joint name -> index; mirror: (N,) mirror vertex ids."""
    allv = np.arange(len(v))
    head = allv[weights[:, joint_index["head"]] > 0.5]
    eye = ref["eye"]
    out = {}
    # Nose tip: the most forward midline vertex between the eyes and 8 cm below them.
    mid = head[(np.abs(v[head, 0]) < 0.003) & (v[head, 1] < eye[1]) & (v[head, 1] > eye[1] - 0.08)]
    out["nose"] = int(mid[np.argmax(v[mid, 2])])
    out["left_eye"] = _nearest(v, head, eye + np.array([0, 0, EYEBALL_RADIUS]))
    # Ear: the auricle is what sticks out sideways behind the eyes at their height;
    # the landmark is the surface vertex nearest its centroid (the concha, where
    # detectors put the ear), not its rim.
    side = head[(v[head, 1] > eye[1] - 0.05) & (v[head, 1] < eye[1] + 0.02) & (v[head, 2] < eye[2] - 0.06)]
    rim = v[side, 0].max()
    auricle = side[v[side, 0] > rim - 0.02]
    out["left_ear"] = _nearest(v, auricle, v[auricle].mean(0))
    top = head[np.abs(v[head, 0]) < 0.01]
    out["head_top"] = int(top[np.argmax(v[top, 1])])
    foot = allv[(weights[:, joint_index["left_foot"]] + weights[:, joint_index["left_ankle"]]) > 0.5]
    for name, key, half_width in (("left_big_toe", "big_toe", 0.01), ("left_small_toe", "small_toe", 0.008)):
        toe = foot[np.abs(v[foot, 0] - ref[key][0]) < half_width]
        out[name] = int(toe[np.argmax(v[toe, 2])])  # the tip of the toe
    sole = v[foot, 1].min()
    heel = foot[(np.abs(v[foot, 0] - ref["ankle"][0]) < 0.015) & (v[foot, 1] < sole + 0.03)]
    out["left_heel"] = int(heel[np.argmin(v[heel, 2])])
    for name in list(out):
        if name.startswith("left_"):
            out["right_" + name[5:]] = int(mirror[out[name]])
    return [out[n] for n in NAMES]
