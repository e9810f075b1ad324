#!/usr/bin/env python3
"""Generate a shell model of the sedan's trimmed body (vehicles/sedan_shell.bdf).

Steel panels in CQUAD4 (CTRIA3 where a quad would be warped) with one PSHELL per panel group:
floor with tunnel, floor rails (hat sections under the floor), front rails with their
kick-downs, bumper and radiator beams, upper rails, aprons, strut towers, firewall and cowl,
sills, hinge, A, B, C pillars and the rear door shut pillars, roof rails, headers, roof bows and
the cambered roof, heelboard, rear floor with rear rails, rear strut towers, rear bulkhead,
parcel shelf, quarter inner panels and rails, rear end panel; the bonded windscreen and
backlight as glass shells. RBE2 spiders from the strut mount nodes 9001-9004 (at the vehicle's
strut-top hard points) to each tower's top plate within 50 mm of them; RBE3 spiders from the
seat track and floor points 9101-9103 and 9105 to the seat cross members and the floor; the
engine (CONM2) on three CBUSH mounts; a steering column (CBAR) to the steering wheel 9104;
trim masses (CONM2) distributed so that mass, centre of mass and inertia match the sedan
chassis (vehicles/sedan.yaml). SI units, ISO 8855 frame (x forward, y left, z up, origin on
the ground below the front axle centre).

The mesh is block-structured: every panel is a four-cornered patch; a patch corner lying on
another patch (edge or face) splits that patch along its parametric lines until every junction
is a line of shared nodes; opposite edges of a patch carry the same number of elements (chords
of edges take the largest count their lengths need at the element size). The generator checks
what it writes: no duplicate grids, every grid used, one connected structure, no free edge
lying on another element (an unjoined seam), element quality (aspect ratio, warp, interior
angles, Jacobian sign at the corners), and it computes the mass properties it writes in the
header (the same figures `flexride modes` prints from the deck).

usage: python3 tools/scripts/gen_sedan_shell.py [--size H | --coarse] [--check] [-o FILE]
  --size H   element edge length in m (default 0.035: about 1.7e5 DOF)
  --coarse   H = 0.25 (about 1e4 DOF, for fast tests)
  --check    print the checks and mass properties to stderr (always run; failures exit 1)
"""
import argparse
import math
import sys

# Targets: the sedan chassis (vehicles/sedan.yaml).
M_TARGET = 1442.1
CG_TARGET = (-1.371, 0.0, 0.51)
I_TARGET = (572.0, 2487.0, 2768.0)

SIZE_DEFAULT = 0.035
SIZE_COARSE = 0.25

# Strut-top hard points: each corner file's strut_top (left side) plus its axle's offset in
# vehicles/sedan.yaml (as tools/scripts/gen_sedan_body.py); the vehicle checks the mount nodes there.
STRUT_TOP_F = (-0.08382 + 0.0, 0.54102, 0.46863 + 0.3057)
STRUT_TOP_R = (0.02 - 2.757, 0.56, 0.50 + 0.3077)
XF, YF, ZF = STRUT_TOP_F
XR, YR, ZR = STRUT_TOP_R

STEEL = (1, 2.1e11, 8.077e10, 0.3, 7850.0)
GLASS = (2, 7.0e10, 2.869e10, 0.22, 2500.0)

# Panel groups: name -> (pid, thickness m, material, comment); '@' = L or R.
PROPS = {}


def prop(name, pid, t, mat=1, comment=""):
    PROPS[name] = (pid, t, mat, comment)


prop("floor", 1, 0.0010, comment="front floor")
prop("tunnel", 2, 0.0014, comment="tunnel")
prop("floor_rail", 3, 0.0020, comment="floor rails (hats under the floor), kick-ups")
prop("front_rail", 4, 0.0020, comment="front rails and kick-downs")
prop("bumper", 5, 0.0020, comment="front and rear bumper beams")
prop("rad", 6, 0.0012, comment="radiator support beam and posts")
prop("upper_rail", 7, 0.0018, comment="upper rails")
prop("apron", 8, 0.0012, comment="front wheelhouse aprons")
prop("firewall", 9, 0.0010, comment="firewall (dash panel)")
prop("cowl", 10, 0.0015, comment="cowl")
prop("sill", 11, 0.0020, comment="sills")
prop("hinge", 12, 0.0020, comment="hinge pillars")
prop("a_pillar", 13, 0.0016, comment="A pillars")
prop("b_pillar", 14, 0.0020, comment="B pillars")
prop("c_pillar", 15, 0.0016, comment="C pillars and rear door shut pillars")
prop("roof_rail", 16, 0.0018, comment="roof rails")
prop("header", 17, 0.0010, comment="front and rear roof headers")
prop("bow", 18, 0.0008, comment="roof bows")
prop("roof", 19, 0.0007, comment="roof panel")
prop("heel", 20, 0.0010, comment="heelboard")
prop("rear_floor", 21, 0.0010, comment="rear floor")
prop("rear_rail", 22, 0.0018, comment="rear rails (hats under the rear floor)")
prop("bulkhead", 23, 0.0010, comment="rear seat bulkhead")
prop("parcel", 24, 0.0009, comment="parcel shelf")
prop("quarter", 25, 0.0009, comment="quarter inner panels")
prop("quarter_rail", 26, 0.0014, comment="quarter (belt) rails")
prop("rear_panel", 27, 0.0012, comment="rear end panel and trunk sill")
prop("seat_cm", 28, 0.0014, comment="seat cross members, rear floor cross members")
prop("cross", 29, 0.0016, comment="front cross member (engine rear mount)")
prop("glass", 30, 0.0050, mat=2, comment="bonded windscreen and backlight (glass)")
prop("tower_FL", 41, 0.0020, comment="front left strut tower (group STRUT_FL)")
prop("tower_FR", 42, 0.0020, comment="front right strut tower (group STRUT_FR)")
prop("tower_RL", 43, 0.0018, comment="rear left strut tower (group STRUT_RL)")
prop("tower_RR", 44, 0.0018, comment="rear right strut tower (group STRUT_RR)")

TOL = 1e-6
SNAP = 2e-4     # key points closer than this are one [m]

# ---- patches ----
keys = []       # key point coordinates
key_at = {}     # rounded coordinates -> key id
patches = []    # [corner key ids (4), prop name]


def K(p):
    r = tuple(round(c, 6) + 0.0 for c in p)
    k = key_at.get(r)
    if k is None:
        k = len(keys)
        keys.append(tuple(float(c) for c in r))
        key_at[r] = k
    return k


def mirror(p):
    return (p[0], -p[1], p[2])


def side(name, s):
    return name.replace("@", s)


def quad(a, b, c, d, name, both=True):
    """A four-cornered patch (left side; mirrored to the right with its name's @ as R)."""
    patches.append([[K(a), K(b), K(c), K(d)], side(name, "L")])
    if both:
        patches.append([[K(mirror(d)), K(mirror(c)), K(mirror(b)), K(mirror(a))],
                        side(name, "R")])


def tube(s0, s1, name, faces=(0, 1, 2, 3), both=True):
    """Faces between two sections of four corners each (face i from corner i to i+1)."""
    for i in faces:
        j = (i + 1) % 4
        quad(s0[i], s0[j], s1[j], s1[i], name, both)


def secx(x, y0, y1, z0, z1):
    return [(x, y0, z0), (x, y1, z0), (x, y1, z1), (x, y0, z1)]


def secy(y, x0, x1, z0, z1):
    return [(x0, y, z0), (x1, y, z0), (x1, y, z1), (x0, y, z1)]


def secz(z, x0, x1, y0, y1):
    return [(x0, y0, z), (x1, y0, z), (x1, y1, z), (x0, y1, z)]


def plate_x(x, ys, zs, name, skip=(), both=True):
    for i in range(len(ys) - 1):
        for j in range(len(zs) - 1):
            if (i, j) not in skip:
                quad((x, ys[i], zs[j]), (x, ys[i + 1], zs[j]), (x, ys[i + 1], zs[j + 1]),
                     (x, ys[i], zs[j + 1]), name, both)


