"""MakeHuman's macro modifiers: which macro targets a body uses and with what weight.

This re-implements MakeHuman 1.1's rule (apps/humanmodifier.py, human.py): each
macro variable is split into the weights of its named levels, and a target's
weight is the product of the level weights in its file name. Variables:

  gender      0 = female .. 1 = male          female = 1 - g, male = g
  age         0 = 1 year, 0.1875 = 10 years, 0.5 = 25 years, 1 = 90 years
              (levels baby, child, young, old; piecewise linear)
  muscle, weight, height, proportions in [0, 1], 0.5 = average:
              min = max(0, 1 - 2x), max = max(0, 2x - 1), average = 1 - min - max
              (height and proportions have no "average" target)
  african, asian, caucasian >= 0, normalized to sum 1

Targets (targets/macrodetails/):
  {race}-{gender}-{age}                                 race x gender x age
  universal-{gender}-{age}-{muscle}-{weight}            gender x age x muscle x weight
  height/{gender}-{age}-{muscle}-{weight}-{height}      ... x height (min/max)
  proportions/{gender}-{age}-{muscle}-{weight}-{prop}   ... x proportions (child and up)
"""
import itertools

AGES = ("baby", "child", "young", "old")
RACES = ("african", "asian", "caucasian")
GENDERS = ("female", "male")
LEVELS3 = ("min", "average", "max")
MIN_AGE, MID_AGE, MAX_AGE = 1.0, 25.0, 90.0


def age_value(years):
    """MakeHuman's age slider value for an age in years (inverse of getAgeYears)."""
    if years < MID_AGE:
        return (years - MIN_AGE) / ((MID_AGE - MIN_AGE) * 2)
    return 0.5 + (years - MID_AGE) / ((MAX_AGE - MID_AGE) * 2)


def age_levels(a):
    if a < 0.5:
        young = max(0.0, (a - 0.1875) * 3.2)
        baby = max(0.0, 1 - a * 5.333)
        child = max(0.0, min(1.0, 5.333 * a) - young)
        return {"baby": baby, "child": child, "young": young, "old": 0.0}
    old = max(0.0, a * 2 - 1)
    return {"baby": 0.0, "child": 0.0, "young": 1 - old, "old": old}


def three_levels(x):
    lo, hi = max(0.0, 1 - 2 * x), max(0.0, 2 * x - 1)
    return {"min": lo, "average": 1 - lo - hi, "max": hi}


def target_weights(p):
    """dict: target path (relative to targets/macrodetails) -> weight, for the
    macro parameters p (keys gender, age, muscle, weight, height, proportions,
    african, asian, caucasian). Zero-weight targets are left out."""
    gender = {"female": 1 - p["gender"], "male": p["gender"]}
    age = age_levels(p["age"])
    muscle, weight = three_levels(p["muscle"]), three_levels(p["weight"])
    height, prop = three_levels(p["height"]), three_levels(p["proportions"])
    rs = sum(p[r] for r in RACES)
    race = {r: p[r] / rs for r in RACES}
    out = {}

    def add(name, w):
        if w > 0:
            out[name] = out.get(name, 0.0) + w

    for g, a in itertools.product(GENDERS, AGES):
        ga = gender[g] * age[a]
        if ga == 0:
            continue
        for r in RACES:
            add(f"{r}-{g}-{a}.target.gz", race[r] * ga)
        for m, w in itertools.product(LEVELS3, LEVELS3):
            gamw = ga * muscle[m] * weight[w]
            mw = f"{g}-{a}-{m}muscle-{w}weight"
            add(f"universal-{mw}.target.gz", gamw)
            for h in ("min", "max"):
                add(f"height/{mw}-{h}height.target.gz", gamw * height[h])
            if a != "baby":
                add(f"proportions/{mw}-idealproportions.target.gz", gamw * prop["max"])
                add(f"proportions/{mw}-uncommonproportions.target.gz", gamw * prop["min"])
    return out


def all_targets(ages):
    """Every macro target file a body with the given age levels can use."""
    names = set()
    for g, a in itertools.product(GENDERS, ages):
        for r in RACES:
            names.add(f"{r}-{g}-{a}.target.gz")
        for m, w in itertools.product(LEVELS3, LEVELS3):
            mw = f"{g}-{a}-{m}muscle-{w}weight"
            names.add(f"universal-{mw}.target.gz")
            for h in ("min", "max"):
                names.add(f"height/{mw}-{h}height.target.gz")
            if a != "baby":
                names.add(f"proportions/{mw}-idealproportions.target.gz")
                names.add(f"proportions/{mw}-uncommonproportions.target.gz")
    return sorted(names)
