#!/usr/bin/env python3
"""Check the shell sedan body: its deck as flexride reads it (mass and centre of mass, from
body.fbm) and its first torsion and vertical bending modes, from the mass-normalised shapes at
the strut mounts and seat tracks in body.fbm (a panel's local mode moves them little for its
unit modal mass, a global mode much). The twist of a mode is the front axle's roll against the
rear's, ((zFL - zFR) - (zRL - zRR)) / 2: the first torsion mode is the lowest whose twist is at
least half the largest among the modes solved. Its bending is the least of the front mounts', the
rear mounts' and the seat tracks' mean vertical motions (all three move when the whole body
bends, not when a floor panel or one end does): the first vertical bending mode is the lowest
whose bending is at least half the largest. flexride's description is printed beside; with
--names it must name them (its description of the first torsion mode has "torsion" in it, of
the first vertical bending mode "vertical bending").

usage: sedan_shell_check.py DIR [--mass M --cg X,Y,Z --band LO,HI --names]
"""
import argparse
import sys


def read_fbm(path):
    freq, shape, mass, cg = {}, {}, None, None
    with open(path) as f:
        sec = None
        for line in f:
            t = line.split()
            if not t or t[0].startswith("#"):
                continue
            if t[0] in ("modes", "nodes", "shapes", "descriptions", "end"):
                sec = t[0]
                continue
            if t[0] == "mass":
                mass = float(t[1])
            elif t[0] == "cg":
                cg = tuple(float(v) for v in t[1:4])
            elif sec == "modes":
                freq[int(t[0])] = float(t[1])
            elif sec == "shapes":
                shape[int(t[0]), int(t[1])] = [float(v) for v in t[2:8]]
    return freq, shape, mass, cg


def described(path):
    rows = []
    with open(path) as f:
        next(f)
        for line in f:
            k, fr, zeta, desc = line.rstrip("\n").split(",", 3)
            rows.append((int(k), float(fr), desc))
    return rows


def measures(freq, shape):
    rows = []
    for k, f in sorted(freq.items()):
        if f <= 0:
            continue
        z = {n: shape[k, n][2] for n in (9001, 9002, 9003, 9004, 9101, 9105)}
        y = {n: shape[k, n][1] for n in (9001, 9002, 9003, 9004, 9101, 9105)}
        twist = abs((z[9001] - z[9002]) - (z[9003] - z[9004])) / 2
        mid = abs(z[9101] + z[9105]) / 2
        ends = min(abs(z[9001] + z[9002]), abs(z[9003] + z[9004])) / 2
        lat = abs((y[9101] + y[9105]) / 2 - (y[9001] + y[9002] + y[9003] + y[9004]) / 4)
        bend = (mid, ends)
        rows.append((k, f, twist, bend, lat))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--mass", type=float)
    ap.add_argument("--cg")
    ap.add_argument("--band", default="25,45")
    ap.add_argument("--names", action="store_true")
    a = ap.parse_args()
    freq, shape, mass, cg = read_fbm(a.dir + "/body.fbm")
    desc = {k: d for k, f, d in described(a.dir + "/modes.csv")}
    rows = measures(freq, shape)
    fail = []
    print("mass %.3f kg, centre of mass (%.4f, %.4f, %.4f) m" % ((mass,) + cg))
    if a.mass is not None and abs(mass - a.mass) > 1e-3 * a.mass:
        fail.append("mass %.3f, expected %.3f" % (mass, a.mass))
    if a.cg:
        want = [float(v) for v in a.cg.split(",")]
        if max(abs(cg[i] - want[i]) for i in range(3)) > 0.005:
            fail.append("centre of mass %s, expected %s" % (cg, want))
    lo, hi = (float(v) for v in a.band.split(","))
    big_twist = max(r[2] for r in rows)
    big_bend = max(min(r[3]) for r in rows)
    big_lat = max(r[4] for r in rows)
    picks = (("torsion", lambda r: r[2] >= 0.5 * big_twist),
             ("vertical bending", lambda r: min(r[3]) >= 0.5 * big_bend),
             ("lateral bending", lambda r: r[4] >= 0.5 * big_lat))
    for name, test in picks:
        hit = [r for r in rows if test(r)]
        if not hit:
            fail.append("no %s mode" % name)
            continue
        k, f = hit[0][0], hit[0][1]
        print("first %s: mode %d, %.2f Hz (flexride: %s)" % (name, k, f, desc.get(k, "?")))
        if name != "lateral bending" and not lo <= f <= hi:
            fail.append("%s at %.2f Hz, expected %g-%g Hz" % (name, f, lo, hi))
        if a.names and name != "lateral bending" and name not in desc.get(k, ""):
            fail.append("mode %d (first %s) described '%s'" % (k, name, desc.get(k, "?")))
    for line in fail:
        print("sedan_shell_check: " + line, file=sys.stderr)
    sys.exit(1 if fail else 0)


if __name__ == "__main__":
    main()
