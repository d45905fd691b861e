"""The population the shape space is learned from: MakeHuman macro parameters
sampled so that stature and body-mass index follow adult (optionally child)
distributions, and the bodies those parameters give.

Stature and BMI are drawn per body; the height and weight sliders are then
solved for them. Muscle is drawn uniformly and redrawn while the pair cannot
be reached: MakeHuman reaches a BMI above ~24 only with soft (low muscle) or
very muscular bodies, so a heavy body comes out soft or muscular, an average
one anywhere in between. A body is linear in each slider on each half of its
range, so a 3 x 3 grid of bodies (height and weight sliders at 0, 0.5, 1) gives
every (height, weight) exactly.
"""
import numpy as np

import macro

BODY_DENSITY = 1010.0  # kg / m^3

# Adults (20-70 years): stature mean / SD in metres per sex; BMI mean / SD.
# Round figures (NCD-RisC 2016 stature of European / North American adults; the
# WHO's global adult BMI); the model needs the spread, not a nation.
ADULT_STATURE = {"female": (1.63, 0.065), "male": (1.76, 0.07)}
ADULT_BMI = (24.5, 4.0)
BMI_RANGE = (17.0, 38.0)
# Children (option): 50th-percentile stature by age (WHO / CDC growth charts,
# sexes averaged below 12 years), SD 5 % of it; BMI 17 +- 2.5.
CHILD_STATURE = {6: 1.16, 8: 1.28, 10: 1.38, 12: 1.50, 14: (1.60, 1.64), 16: (1.62, 1.73),
                 18: (1.63, 1.76)}


# Segment-length targets (MakeHuman's measure and scale modifiers; each moves a
# segment's skin along the bone, both sides at once): the macro sliders keep a
# body's trunk, thigh and shank in one ratio, while people's differ (the SD of
# sitting height / stature is ~1.5 %, of thigh and shank lengths ~5 %). Weight w
# per body ~ N(0, SEGMENT_SD) in [-1, 1]: the "-incr" file at w > 0, "-decr" at
# w < 0 (|w| = 1 moves the segment's far end by 5-10 cm); stature is solved after.
SEGMENTS = ("legs/upperlegs-height", "legs/lowerlegs-height", "torso/measure-napetowaist-dist",
            "torso/measure-waisttohip-dist", "arms/measure-upperarm-length",
            "arms/measure-lowerarm-length", "torso/measure-shoulder-dist", "neck/neck-scale-vert")


def segment_files():
    return [f"targets/{s}-{d}.target.gz" for s in SEGMENTS for d in ("decr", "incr")]


def segment_target(name, w):
    """The target file (relative to targets/) and its weight for segment weight w."""
    return f"{name}-{'incr' if w > 0 else 'decr'}.target.gz", abs(w)


class Targets:
    """The macro and segment targets stacked as one (T, V*3) matrix for fast bodies."""

    def __init__(self, base_vertices, deltas):  # deltas: name -> (V, 3)
        self.base = base_vertices
        self.names = sorted(deltas)
        self.row = {n: i for i, n in enumerate(self.names)}
        self.matrix = np.stack([deltas[n].reshape(-1) for n in self.names])

    def body(self, params):
        tw = dict(macro.target_weights(params))
        for name, w in params.get("segments", {}).items():
            if w != 0:
                t, a = segment_target(name, w)
                tw["../" + t] = a
        rows = [self.row[name] for name in tw]
        w = np.fromiter(tw.values(), dtype=np.float64, count=len(tw))
        return self.base + (w @ self.matrix[rows]).reshape(self.base.shape)


def _truncnorm(rng, mean, sd, lo, hi):
    while True:
        x = rng.normal(mean, sd)
        if lo <= x <= hi:
            return x


def _child_stature(years, sex):
    ages = sorted(CHILD_STATURE)
    vals = [CHILD_STATURE[a] if np.isscalar(CHILD_STATURE[a])
            else CHILD_STATURE[a][sex == "male"] for a in ages]
    return float(np.interp(years, ages, vals))


