#!/usr/bin/env python3
"""Check the shell sedan body: its deck as flexride reads it (mass, centre of mass) and its
first torsion and vertical bending modes, from `flexride modes` output (modes.csv, body.fbm).

The torsion mode is the elastic mode that twists the strut mounts most (front axle's roll
against the rear's: (zFL - zFR) - (zRL - zRR) of the mass-normalised shape), the vertical
bending mode the one that lifts the seat tracks most against the mounts' mean; a local panel
mode moves the mounts little for its unit modal mass, a global mode much.

usage: sedan_shell_check.py DIR [--mass M --cg X,Y,Z --band LO,HI]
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
            if t[0] in ("modes", "nodes", "shapes", "end"):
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


def classify(freq, shape):
    rows = []
    for k, f in sorted(freq.items()):
        if f <= 0:
            continue
        z = {n: shape[k, n][2] for n in (9001, 9002, 9003, 9004, 9101, 9105)}
        y = {n: shape[k, n][1] for n in (9001, 9002, 9003, 9004, 9101, 9105)}
        twist = abs((z[9001] - z[9002]) - (z[9003] - z[9004])) / 2
        mounts = (z[9001] + z[9002] + z[9003] + z[9004]) / 4
        bend = abs((z[9101] + z[9105]) / 2 - mounts)
        lat = abs((y[9101] + y[9105]) / 2 - (y[9001] + y[9002] + y[9003] + y[9004]) / 4)
        rows.append((k, f, twist, bend, lat))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--mass", type=float)
    ap.add_argument("--cg")
    ap.add_argument("--band", default="25,45")
    a = ap.parse_args()
    freq, shape, mass, cg = read_fbm(a.dir + "/body.fbm")
    rows = classify(freq, shape)
    fail = []
    print("mass %.3f kg, centre of mass (%.4f, %.4f, %.4f) m" % ((mass,) + cg))
    if a.mass is not None and abs(mass - a.mass) > 1e-3 * a.mass:
        fail.append("mass %.3f, expected %.3f" % (mass, a.mass))
    if a.cg:
        want = [float(v) for v in a.cg.split(",")]
        if max(abs(cg[i] - want[i]) for i in range(3)) > 0.005:
            fail.append("centre of mass %s, expected %s" % (cg, want))
    lo, hi = (float(v) for v in a.band.split(","))
    for name, col in (("torsion", 2), ("vertical bending", 3), ("lateral bending", 4)):
        best = max(rows, key=lambda r: r[col])
        print("first %s: mode %d, %.2f Hz (mount measure %.3g; next largest %.3g)"
              % (name, best[0], best[1], best[col],
                 sorted((r[col] for r in rows), reverse=True)[1]))
        if name != "lateral bending" and not lo <= best[1] <= hi:
            fail.append("%s at %.2f Hz, expected %g-%g Hz" % (name, best[1], lo, hi))
    for line in fail:
        print("sedan_shell_check: " + line, file=sys.stderr)
    sys.exit(1 if fail else 0)


if __name__ == "__main__":
    main()