def plate_z(z, xs, ys, name, skip=(), both=True):
    for i in range(len(xs) - 1):
        for j in range(len(ys) - 1):
            if (i, j) not in skip:
                quad((xs[i], ys[j], z), (xs[i + 1], ys[j], z), (xs[i + 1], ys[j + 1], z),
                     (xs[i], ys[j + 1], z), name, both)


# ---- geometry (left side, mirrored) ----
ZFT = ZF                  # front tower top plate
ZUR = (ZF - 0.07, ZF)     # upper rail section z
YRL = (0.40, 0.50)        # rail section y (front, floor and rear rails)
YS = (0.67, 0.77)         # sill, hinge pillar, shut pillar, quarter rail y
Z_ROOF_EDGE, Z_ROOF_MID = 1.42, 1.46
ROOF_Y = (0.0, 0.29, 0.58)


def z_roof(y):
    return Z_ROOF_EDGE + (Z_ROOF_MID - Z_ROOF_EDGE) * (1 - (y / 0.58) ** 2)


XFT = (XF + 0.10, XF - 0.10)       # front tower fore and aft walls
YFT = (0.50, 0.61)                 # front tower inner wall (on the rail), outer (upper rail)
XRT = (XR + 0.10, XR - 0.10)       # rear tower fore (the bulkhead) and aft walls
YRT = (0.50, 0.67)                 # rear tower inner wall (over the rail), outer (quarter inner)
X_FW, X_HP = -0.50, -0.60          # firewall, hinge pillar rear face
X_HDR_F = (-1.10, -1.18)           # front header; front seat cross member
X_B = (-1.56, -1.64)               # B pillar, roof bow 1, rear seat cross member of the front
X_BOW2 = (-1.92, -2.00)
X_HEEL = -2.35                     # heelboard foot: floor, tunnel and floor rails end
X_SP, X_SHUT = -2.25, -2.35        # shut pillar front and rear faces, rear header
X_KICK = -2.45                     # heelboard top, rear rails' front end
X_BH, X_PS = XRT[0], XRT[1]        # rear bulkhead (tower front wall), parcel shelf rear edge
X_CP = (X_PS, X_PS - 0.10)         # C pillar foot
X_RE = -3.70


def on_side(s, pts):
    return [mirror(p) for p in pts] if s == "R" else pts


