#!/usr/bin/env python3
"""Derives the canonical body's segment lengths from the ASF skeletons of the staged
mocap (CMU + HDM05): the mean length, in metres, of each segment group over subjects.
The numbers it prints are the ones in dip/body/skeleton.cpp (see docs/body.md).
Usage: scripts/derive_body_lengths.py ../shared/data/mocap/cmu/asf/*.asf ../shared/data/mocap/hdm05/asf/*.asf
"""
import sys

UNIT = 0.0254 / 0.45  # metres per ASF length unit (units length 0.45, inches)

GROUPS = {
    "hip_offset": ["lhipjoint", "rhipjoint"],
    "thigh": ["lfemur", "rfemur"],
    "shin": ["ltibia", "rtibia"],
    "foot": ["lfoot", "rfoot"],
    "toes": ["ltoes", "rtoes"],
    "trunk": ["lowerback", "upperback", "thorax", "lowerneck"],  # pelvis -> neck, summed
    "neck_head": ["upperneck", "head"],
    "clavicle": ["lclavicle", "rclavicle"],
    "upper_arm": ["lhumerus", "rhumerus"],
    "forearm": ["lradius", "rradius"],
}
SUMMED = {"trunk", "neck_head"}


def read_lengths(path):
    lengths, name = {}, None
    with open(path, encoding="latin-1") as f:
        for line in f:
            tok = line.split()
            if not tok:
                continue
            if tok[0] == "name":
                name = tok[1]
            elif tok[0] == "length" and name:
                lengths[name] = float(tok[1]) * UNIT
    return lengths


def main():
    per_group = {g: [] for g in GROUPS}
    for path in sys.argv[1:]:
        ln = read_lengths(path)
        for g, bones in GROUPS.items():
            vals = [ln[b] for b in bones if b in ln]
            if len(vals) != len(bones):
                continue
            per_group[g].append(sum(vals) if g in SUMMED else sum(vals) / len(vals))
    for g, vals in per_group.items():
        mean = sum(vals) / len(vals)
        print(f"{g:12s} {mean:.4f} m  (n={len(vals)}, min {min(vals):.4f}, max {max(vals):.4f})")


if __name__ == "__main__":
    main()