def sample_parameters(rng, n, child_fraction=0.0, segment_sd=0.0):
    """n dicts of macro parameters (muscle, weight and height still to be chosen
    by make_body) with the stature each body should reach."""
    out = []
    for i in range(n):
        sex = "female" if i % 2 == 0 else "male"
        child = rng.random() < child_fraction
        years = rng.uniform(6.0, 18.0) if child else rng.uniform(20.0, 70.0)
        if child:
            stature = _child_stature(years, sex) * (1 + 0.05 * rng.standard_normal())
        else:
            stature = rng.normal(*ADULT_STATURE[sex])
        race = rng.dirichlet((1.0, 1.0, 1.0))
        g = rng.uniform(0.0, 0.1) if sex == "female" else rng.uniform(0.9, 1.0)
        out.append(dict(
            gender=g, age=macro.age_value(years),
            proportions=_truncnorm(rng, 0.5, 0.2, 0.0, 1.0),
            african=race[0], asian=race[1], caucasian=race[2],
            muscle=0.5, weight=0.5, height=0.5,
            years=years, sex=sex, child=child, target_stature=stature))
    if segment_sd > 0:  # drawn after the rest: segment_sd 0 gives the earlier population
        for p in out:
            p["segments"] = {s: float(np.clip(rng.normal(0.0, segment_sd), -1.0, 1.0))
                             for s in SEGMENTS}
    return out


def stature(v):
    return v[:, 1].max() - v[:, 1].min()


def volume(v, tris):
    a, b, c = v[tris[:, 0]], v[tris[:, 1]], v[tris[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def _lerp3(grid, x):
    """grid: bodies at slider 0, 0.5, 1; x in [0, 1]: the exact body at x."""
    if x <= 0.5:
        return grid[0] + (grid[1] - grid[0]) * (x / 0.5)
    return grid[1] + (grid[2] - grid[1]) * ((x - 0.5) / 0.5)


def _solve(f, target, iters=40):
    """x in [0, 1] with f(x) = target for increasing f, clamped at the ends."""
    lo, hi = 0.0, 1.0
    if target <= f(lo):
        return lo
    if target >= f(hi):
        return hi
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        if f(mid) < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _draw_bmi(rng, child):
    if child:
        return _truncnorm(rng, 17.0, 2.5, 13.0, 26.0)
    return _truncnorm(rng, *ADULT_BMI, *BMI_RANGE)


def make_body(targets, params, rng, skin, tris, tries_per_bmi=30, max_tries=3000):
    """Draws the body's BMI and muscle, solves the height and weight sliders for
    params' target stature and that BMI, sets the sliders in params (with the
    stature and BMI reached) and returns the body (all vertices)."""
    for attempt in range(max_tries):
        if attempt % tries_per_bmi == 0:
            bmi_target = _draw_bmi(rng, params["child"])
        params["muscle"] = rng.random()
        grid = [[targets.body(dict(params, height=h, weight=w))[skin] for w in (0.0, 0.5, 1.0)]
                for h in (0.0, 0.5, 1.0)]

        def at(h, w):
            return _lerp3([_lerp3(row, w) for row in grid], h)

        h, w = 0.5, 0.5
        for _ in range(3):  # stature hardly depends on weight; BMI on both: alternate
            h = _solve(lambda x: stature(at(x, w)), params["target_stature"])
            st = stature(at(h, w))
            w = _solve(lambda x: BODY_DENSITY * volume(at(h, x), tris) / st ** 2, bmi_target)
        v = at(h, w)
        st = stature(v)
        bmi = BODY_DENSITY * volume(v, tris) / st ** 2
        if abs(bmi - bmi_target) < 0.05 and abs(st - params["target_stature"]) < 0.002:
            params.update(height=h, weight=w, stature=st, bmi=bmi)
            return targets.body(params)
    raise RuntimeError("make_body: no slider values reach the stature and BMI drawn")