def build():
    # front rails, kick-downs, floor rails, kick-ups, rear rails (one line of rails)
    tube(secx(0.80, YRL[0], YRL[1], 0.39, 0.51), secx(-0.30, YRL[0], YRL[1], 0.39, 0.51),
         "front_rail")
    tube(secx(-0.30, YRL[0], YRL[1], 0.39, 0.51), secx(X_FW, YRL[0], YRL[1], 0.17, 0.25),
         "front_rail")
    hat = (3, 0, 1)  # inner side, bottom, outer side: the floor closes the top
    tube(secx(X_FW, YRL[0], YRL[1], 0.17, 0.25), secx(X_HEEL, YRL[0], YRL[1], 0.17, 0.25),
         "floor_rail", hat)
    tube(secx(X_HEEL, YRL[0], YRL[1], 0.17, 0.25), secx(X_KICK, YRL[0], YRL[1], 0.30, 0.38),
         "floor_rail", hat)
    tube(secx(X_KICK, YRL[0], YRL[1], 0.30, 0.38), secx(X_RE, YRL[0], YRL[1], 0.30, 0.38),
         "rear_rail", hat)
    # bumper beam, radiator beam and posts
    tube(secy(0.0, 0.88, 0.80, 0.39, 0.51), secy(0.62, 0.88, 0.80, 0.39, 0.51), "bumper")
    tube(secy(0.0, 0.70, 0.64, ZUR[0], ZUR[1]), secy(0.67, 0.70, 0.64, ZUR[0], ZUR[1]), "rad")
    tube(secz(0.51, 0.70, 0.64, YRL[0], YRL[1]), secz(ZUR[0], 0.70, 0.64, YRL[0], YRL[1]), "rad")
    # upper rails, aprons (rail top outer edge to the upper rail's inner bottom edge)
    tube(secx(0.64, YFT[1], 0.67, ZUR[0], ZUR[1]), secx(X_FW, YFT[1], 0.67, ZUR[0], ZUR[1]),
         "upper_rail")
    quad((0.64, 0.50, 0.51), (-0.30, 0.50, 0.51), (-0.30, YFT[1], ZUR[0]),
         (0.64, YFT[1], ZUR[0]), "apron")
    # front strut towers: top plate, inner wall standing on the rail, fore and aft walls; the
    # outer wall is the upper rail's inner face, the bottom of the box the apron
    for s in ("L", "R"):
        nm = "tower_F" + s
        ws = [((XFT[0], YFT[0], ZFT), (XFT[1], YFT[0], ZFT), (XFT[1], YFT[1], ZFT),
               (XFT[0], YFT[1], ZFT)),
              ((XFT[0], YFT[0], 0.51), (XFT[1], YFT[0], 0.51), (XFT[1], YFT[0], ZFT),
               (XFT[0], YFT[0], ZFT))]
        for x in XFT:
            ws.append(((x, YFT[0], 0.51), (x, YFT[1], ZUR[0]), (x, YFT[1], ZFT),
                       (x, YFT[0], ZFT)))
        for w in ws:
            quad(*on_side(s, w), nm, both=False)
    # front cross member (engine rear mount) between the rails' inner faces
    tube(secy(0.0, XFT[1], -0.30, 0.39, 0.51), secy(YRL[0], XFT[1], -0.30, 0.39, 0.51), "cross")
    # firewall with the cowl above it
    plate_x(X_FW, (0.0, 0.67), (0.25, 0.85), "firewall")
    tube(secy(0.0, X_FW, X_HP, 0.80, 0.85), secy(0.67, X_FW, X_HP, 0.80, 0.85), "cowl", (0, 1, 2))
    # floor and tunnel, sloped heelboard, rear floor
    plate_z(0.25, (X_FW, X_HEEL), (0.12, 0.67), "floor")
    quad((X_FW, 0.12, 0.25), (X_HEEL, 0.12, 0.25), (X_HEEL, 0.12, 0.38), (X_FW, 0.12, 0.38),
         "tunnel")
    plate_z(0.38, (X_FW, X_HEEL), (0.0, 0.12), "tunnel")
    quad((X_HEEL, 0.12, 0.25), (X_HEEL, 0.67, 0.25), (X_KICK, 0.67, 0.38), (X_KICK, 0.12, 0.38),
         "heel")
    quad((X_HEEL, 0.12, 0.25), (X_KICK, 0.12, 0.38), (X_HEEL, 0.12, 0.38), (X_HEEL, 0.12, 0.38),
         "heel")   # triangle closing the tunnel's end beside the heelboard
    plate_z(0.38, (X_HEEL, X_KICK), (0.0, 0.12), "rear_floor")
    plate_z(0.38, (X_KICK, X_RE), (0.0, 0.67), "rear_floor")
    for xa, xb in ((X_CP[1], X_CP[1] - 0.08), (-3.30, -3.38)):   # cross members under it
        quad((xa, YRL[0], 0.38), (xa, 0.0, 0.38), (xa, 0.0, 0.30), (xa, YRL[0], 0.30), "seat_cm")
        quad((xb, 0.0, 0.38), (xb, YRL[0], 0.38), (xb, YRL[0], 0.30), (xb, 0.0, 0.30), "seat_cm")
        quad((xa, 0.0, 0.30), (xb, 0.0, 0.30), (xb, YRL[0], 0.30), (xa, YRL[0], 0.30), "seat_cm")
    # seat cross members (hats on the floor, tunnel to sill)
    for xa, xb in (X_HDR_F, X_B):
        quad((xa, 0.12, 0.25), (xa, 0.67, 0.25), (xa, 0.67, 0.31), (xa, 0.12, 0.31), "seat_cm")
        quad((xb, 0.12, 0.31), (xb, 0.67, 0.31), (xb, 0.67, 0.25), (xb, 0.12, 0.25), "seat_cm")
        quad((xa, 0.12, 0.31), (xa, 0.67, 0.31), (xb, 0.67, 0.31), (xb, 0.12, 0.31), "seat_cm")
    # sills, hinge pillars, shut pillars
    tube(secx(X_FW, YS[0], YS[1], 0.22, 0.38), secx(X_SHUT, YS[0], YS[1], 0.22, 0.38), "sill")
    tube(secz(0.38, X_FW, X_HP, YS[0], YS[1]), secz(0.85, X_FW, X_HP, YS[0], YS[1]), "hinge")
    tube(secz(0.38, X_SP, X_SHUT, YS[0], YS[1]), secz(0.87, X_SP, X_SHUT, YS[0], YS[1]),
         "c_pillar")
    # A pillars: hinge pillar top to the roof rail's front end
    bot = [(X_FW, YS[0], 0.85), (X_FW, YS[1], 0.85), (X_HP, YS[1], 0.85), (X_HP, YS[0], 0.85)]
    top = [(X_HDR_F[0], 0.58, 1.42), (X_HDR_F[0], 0.66, 1.42), (X_HDR_F[0], 0.66, 1.34),
           (X_HDR_F[0], 0.58, 1.34)]
    tube(bot, top, "a_pillar")
    # roof rails, B pillars
    tube(secx(X_HDR_F[0], 0.58, 0.66, 1.34, 1.42), secx(X_SHUT, 0.58, 0.66, 1.34, 1.42),
         "roof_rail")
    tube(secz(0.38, X_B[0], X_B[1], YS[0], YS[1]), secz(1.34, X_B[0], X_B[1], 0.58, 0.66),
         "b_pillar")
    # quarter rails, C pillars (roof rail rear end to the quarter rail)
    tube(secx(X_SP, YS[0], YS[1], 0.87, 0.95), secx(X_RE, YS[0], YS[1], 0.87, 0.95),
         "quarter_rail")
    top = [(X_SHUT, 0.58, 1.42), (X_SHUT, 0.66, 1.42), (X_SHUT, 0.66, 1.34), (X_SHUT, 0.58, 1.34)]
    bot = [(X_CP[1], YS[0], 0.95), (X_CP[1], YS[1], 0.95), (X_CP[0], YS[1], 0.95),
           (X_CP[0], YS[0], 0.95)]
    tube(top, bot, "c_pillar")
    # roof (two facets, a crown at y = 0), headers and bows: channels under it, as deep as
    # the roof rail where they meet it
    y0, y1 = ROOF_Y[0], ROOF_Y[-1]
    quad((X_HDR_F[0], y0, z_roof(y0)), (X_HDR_F[0], y1, z_roof(y1)), (X_SHUT, y1, z_roof(y1)),
         (X_SHUT, y0, z_roof(y0)), "roof")
    for (xa, xb), nm in ((X_HDR_F, "header"), ((X_SP, X_SHUT), "header"), (X_B, "bow"),
                         (X_BOW2, "bow")):
        for x in (xa, xb):
            quad((x, y0, z_roof(y0) - 0.08), (x, y1, z_roof(y1) - 0.08), (x, y1, z_roof(y1)),
                 (x, y0, z_roof(y0)), nm)
        quad((xa, y0, z_roof(y0) - 0.08), (xb, y0, z_roof(y0) - 0.08),
             (xb, y1, z_roof(y1) - 0.08), (xa, y1, z_roof(y1) - 0.08), nm)
    # windscreen and backlight
    quad((X_HP, 0.0, 0.85), (X_HP, YS[0], 0.85), (X_HDR_F[0], 0.58, 1.34),
         (X_HDR_F[0], 0.0, 1.34), "glass")
    quad((X_SHUT, 0.0, 1.34), (X_SHUT, 0.58, 1.34), (X_CP[0], YS[0], 0.95), (X_CP[0], 0.0, 0.95),
         "glass")
    # rear strut towers: top plate, inner and aft walls; the front wall is the bulkhead's,
    # the outer wall the quarter inner panel's
    for s in ("L", "R"):
        nm = "tower_R" + s
        ws = [((XRT[0], YRT[0], ZR), (XRT[1], YRT[0], ZR), (XRT[1], YRT[1], ZR),
               (XRT[0], YRT[1], ZR)),
              ((XRT[0], YRT[0], 0.38), (XRT[1], YRT[0], 0.38), (XRT[1], YRT[0], ZR),
               (XRT[0], YRT[0], ZR))]
        for x in XRT:
            ws.append(((x, YRT[0], 0.38), (x, YRT[1], 0.38), (x, YRT[1], ZR), (x, YRT[0], ZR)))
        ws.append(((XRT[0], YRT[1], 0.38), (XRT[1], YRT[1], 0.38), (XRT[1], YRT[1], 0.87),
                   (XRT[0], YRT[1], 0.87)))
        for w in ws:
            quad(*on_side(s, w), nm, both=False)
    # rear bulkhead, parcel shelf, quarter inner panels, rear end panel
    plate_x(X_BH, (0.0, 0.67), (0.38, 0.95), "bulkhead")
    plate_z(0.95, (X_BH, X_PS), (0.0, 0.67), "parcel")
    quad((X_SHUT, 0.67, 0.38), (X_RE, 0.67, 0.38), (X_RE, 0.67, 0.87), (X_SHUT, 0.67, 0.87),
         "quarter")
    plate_x(X_RE, (0.0, 0.67), (0.30, 0.95), "rear_panel")
    tube(secy(0.0, X_RE, X_RE + 0.08, 0.87, 0.95), secy(0.67, X_RE, X_RE + 0.08, 0.87, 0.95),
         "rear_panel", (1, 2, 3))   # trunk sill: a box on the rear panel's top edge
    tube(secy(0.0, X_RE - 0.08, X_RE, 0.30, 0.38), secy(0.67, X_RE - 0.08, X_RE, 0.30, 0.38),
         "bumper", (0, 2, 3))       # rear bumper beam on the rear panel's foot


# ---- splitting: every key point on a patch becomes a line of the patch ----
def bil(c, u, v):
    p = [keys[k] for k in c]
    return tuple((1 - u) * (1 - v) * p[0][i] + u * (1 - v) * p[1][i] + u * v * p[2][i]
                 + (1 - u) * v * p[3][i] for i in range(3))


def locate(c, q):
    """(u, v) of q on the bilinear patch c, or None when q is off it by more than TOL."""
    p = [keys[k] for k in c]
    u = v = 0.5
    for _ in range(30):
        x = bil(c, u, v)
        r = [q[i] - x[i] for i in range(3)]
        du = [(1 - v) * (p[1][i] - p[0][i]) + v * (p[2][i] - p[3][i]) for i in range(3)]
        dv = [(1 - u) * (p[3][i] - p[0][i]) + u * (p[2][i] - p[1][i]) for i in range(3)]
        a11 = sum(t * t for t in du)
        a12 = sum(du[i] * dv[i] for i in range(3))
        a22 = sum(t * t for t in dv)
        b1 = sum(du[i] * r[i] for i in range(3))
        b2 = sum(dv[i] * r[i] for i in range(3))
        det = a11 * a22 - a12 * a12
        if det <= 0:
            return None
        eu, ev = (a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det
        u, v = u + eu, v + ev
        if abs(eu) + abs(ev) < 1e-13:
            break
    if math.dist(bil(c, u, v), q) > TOL:
        return None
    return u, v


class Hash:
    def __init__(self, cell):
        self.cell, self.map = cell, {}

    def ix(self, p):
        return tuple(int(math.floor(c / self.cell)) for c in p)

    def add(self, k, p):
        self.map.setdefault(self.ix(p), []).append(k)

    def box(self, lo, hi):
        a, b = self.ix(lo), self.ix(hi)
        for i in range(a[0], b[0] + 1):
            for j in range(a[1], b[1] + 1):
                for k in range(a[2], b[2] + 1):
                    yield from self.map.get((i, j, k), ())


def snap_key(h, p):
    """The key point within SNAP of p, or a new one (added to the hash h)."""
    for k in h.box(tuple(c - SNAP for c in p), tuple(c + SNAP for c in p)):
        if math.dist(keys[k], p) < SNAP:
            return k
    k = K(p)
    if k == len(keys) - 1:
        h.add(k, keys[k])
    return k


def split_patches():
    h = Hash(0.1)
    for k, p in enumerate(keys):
        h.add(k, p)
    work = [p for p in patches]
    done = []
    passes = 0
    while work:
        passes += 1
        nxt = []
        for c, name in work:
            s = find_split(c, h)
            if s is None:
                done.append([c, name])
                continue
            along_u, t = s
            if along_u:   # split at u = t: (0, A, B, 3) and (A, 1, 2, B)
                A, B = snap_key(h, bil(c, t, 0.0)), snap_key(h, bil(c, t, 1.0))
                parts = [[c[0], A, B, c[3]], [A, c[1], c[2], B]]
            else:         # split at v = t
                A, B = snap_key(h, bil(c, 0.0, t)), snap_key(h, bil(c, 1.0, t))
                parts = [[c[0], c[1], B, A], [A, B, c[2], c[3]]]
            nxt.extend([q, name] for q in parts)
        if not nxt:   # a new key may lie on a finished patch: check them all once more
            again = [p for p in done if find_split(p[0], h) is not None]
            if not again:
                break
            done = [p for p in done if find_split(p[0], h) is None]
            nxt = again
        work = nxt
    # coincident patches (a wall shared by two parts): the first defined stays
    seen, out = set(), []
    for c, name in done:
        k = frozenset(c)
        if k in seen:
            continue
        seen.add(k)
        out.append([c, name])
    patches[:] = out
    return passes


def find_split(c, h):
    p = [keys[k] for k in c]
    lo = tuple(min(q[i] for q in p) - 2 * TOL for i in range(3))
    hi = tuple(max(q[i] for q in p) + 2 * TOL for i in range(3))
    eps = 1e-7
    for k in h.box(lo, hi):
        if k in c:
            continue
        q = keys[k]
        if not all(lo[i] <= q[i] <= hi[i] for i in range(3)):
            continue
        uv = locate(c, q)
        if uv is None:
            continue
        u, v = uv
        if not (-eps <= u <= 1 + eps and -eps <= v <= 1 + eps):
            continue
        # split only where the new line keeps SNAP from the patch's sides
        lu = min(math.dist(p[0], p[1]), math.dist(p[3], p[2]))
        lv = min(math.dist(p[0], p[3]), math.dist(p[1], p[2]))
        if SNAP < u * lu and SNAP < (1 - u) * lu:
            return True, u
        if SNAP < v * lv and SNAP < (1 - v) * lv:
            return False, v
    return None


# ---- meshing ----
class Mesh:
    def __init__(self, size):
        self.size = size
        self.grids = {}      # id -> (x, y, z)
        self.shell = []      # (eid, pid, [grids]) CQUAD4 or CTRIA3
        self.node_of = {}    # topological key -> grid id
        self.next_grid = 100001
        self.next_elem = 100001

    def node(self, key, pos):
        g = self.node_of.get(key)
        if g is None:
            g = self.next_grid
            self.next_grid += 1
            self.node_of[key] = g
            self.grids[g] = pos
        return g


def chords():
    parent = {}

    def find(e):
        while parent.setdefault(e, e) != e:
            parent[e] = parent[parent[e]]
            e = parent[e]
        return e

    def ek(a, b):
        return (a, b) if a < b else (b, a)

    for c, _ in patches:
        for i, j in ((0, 2), (1, 3)):
            ea, eb = ek(c[i], c[(i + 1) % 4]), ek(c[(j + 1) % 4], c[j])
            ra, rb = find(ea), find(eb)
            if ra != rb:
                parent[ra] = rb
    return find, ek


def mesh(size):
    find, ek = chords()
    count = {}
    for c, _ in patches:
        for i in range(4):
            e = ek(c[i], c[(i + 1) % 4])
            n = max(1, math.ceil(math.dist(keys[e[0]], keys[e[1]]) / size - 1e-9))
            r = find(e)
            count[r] = max(count.get(r, 1), n)
    m = Mesh(size)
    groups = {}
    for pi, (c, name) in enumerate(patches):
        nu = count[find(ek(c[0], c[1]))]
        nv = count[find(ek(c[1], c[2]))]

        def edge_node(a, b, k, n):
            if a == b:   # a collapsed side (a triangular patch)
                return m.node(("k", a), keys[a])
            if a > b:
                a, b, k = b, a, n - k
            if k == 0:
                return m.node(("k", a), keys[a])
            if k == n:
                return m.node(("k", b), keys[b])
            pa, pb = keys[a], keys[b]
            return m.node(("e", a, b, k), tuple(pa[i] + (pb[i] - pa[i]) * k / n
                                                for i in range(3)))

        ids = {}
        for i in range(nu + 1):
            for j in range(nv + 1):
                if j == 0:
                    g = edge_node(c[0], c[1], i, nu)
                elif j == nv:
                    g = edge_node(c[3], c[2], i, nu)
                elif i == 0:
                    g = edge_node(c[0], c[3], j, nv)
                elif i == nu:
                    g = edge_node(c[1], c[2], j, nv)
                else:
                    g = m.node(("p", pi, i, j), bil(c, i / nu, j / nv))
                ids[i, j] = g
        pid = PROPS[name][0]
        for i in range(nu):
            for j in range(nv):
                q = [ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1]]
                for el in quad_or_trias(m, q):
                    m.shell.append((m.next_elem, pid, el))
                    groups[m.next_elem] = group_of(name)
                    m.next_elem += 1
    return m, groups


def group_of(name):
    if name.startswith("tower_"):
        return "STRUT_" + name[6:]
    return None


WARP_SPLIT = 0.05   # quads warped more than this (NASTRAN's warp: h / half mean diagonal)


def warp(p):
    d1 = [p[2][i] - p[0][i] for i in range(3)]
    d2 = [p[3][i] - p[1][i] for i in range(3)]
    n = cross(d1, d2)
    ln = norm(n)
    if ln == 0:
        return 1.0
    c = [sum(q[i] for q in p) / 4 for i in range(3)]
    h = abs(dot([p[0][i] - c[i] for i in range(3)], n)) / ln
    return h / (0.25 * (norm(d1) + norm(d2)))


def quad_or_trias(m, q):
    for i in range(4):   # next to a collapsed side: a triangle
        if q[i] == q[(i + 1) % 4]:
            t = [g for k, g in enumerate(q) if k != i]
            return [t] if len(set(t)) == 3 else []
    p = [m.grids[g] for g in q]
    if warp(p) <= WARP_SPLIT:
        return [q]
    if math.dist(p[0], p[2]) <= math.dist(p[1], p[3]):
        return [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
    return [[q[0], q[1], q[3]], [q[1], q[2], q[3]]]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def norm(a):
    return math.sqrt(dot(a, a))


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


# ---- connections: mounts, seats, engine, steering column ----
def near(m, pids, p, r, nmin, plane=None):
    """Grids of elements of the properties pids within r of p (at least the nmin nearest)."""
    cand = set()
    for eid, pid, q in m.shell:
        if pid in pids:
            cand.update(q)
    if plane is not None:   # (axis, value): only grids on that plane
        cand = {g for g in cand if abs(m.grids[g][plane[0]] - plane[1]) < 1e-6}
    ds = sorted((math.dist(m.grids[g], p), g) for g in cand)
    out = [g for d, g in ds if d <= r]
    return out if len(out) >= nmin else [g for d, g in ds[:nmin]]


class Deck:
    def __init__(self, m):
        self.m = m
        self.rbe2 = []      # (eid, gn, [gm])
        self.rbe3 = []      # (eid, ref, [grids])
        self.conm2 = []     # (eid, grid, mass, offset, (I11, I22, I33), comment)
        self.cbar = []      # (eid, pid, ga, gb, v)
        self.cbush = []     # (eid, pid, ga, gb)
        self.special = {}   # id -> comment
        self.coincident = set()


def pids_of(*names):
    return {PROPS[n][0] for n in names}


def connect(m):
    d = Deck(m)
    G = m.grids
    # strut mounts: RBE2 from the mount node to the top plate around it (bolt circle)
    for nid, p, nm, z in ((9001, STRUT_TOP_F, "tower_FL", ZFT),
                          (9002, mirror(STRUT_TOP_F), "tower_FR", ZFT),
                          (9003, STRUT_TOP_R, "tower_RL", ZR),
                          (9004, mirror(STRUT_TOP_R), "tower_RR", ZR)):
        G[nid] = p
        ring = near(m, pids_of(nm), p, 0.05, 4, plane=(2, z))
        d.rbe2.append((nid, nid, ring))
    d.special.update({9001: "front left strut mount", 9002: "front right strut mount",
                      9003: "rear left strut mount", 9004: "rear right strut mount"})
    # seat tracks and the floor point: RBE3 (weighted average of the floor under them)
    seats = ((9101, (-1.45, 0.37, 0.30), ("seat_cm",), [(x, y, 0.31) for x in (-1.14, -1.60)
                                                       for y in (0.20, 0.54)]),
             (9105, (-1.45, -0.37, 0.30), ("seat_cm",), [(x, -y, 0.31) for x in (-1.14, -1.60)
                                                        for y in (0.20, 0.54)]),
             (9102, (-2.25, 0.37, 0.32), ("heel", "rear_floor"),
              [(-2.40, 0.20, 0.315), (-2.40, 0.54, 0.315), (-2.60, 0.20, 0.38),
               (-2.60, 0.54, 0.38)]),
             (9103, (-1.10, 0.20, 0.28), ("floor",),
              [(x, y, 0.25) for x in (-0.95, -1.30) for y in (0.15, 0.35)]))
    for nid, p, names, feet in seats:
        G[nid] = p
        ind = []
        for f in feet:
            for g in near(m, pids_of(*names), f, 0.0, 1):
                if g not in ind:
                    ind.append(g)
        d.rbe3.append((nid, nid, ind))
    d.special.update({9101: "driver seat track", 9105: "front passenger seat track",
                      9102: "rear seat track", 9103: "floor (front footwell)"})
    # steering column: a tube from a bracket on the firewall to the steering wheel
    G[8101] = (-0.55, 0.37, 0.78)
    G[8102] = (-0.76, 0.37, 0.85)
    G[9104] = (-1.00, 0.37, 0.95)
    d.rbe2.append((8101, 8101, near(m, pids_of("cowl"), (X_FW - 0.05, 0.37, 0.80), 0.12, 6)))
    d.cbar += [(8102, 99, 8101, 8102, (0.0, 1.0, 0.0)), (8103, 99, 8102, 9104, (0.0, 1.0, 0.0))]
    d.special.update({9104: "steering wheel", 8101: "steering column bracket"})
    # engine: CONM2 at 8001 rigid to its mount points 8011-8013, CBUSH to the body side
    # points 8021-8023 (coincident), each an RBE2 to the structure under it
    G[8001] = (0.30, 0.0, 0.55)
    mounts = ((8011, (0.30, 0.45, 0.56), "front_rail", (0.30, 0.45, 0.51)),
              (8012, (0.30, -0.45, 0.56), "front_rail", (0.30, -0.45, 0.51)),
              (8013, (-0.24, 0.0, 0.56), "cross", (-0.24, 0.0, 0.51)))
    for nid, p, nm, foot in mounts:
        G[nid] = p
        G[nid + 10] = p
        d.coincident.add((nid, nid + 10))
        d.cbush.append((nid, 98, nid, nid + 10))
        d.rbe2.append((nid + 10, nid + 10, near(m, pids_of(nm), foot, 0.06, 4, plane=(2, 0.51))))
    d.rbe2.append((8001, 8001, [8011, 8012, 8013]))
    d.special.update({8001: "engine and gearbox centre of mass", 8011: "engine mount, left",
                      8012: "engine mount, right", 8013: "engine mount, rear"})
    return d


ENGINE = (185.0, (14.0, 9.0, 13.0))
K_MOUNT = (3.0e6, 5.0e6, 4.0e6, 1.0e3, 1.0e3, 1.0e3)  # per mount: N/m, N m/rad
COLUMN = (0.019, 0.0165)   # steering column tube radii [m]
WHEEL = (6.0, (0.15, 0.08, 0.08))
# Fixed items of the mass budget: (comment, mass, [(grid, offset)] ) -- seats and occupants
# on the seat track spiders at their centres of mass, the tank below the rear seat.
# The sedan's 1442.1 kg is its curb sprung mass: no occupants (OCCUPANT > 0 adds two, at the
# front seats; the trim then makes room for them).
OCCUPANT, SEAT, FUEL, BENCH = 0.0, 18.0, 45.0, 22.0



# ---- mass properties ----
GAUSS4 = [(0.5 - 0.5 / math.sqrt(3), 0.5 - 0.5 / math.sqrt(3)),
          (0.5 + 0.5 / math.sqrt(3), 0.5 - 0.5 / math.sqrt(3)),
          (0.5 + 0.5 / math.sqrt(3), 0.5 + 0.5 / math.sqrt(3)),
          (0.5 - 0.5 / math.sqrt(3), 0.5 + 0.5 / math.sqrt(3))]


def element_points(p):
    """(weight = area share, point) of the element's quadrature."""
    out = []
    if len(p) == 4:
        for u, v in GAUSS4:
            du = [(1 - v) * (p[1][i] - p[0][i]) + v * (p[2][i] - p[3][i]) for i in range(3)]
            dv = [(1 - u) * (p[3][i] - p[0][i]) + u * (p[2][i] - p[1][i]) for i in range(3)]
            x = [(1 - u) * (1 - v) * p[0][i] + u * (1 - v) * p[1][i] + u * v * p[2][i]
                 + (1 - u) * v * p[3][i] for i in range(3)]
            out.append((0.25 * norm(cross(du, dv)), x))
    else:
        a = 0.5 * norm(cross(sub(p[1], p[0]), sub(p[2], p[0])))
        for w in ((4, 1, 1), (1, 4, 1), (1, 1, 4)):
            out.append((a / 3, [sum(w[k] * p[k][i] for k in range(3)) / 6 for i in range(3)]))
    return out


class MassSums:
    """Mass, first moments and the second-moment tensor about the origin."""

    def __init__(self):
        self.m, self.s, self.S = 0.0, [0.0] * 3, [[0.0] * 3 for _ in range(3)]
        self.J = [[0.0] * 3 for _ in range(3)]   # local inertia tensors summed

    def point(self, m, x, inertia=None):
        self.m += m
        for i in range(3):
            self.s[i] += m * x[i]
            for j in range(3):
                self.S[i][j] += m * x[i] * x[j]
        if inertia:
            for i in range(3):
                self.J[i][i] += inertia[i]

    def props(self):
        c = [self.s[i] / self.m for i in range(3)]
        I = [[0.0] * 3 for _ in range(3)]
        for i in range(3):
            for j in range(3):
                Sij = self.S[i][j] - self.m * c[i] * c[j]
                tr = sum(self.S[k][k] - self.m * c[k] * c[k] for k in range(3))
                I[i][j] = (tr if i == j else 0.0) - Sij + self.J[i][j]
        return self.m, c, I


def structure_mass(m, d, sums):
    rho_t = {pid: t * (STEEL[4] if mat == 1 else GLASS[4]) for pid, t, mat, _ in PROPS.values()}
    for eid, pid, q in m.shell:
        for w, x in element_points([m.grids[g] for g in q]):
            sums.point(rho_t[pid] * w, x)
    area = math.pi * (COLUMN[0] ** 2 - COLUMN[1] ** 2)
    for eid, pid, ga, gb, v in d.cbar:    # lumped: half the line mass at each end
        half = STEEL[4] * area * math.dist(m.grids[ga], m.grids[gb]) / 2
        sums.point(half, m.grids[ga])
        sums.point(half, m.grids[gb])


def fixed_masses(m, d):
    """Engine, steering wheel, seats, occupants, fuel, rear bench: the budget's known items."""
    G = m.grids
    d.conm2.append((900001, 8001, ENGINE[0], (0, 0, 0), ENGINE[1], "engine and gearbox"))
    d.conm2.append((900002, 9104, WHEEL[0], (0, 0, 0), WHEEL[1], "steering wheel"))
    e = 900003
    for nid, who in ((9101, "driver"), (9105, "front passenger")):
        d.conm2.append((e, nid, SEAT, (0.05, 0.0, 0.20), (1.0, 1.0, 0.8), "seat, " + who))
        e += 1
        if OCCUPANT:
            d.conm2.append((e, nid, OCCUPANT, (0.10, 0.0, 0.30), (5.0, 5.0, 2.0), who))
            e += 1
    # the tank hangs on straps from the rear rails' and the first cross member's bottoms
    on = set()
    for eid, pid, q in m.shell:
        if pid in pids_of("rear_rail", "seat_cm"):
            on.update(q)
    tank = sorted(g for g in on if abs(G[g][2] - 0.30) < 1e-6 and -3.02 < G[g][0] < -2.45)
    for g in tank:
        d.conm2.append((e, g, FUEL / len(tank), (0, 0, 0), None, "fuel and tank"))
        e += 1
    bench = [g for g in near(m, pids_of("heel"), (-2.40, 0.0, 0.3), 0.6, 4)]
    for g in bench:
        d.conm2.append((e, g, BENCH / len(bench), (0, 0, 0), None, "rear bench"))
        e += 1
    return e


def trim_groups(m):
    """Regions of the body carrying trim: (comment, grids), one mass per grid of each."""
    by = {}
    for eid, pid, q in m.shell:
        for g in q:
            by.setdefault(g, set()).add(pid)
    G = m.grids

    lines = {g for k, g in m.node_of.items() if k[0] in ("k", "e")}

    def pick(names, pred=lambda x, y, z: True):
        """Grids of those panels on their edges and joints (where trim is fastened)."""
        ps = pids_of(*names)
        return sorted(g for g, s in by.items() if s & ps and g in lines and pred(*G[g]))

    return [
        ("front end: bumper, radiator and cooling, lamps", 60,
         pick(("bumper", "rad"), lambda x, y, z: x > 0)),
        ("front fenders, wheelhouse liners, battery", 45, pick(("apron", "upper_rail"))),
        ("dash, instrument panel, HVAC", 50,
         pick(("cowl", "firewall"), lambda x, y, z: z > 0.6)),
        ("front subframe and steering rack", 60,
         pick(("front_rail", "cross"), lambda x, y, z: -0.35 < x < 0.35)),
        ("doors and side glass (at the hinges and latches)", 130,
         pick(("hinge", "b_pillar", "c_pillar"), lambda x, y, z: z < 0.9)),
        ("carpet, deadener, floor trim", 40, pick(("floor", "tunnel", "seat_cm"))),
        ("headliner, roof trim", 12, pick(("roof", "bow", "header"))),
        ("sills: door bottoms and seals, sill trim, jacking points", 15, pick(("sill",))),
        ("pillar trim, curtain airbags", 12, pick(("a_pillar", "roof_rail"))),
        ("underbody: lines, shields, protection", 20, pick(("floor_rail", "rear_rail"))),
        ("parcel shelf, speakers, rear lamps", 15, pick(("parcel", "quarter_rail"))),
        ("trunk: spare wheel, trim, rear bumper", 45,
         pick(("rear_floor", "bumper"), lambda x, y, z: x < -3.0)),
        ("exhaust, heat shields", 30, pick(("tunnel", "floor_rail"))),
    ]


def closest(A, b, x0, total):
    """The group masses nearest (relative to each) to x0 scaled to the total, with A x = b
    and x >= 0: a group driven negative is dropped and the rest solved again."""
    s = total / sum(x0)
    x0 = [v * s for v in x0]
    live = list(range(len(x0)))
    for _ in range(len(x0)):
        # x = x0 + D A^T lam, (A D A^T) lam = b - A x0 over the live groups (others 0)
        r = [b[k] - sum(A[k][j] * x0[j] for j in live) for k in range(len(b))]
        M = [[sum(A[k][j] * x0[j] ** 2 * A[l][j] for j in live) for l in range(len(b))]
             for k in range(len(b))]
        lam = solve(M, r)
        x = [0.0] * len(x0)
        for j in live:
            x[j] = x0[j] + x0[j] ** 2 * sum(A[k][j] * lam[k] for k in range(len(b)))
        neg = [j for j in live if x[j] < 0]
        if not neg:
            return x
        live.remove(min(neg, key=lambda j: x[j] / x0[j]))
    raise SystemExit("gen_sedan_shell.py: no non-negative trim masses meet the targets")


def solve(A, b):
    """Gaussian elimination with partial pivoting (small dense systems)."""
    n = len(b)
    M = [row[:] + [b[i]] for i, row in enumerate(A)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(M[r][c]))
        M[c], M[p] = M[p], M[c]
        for r in range(n):
            if r != c:
                f = M[r][c] / M[c][c]
                M[r] = [M[r][k] - f * M[c][k] for k in range(n + 1)]
    return [M[i][n] / M[i][i] for i in range(n)]


def target_row(sums):
    """m, m x', m z', m x'^2, m y^2, m z'^2 about the target CG (from raw sums), + local I."""
    cx, cz = CG_TARGET[0], CG_TARGET[2]
    s, S, mm = sums.s, sums.S, sums.m
    return [mm, s[0] - mm * cx, s[2] - mm * cz,
            S[0][0] - 2 * cx * s[0] + mm * cx * cx, S[1][1],
            S[2][2] - 2 * cz * s[2] + mm * cz * cz], [sums.J[k][k] for k in range(3)]


def add_conm2(sums, G, grid, mass, off, inertia):
    sums.point(mass, [G[grid][i] + off[i] for i in range(3)], inertia)


STRUCTURE = [0.0]
NAME = ["sedan_shell.bdf"]


def tune(m, d):
    """Trim group masses (non-negative) so mass, CG x, z and Ixx, Iyy, Izz hit the targets."""
    G = m.grids
    base = MassSums()
    structure_mass(m, d, base)
    STRUCTURE[:] = [base.m]
    e = fixed_masses(m, d)
    for _, g, mass, off, inertia, _ in d.conm2:
        add_conm2(base, G, g, mass, off, inertia)
    row, local = target_row(base)
    Ixx, Iyy, Izz = (I_TARGET[k] - local[k] for k in range(3))
    tgt = [M_TARGET, 0.0, 0.0, (Iyy + Izz - Ixx) / 2, (Ixx + Izz - Iyy) / 2,
           (Ixx + Iyy - Izz) / 2]
    groups = trim_groups(m)
    A = [[0.0] * len(groups) for _ in range(6)]
    for j, (_, _, gs) in enumerate(groups):
        s = MassSums()
        for g in gs:
            s.point(1.0 / len(gs), G[g])
        r, _ = target_row(s)
        for k in range(6):
            A[k][j] = r[k]
    rhs = [tgt[k] - row[k] for k in range(6)]
    w = [1.0 / M_TARGET] * 3 + [1.0 / max(abs(t), 1.0) for t in tgt[3:]]
    x = closest([[A[k][j] * w[k] for j in range(len(groups))] for k in range(6)],
                [rhs[k] * w[k] for k in range(6)], [n for _, n, _ in groups], rhs[0])
    budget = []
    for (name, _, gs), mass in zip(groups, x):
        budget.append((name, mass, len(gs)))
        if mass <= 1e-6:
            continue
        for g in gs:
            d.conm2.append((e, g, mass / len(gs), (0, 0, 0), None, name))
            e += 1
    return budget


def mass_properties(m, d):
    s = MassSums()
    structure_mass(m, d, s)
    for _, g, mass, off, inertia, _ in d.conm2:
        add_conm2(s, m.grids, g, mass, off, inertia)
    return s.props()


# ---- checks ----
LIMITS = {"aspect": 12.0, "quad_angle": (25.0, 155.0), "tria_angle": (10.0, 160.0),
          "warp": WARP_SPLIT}


def angles(p):
    n = len(p)
    out = []
    for i in range(n):
        a, b = sub(p[i - 1], p[i]), sub(p[(i + 1) % n], p[i])
        c = dot(a, b) / (norm(a) * norm(b))
        out.append(math.degrees(math.acos(max(-1.0, min(1.0, c)))))
    return out


def quality(m):
    worst = {"aspect": 0.0, "angle_min": 180.0, "angle_max": 0.0, "warp": 0.0,
             "tria_angle_min": 180.0, "tria_angle_max": 0.0, "jacobian_min": 1.0}
    bad = []
    for eid, pid, q in m.shell:
        p = [m.grids[g] for g in q]
        L = [math.dist(p[i], p[(i + 1) % len(p)]) for i in range(len(p))]
        ar = max(L) / min(L)
        an = angles(p)
        worst["aspect"] = max(worst["aspect"], ar)
        if len(p) == 4:
            w = warp(p)
            worst["warp"] = max(worst["warp"], w)
            worst["angle_min"] = min(worst["angle_min"], min(an))
            worst["angle_max"] = max(worst["angle_max"], max(an))
            # Jacobian at the corners: each corner's normal along the element's mean normal
            nm = cross(sub(p[2], p[0]), sub(p[3], p[1]))
            for i in range(4):
                c = cross(sub(p[(i + 1) % 4], p[i]), sub(p[i - 1], p[i]))
                j = dot(c, nm) / (norm(c) * norm(nm))
                worst["jacobian_min"] = min(worst["jacobian_min"], j)
            lo, hi = LIMITS["quad_angle"]
            if w > LIMITS["warp"] or min(an) < lo or max(an) > hi:
                bad.append((eid, "quad angles %.1f-%.1f warp %.3f" % (min(an), max(an), w)))
        else:
            worst["tria_angle_min"] = min(worst["tria_angle_min"], min(an))
            worst["tria_angle_max"] = max(worst["tria_angle_max"], max(an))
            lo, hi = LIMITS["tria_angle"]
            if min(an) < lo or max(an) > hi:
                bad.append((eid, "tria angles %.1f-%.1f" % (min(an), max(an))))
        if ar > LIMITS["aspect"]:
            bad.append((eid, "aspect ratio %.1f" % ar))
    if worst["jacobian_min"] <= 0:
        bad.append((0, "a corner Jacobian <= 0"))
    return worst, bad


def point_on_element(p, x):
    """Whether x lies on the element with corners p (within TOL)."""
    if len(p) == 3:
        n = cross(sub(p[1], p[0]), sub(p[2], p[0]))
        ln = norm(n)
        if abs(dot(sub(x, p[0]), n)) / ln > TOL:
            return False
        for i in range(3):
            e = cross(sub(p[(i + 1) % 3], p[i]), sub(x, p[i]))
            if dot(e, n) < -TOL * ln:
                return False
        return True
    for t in ([p[0], p[1], p[2]], [p[0], p[2], p[3]]):
        if point_on_element(t, x):
            return True
    return False


def check(m, d):
    """Structural checks of what is written; returns (report lines, failures)."""
    rep, fail = [], []
    G = m.grids
    # duplicate grids
    pos = {}
    for g, p in G.items():
        k = tuple(round(c, 6) for c in p)
        if k in pos and (pos[k], g) not in d.coincident and (g, pos[k]) not in d.coincident:
            fail.append("grids %d and %d coincide at %s" % (pos[k], g, k))
        pos.setdefault(k, g)
    # every grid used; one connected structure (shells alone, then with every element)
    used = set()
    parent = {g: g for g in G}

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    def join(gs):
        r = find(gs[0])
        for g in gs[1:]:
            parent[find(g)] = r

    for eid, pid, q in m.shell:
        used.update(q)
        join(q)
    shell_parts = len({find(g) for g in used})
    for _, gn, gm in d.rbe2 + d.rbe3:
        used.update([gn] + gm)
        join([gn] + gm)
    for e in d.cbar:
        used.update(e[2:4])
        join(list(e[2:4]))
    for e in d.cbush:
        used.update(e[2:4])
        join(list(e[2:4]))
    unused = sorted(set(G) - used)
    if unused:
        fail.append("%d grids used by no element (first %d)" % (len(unused), unused[0]))
    parts = len({find(g) for g in G})
    rep.append("connectivity: shells in %d part(s), the whole model in %d" % (shell_parts, parts))
    if shell_parts != 1 or parts != 1:
        fail.append("the model is not one connected structure")
    # free edges: none may lie on another element (a seam that is not joined)
    count = {}
    for eid, pid, q in m.shell:
        for i in range(len(q)):
            e = tuple(sorted((q[i], q[(i + 1) % len(q)])))
            count.setdefault(e, []).append(eid)
    free = [(e, v[0]) for e, v in count.items() if len(v) == 1]
    h = Hash(0.1)
    elem = {}
    for eid, pid, q in m.shell:
        p = [G[g] for g in q]
        elem[eid] = p
        c = [sum(x[i] for x in p) / len(p) for i in range(3)]
        h.add(eid, c)
    seams = 0
    for (a, b), owner in free:
        x = [(G[a][i] + G[b][i]) / 2 for i in range(3)]
        for eid in h.box([c - 0.25 for c in x], [c + 0.25 for c in x]):
            if eid != owner and point_on_element(elem[eid], x):
                seams += 1
                if seams <= 3:
                    fail.append("free edge %d-%d of element %d lies on element %d" %
                                (a, b, owner, eid))
                break
    free_len = sum(math.dist(G[a], G[b]) for (a, b), _ in free)
    rep.append("free edges: %d (%.2f m: openings and flanges), %d on another element"
               % (len(free), free_len, seams))
    multi = sum(1 for v in count.values() if len(v) > 2)
    rep.append("edges shared by three or more elements (panel junctions): %d" % multi)
    worst, bad = quality(m)
    rep.append("quality: aspect ratio <= %.2f, quad angles %.1f-%.1f deg, warp <= %.4f, "
               "tria angles %.1f-%.1f deg, corner Jacobian ratio >= %.3f"
               % (worst["aspect"], worst["angle_min"], worst["angle_max"], worst["warp"],
                  worst["tria_angle_min"], worst["tria_angle_max"], worst["jacobian_min"]))
    for eid, why in bad[:5]:
        fail.append("element %d: %s" % (eid, why))
    if len(bad) > 5:
        fail.append("... %d elements outside the quality limits" % len(bad))
    for eid, gn, gm in d.rbe2 + d.rbe3:
        if len(set(gm)) < 3 or gn in gm:
            fail.append("spider %d: %d distinct grids" % (eid, len(set(gm))))
    return rep, fail


# ---- output ----
def fmt(v):
    s = "%.5f" % v
    s = s.rstrip("0").rstrip(".") if "." in s else s
    return "0.0" if s in ("-0", "0", "") else s


def write(out, m, d, groups, size, mp, budget, rep):
    mass, cg, I = mp
    w = out.write
    nq = sum(1 for e in m.shell if len(e[2]) == 4)
    w("$ %s -- shell model of the sedan's trimmed body (flexride)\n" % NAME[0])
    # the path from before tools/ was split by role: the line is part of the deck and of its
    # checksum (the bundled modal file and every body checksum in the outputs name it)
    w("$ Generated by tools/gen_sedan_shell.py --size %g; edit the generator, not this file.\n"
      % size)
    w("$ Units: SI (m, kg, s, N). Frame ISO 8855: x forward, y left, z up; origin on the\n")
    w("$ ground below the front axle centre; rear axle at x = -2.757, track 1.500.\n")
    w("$ %d grids (%d DOF), %d CQUAD4, %d CTRIA3, element size %g m.\n"
      % (len(m.grids), 6 * len(m.grids), nq, len(m.shell) - nq, size))
    w("$ Mass %.2f kg, centre of mass (%.4f, %.4f, %.4f) m,\n" % ((mass,) + tuple(cg)))
    w("$ Ixx Iyy Izz %.1f %.1f %.1f, Ixy Ixz Iyz %.1f %.1f %.1f kg m^2 (about the CG;\n"
      % (I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]))
    w("$ targets: the sedan chassis, %.1f kg at (%.3f, %.3f, %.3f), %.0f %.0f %.0f).\n"
      % ((M_TARGET,) + CG_TARGET + I_TARGET))
    w("$ Node ids read by the vehicle model:\n")
    for nid in sorted(d.special):
        w("$   %d %s\n" % (nid, d.special[nid]))
    w("$ Named groups ($GROUP NAME ... $END GROUP): STRUT_FL, STRUT_FR, STRUT_RL, STRUT_RR\n")
    w("$ (the strut towers' panels, PSHELL 41-44).\n")
    w("$ Mass budget (kg): engine and gearbox %.1f, steering wheel %.1f, seats 2 x %.1f,\n"
      % (ENGINE[0], WHEEL[0], SEAT))
    w("$   front occupants 2 x %.1f, fuel %.1f, rear bench %.1f; trim (CONM2, tuned):\n"
      % (OCCUPANT, FUEL, BENCH))
    w("$   structure (shells, glass, column) %.2f\n" % STRUCTURE[0])
    for name, mm, n in budget:
        w("$   %-52s %7.2f kg on %d grids\n" % (name, mm, n))
    w("$ Checks (tools/gen_sedan_shell.py):\n")
    for line in rep:
        w("$   %s\n" % line)
    w("SOL 103\nCEND\nBEGIN BULK\n")
    w("PARAM,AUTOSPC,YES\n")
    for mat in (STEEL, GLASS):
        w("MAT1,%d,%.4E,%.4E,%.2f,%.1f\n" % mat)
    for name, (pid, t, mat, comment) in sorted(PROPS.items(), key=lambda kv: kv[1][0]):
        w("$ %s\n" % comment)
        w("PSHELL,%d,%d,%.5g,%d,,%d\n" % (pid, mat, t, mat, mat))
    w("$ steering column\nPBARL,99,1,,TUBE\n,%.5g,%.5g\n" % COLUMN)
    w("$ engine mounts (N/m, N m/rad)\nPBUSH,98,K,%s\n" % ",".join("%.4E" % k for k in K_MOUNT))
    w("$ grids\n")
    for g in sorted(m.grids):
        p = m.grids[g]
        w("GRID,%d,,%s,%s,%s\n" % (g, fmt(p[0]), fmt(p[1]), fmt(p[2])))
    w("$ shells\n")
    cur = None
    for eid, pid, q in sorted(m.shell, key=lambda e: (groups.get(e[0]) or "", e[0])):
        g = groups.get(eid)
        if g != cur:
            if cur:
                w("$END GROUP\n")
            if g:
                w("$GROUP %s\n" % g)
            cur = g
        card = "CQUAD4" if len(q) == 4 else "CTRIA3"
        w("%s,%d,%d,%s\n" % (card, eid, pid, ",".join(str(x) for x in q)))
    if cur:
        w("$END GROUP\n")
    w("$ spiders: strut mounts, engine mounts, steering column bracket (RBE2); seat tracks\n")
    w("$ and floor point (RBE3, equal weights on translations)\n")
    for eid, gn, gm in d.rbe2:
        w(card_lines("RBE2,%d,%d,123456" % (eid, gn), gm, 5))
    for eid, ref, gs in d.rbe3:
        w(card_lines("RBE3,%d,,%d,123456,1.0,123" % (eid, ref), gs, 2))
    for eid, pid, ga, gb, v in d.cbar:
        w("CBAR,%d,%d,%d,%d,%.1f,%.1f,%.1f\n" % ((eid, pid, ga, gb) + v))
    for eid, pid, ga, gb in d.cbush:
        w("CBUSH,%d,%d,%d,%d,,,,0\n" % (eid, pid, ga, gb))
    w("$ masses: engine, steering wheel, seats, occupants, fuel, trim (CONM2, kg)\n")
    last = None
    for eid, g, mass, off, inertia, comment in d.conm2:
        if comment != last:
            w("$ %s\n" % comment)
            last = comment
        line = "CONM2,%d,%d,,%.6g" % (eid, g, mass)
        if any(off) or inertia:
            line += ",%s,%s,%s" % tuple(fmt(c) if c else "" for c in off)
        if inertia:
            line += "\n,%.4g,,%.4g,,,%.4g" % inertia
        w(line + "\n")
    w("ENDDATA\n")


def card_lines(head, grids, first):
    """A card with a list of grids: `first` on the first line after head, then 8 a line."""
    fields = head.split(",")
    out, line = [], fields[:]
    room = 9 - len(fields) if first else 0
    items = [str(g) for g in grids]
    line += items[:room]
    out.append(",".join(line))
    rest = items[room:]
    for i in range(0, len(rest), 8):
        out.append("," + ",".join(rest[i:i + 8]))
    return "\n".join(out) + "\n"


def generate(size):
    keys.clear()
    key_at.clear()
    patches.clear()
    build()
    split_patches()
    m, groups = mesh(size)
    for g, p in m.grids.items():   # the coordinates as written
        m.grids[g] = tuple(float(fmt(c)) for c in p)
    d = connect(m)
    budget = tune(m, d)
    mp = mass_properties(m, d)
    rep, fail = check(m, d)
    return m, d, groups, budget, mp, rep, fail


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", type=float, default=SIZE_DEFAULT)
    ap.add_argument("--coarse", action="store_true")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("-o", "--output")
    a = ap.parse_args()
    size = SIZE_COARSE if a.coarse else a.size
    if not 0.005 <= size <= 0.5:
        sys.exit("gen_sedan_shell.py: --size: expected 0.005 to 0.5 m, found %g" % size)
    m, d, groups, budget, mp, rep, fail = generate(size)
    mass, cg, I = mp
    rep.insert(0, "%d grids, %d DOF, %d shells" % (len(m.grids), 6 * len(m.grids), len(m.shell)))
    rep.append("mass %.2f kg (target %.1f), CG (%.4f, %.4f, %.4f) (target %.3f, %.3f, %.3f)"
               % ((mass, M_TARGET) + tuple(cg) + CG_TARGET))
    rep.append("Ixx Iyy Izz %.1f %.1f %.1f (target %.0f %.0f %.0f)"
               % ((I[0][0], I[1][1], I[2][2]) + I_TARGET))
    if abs(mass - M_TARGET) > 1e-3 * M_TARGET or math.dist(cg, CG_TARGET) > 0.005:
        fail.append("mass properties off their targets")
    if any(abs(I[k][k] - I_TARGET[k]) > 0.02 * I_TARGET[k] for k in range(3)):
        fail.append("inertia off its targets by more than 2 %")
    if a.check or fail:
        for line in rep:
            sys.stderr.write("gen_sedan_shell.py: %s\n" % line)
    if fail:
        for line in fail:
            sys.stderr.write("gen_sedan_shell.py: check failed: %s\n" % line)
        sys.exit(1)
    if a.output:
        NAME[0] = a.output.replace("\\", "/").split("/")[-1]
        with open(a.output, "w") as f:
            write(f, m, d, groups, size, mp, budget, rep)
    else:
        write(sys.stdout, m, d, groups, size, mp, budget, rep)


if __name__ == "__main__":
    main()
