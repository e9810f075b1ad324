#!/usr/bin/env python3
"""Generate vehicles/sedan_body.bdf: a beam-frame model of the sedan's trimmed body.

Box-section beams for rails, sills, pillars, roof rails, cross members, tunnel and strut
towers; rod diagonals standing for the shear stiffness of the floor, roof, dash and glass
panels; the engine as a CONM2 on three CELAS2 mounts through an RBE2; trim masses as CONM2s
distributed so that mass, centre of mass and inertia match the sedan chassis. SI units,
ISO 8855 frame (x forward, y left, z up, origin on the ground below the front axle centre).

usage: python3 tools/scripts/gen_sedan_body.py > vehicles/sedan_body.bdf
       python3 tools/scripts/gen_sedan_body.py --pivots > vehicles/sedan_body_pivots.bdf
       python3 tools/scripts/gen_sedan_body.py --links > vehicles/sedan_body_links.bdf
(--pivots: the same body with a grid at each lower-arm pivot hard point, 9201-9208, joined
by an RBE2 bracket to the nearest frame grid, for a vehicle's body.attachments; --links: the
pivots too, and a grid at each tie rod / toe link inner joint, 9301-9304, and at each
anti-roll bar link point, 9311-9314, bracketed the same way.)
"""
import math
import sys

# Targets: the sedan chassis (vehicles/sedan.yaml; reference vehicle-data.md).
M_TARGET = 1442.1
CG_TARGET = (-1.371, 0.0, 0.51)
I_TARGET = (572.0, 2487.0, 2768.0)

SEG = 0.26  # longest beam element [m]

nodes = {}      # id -> (x, y, z)
node_at = {}    # rounded coordinates -> id
elems = []      # (eid, pid, ga, gb, v, group)
springs = []    # (eid, k, g1, c1, g2, c2)
masses = []     # (eid, grid, m, (I11, I22, I33), group)
groups = {}     # element id -> group name
next_node = [1]
next_elem = [1]


def node(p, nid=None):
    key = tuple(round(c, 4) for c in p)
    if key in node_at:
        return node_at[key]
    if nid is None:
        nid = next_node[0]
        next_node[0] += 1
    nodes[nid] = tuple(p)
    node_at[key] = nid
    return nid


def mirror(p):
    return (p[0], -p[1], p[2])


def orient(a, b):
    d = [b[i] - a[i] for i in range(3)]
    L = math.sqrt(sum(c * c for c in d))
    return (1.0, 0.0, 0.0) if abs(d[2]) > 0.8 * L else (0.0, 0.0, 1.0)


def member(points, pid, group=None, both=True, seg=SEG):
    """A polyline of beams, subdivided; mirrored to the right side when both."""
    for side in ((0, 1) if both else (0,)):
        pts = [mirror(p) if side else p for p in points]
        for a, b in zip(pts[:-1], pts[1:]):
            L = math.dist(a, b)
            n = max(1, math.ceil(L / seg - 1e-9))
            prev = node(a)
            for k in range(1, n + 1):
                q = tuple(a[i] + (b[i] - a[i]) * k / n for i in range(3))
                cur = node(q)
                eid = next_elem[0]
                next_elem[0] += 1
                g = group.replace("@", "R" if side else "L") if group else None
                elems.append((eid, pid, prev, cur, orient(a, b), g))
                prev = cur


def cross(x, z, ys, pid, group=None):
    """A cross member at x, z through the lateral stations ys (left side, mirrored)."""
    pts = [(x, y, z) for y in ys] + [(x, -y, z) for y in reversed(ys[:-1])] if ys[-1] == 0 \
        else [(x, y, z) for y in ys] + [(x, -y, z) for y in reversed(ys)]
    member(pts, pid, group, both=False)


def diag(a, b, pid, group=None, both=True):
    for p in (a, b):
        assert tuple(round(c, 4) for c in p) in node_at, "diagonal end %s is not a node" % (p,)
    member([a, b], pid, group, both, seg=10.0)


def panel(p00, p10, p11, p01, pid, both=True):
    """Shear panel as an X of rods between four existing corner points."""
    diag(p00, p11, pid, None, both)
    diag(p10, p01, pid, None, both)


# ---- structure (left side given, mirrored) ----
X_ST_F, X_ST_R = 0.02, -2.757
# front rails, kick-down to the floor rails
member([(0.80, 0.45, 0.45), (0.30, 0.45, 0.45), (0.12, 0.45, 0.45), (X_ST_F, 0.45, 0.45),
        (-0.08, 0.45, 0.45), (-0.30, 0.45, 0.42), (-0.45, 0.45, 0.40), (-0.55, 0.40, 0.25)], 1)
# upper rails (shotgun) from the radiator support to the hinge pillars
member([(0.70, 0.62, 0.65), (0.30, 0.62, 0.74), (0.12, 0.62, 0.79), (X_ST_F, 0.62, 0.80),
        (-0.08, 0.62, 0.81), (-0.45, 0.72, 0.85)], 6)
# radiator support verticals
member([(0.80, 0.45, 0.45), (0.70, 0.62, 0.65)], 5)
# sills, hinge, A, B, C pillars, roof rails
member([(-0.45, 0.72, 0.30), (-0.85, 0.72, 0.30), (-1.10, 0.72, 0.30), (-1.45, 0.72, 0.30),
        (-1.60, 0.72, 0.30), (-1.80, 0.72, 0.30), (-2.25, 0.72, 0.30), (-2.35, 0.72, 0.30)], 2)
member([(-0.45, 0.72, 0.30), (-0.45, 0.72, 0.40), (-0.45, 0.72, 0.80), (-0.45, 0.72, 0.85)], 6)
member([(-0.45, 0.72, 0.85), (-1.05, 0.65, 1.38)], 6)
member([(-1.05, 0.65, 1.38), (-1.60, 0.64, 1.42), (-2.35, 0.62, 1.38)], 7)
member([(-1.60, 0.72, 0.30), (-1.60, 0.70, 0.95), (-1.60, 0.64, 1.42)], 6)
member([(-2.35, 0.72, 0.30), (-2.35, 0.68, 0.95)], 6)
member([(-2.35, 0.62, 1.38), (-2.90, 0.64, 0.95)], 6)
# quarter (belt) rail to the rear end, rear rails, rear end panel
member([(-2.35, 0.68, 0.95), (-2.757, 0.64, 0.95), (-2.90, 0.64, 0.95), (-3.65, 0.60, 0.85)], 7)
member([(-2.25, 0.40, 0.25), (-2.45, 0.50, 0.40), (-2.657, 0.50, 0.40), (X_ST_R, 0.50, 0.40),
        (-2.857, 0.50, 0.40), (-3.30, 0.50, 0.40), (-3.70, 0.50, 0.40)], 1)
member([(-3.70, 0.50, 0.40), (-3.65, 0.60, 0.85)], 5)
# floor rails and tunnel
FLOOR_X = (-0.55, -0.85, -1.10, -1.45, -1.80, -2.25)
member([(x, 0.40, 0.25) for x in FLOOR_X], 3)
member([(-0.45, 0.0, 0.40)] + [(x, 0.0, 0.35) for x in FLOOR_X], 4, both=False)
# cross members: bumpers, subframe, dash, floor, heelboard, parcel shelf, roof bows
cross(0.80, 0.45, [0.45, 0.0], 12)
cross(0.70, 0.65, [0.62, 0.0], 8)
cross(X_ST_F, 0.45, [0.45, 0.0], 5)
cross(-0.30, 0.42, [0.45, 0.0], 5)
cross(-0.45, 0.85, [0.72, 0.62, 0.37, 0.0], 5)   # cowl
cross(-0.45, 0.40, [0.72, 0.45, 0.0], 5)          # dash lower / toe board
cross(-0.70, 0.80, [0.72, 0.37, 0.0], 13)         # instrument panel beam
for x in (-0.85, -1.45, -2.25):
    member([(x, 0.72, 0.30), (x, 0.40, 0.25), (x, 0.0, 0.35)], 5)
cross(-1.05, 1.38, [0.65, 0.0], 8)
cross(-1.60, 1.42, [0.64, 0.0], 8)
cross(-2.35, 1.38, [0.62, 0.0], 8)
cross(X_ST_R, 0.95, [0.64, 0.55, 0.0], 5)         # parcel shelf / strut brace
cross(-3.70, 0.40, [0.50, 0.0], 12)
cross(-3.65, 0.85, [0.60, 0.0], 8)
cross(-2.45, 0.40, [0.50, 0.0], 5)                # rear seat pan
# the IP beam is carried by the hinge pillars
member([(-0.70, 0.72, 0.80), (-0.45, 0.72, 0.80)], 5)

# ---- strut towers (named groups) ----
# The tower tops (mount nodes 9001-9004) lie at the vehicle's strut-top hard points: each
# corner file's strut_top (left side) plus its axle's offset in vehicles/sedan.yaml; the
# vehicle model checks that every mount node is at its hard point when it couples the body.
def hard_point(strut_top, offset):
    return tuple(strut_top[i] + offset[i] for i in range(3))


# vehicles/corners/macpherson_front.yaml strut_top; vehicles/sedan.yaml front offset
STRUT_TOP_F = hard_point((-0.08382, 0.54102, 0.46863), (0.0, 0.0, 0.3057))
# vehicles/corners/strut_rear.yaml strut_top; vehicles/sedan.yaml rear offset
STRUT_TOP_R = hard_point((0.02, 0.56, 0.50), (-2.757, 0.0, 0.3077))
for side in (1.0, -1.0):
    s = "L" if side > 0 else "R"
    top = (STRUT_TOP_F[0], STRUT_TOP_F[1] * side, STRUT_TOP_F[2])
    node(top, 9001 if side > 0 else 9002)
    for x in (0.12, -0.08):
        member([(x, 0.45 * side, 0.45), top], 10, "STRUT_F" + s, both=False, seg=10)
        member([(x, 0.62 * side, 0.79 if x > 0 else 0.81), top], 10, "STRUT_F" + s, both=False,
               seg=10)
    member([(X_ST_F, 0.45 * side, 0.45), top], 10, "STRUT_F" + s, both=False, seg=10)
    top = (STRUT_TOP_R[0], STRUT_TOP_R[1] * side, STRUT_TOP_R[2])
    node(top, 9003 if side > 0 else 9004)
    for x in (-2.657, -2.857):
        member([(x, 0.50 * side, 0.40), top], 10, "STRUT_R" + s, both=False, seg=10)
    member([(X_ST_R, 0.64 * side, 0.95), top], 10, "STRUT_R" + s, both=False, seg=10)
    member([(X_ST_R, 0.50 * side, 0.40), top], 10, "STRUT_R" + s, both=False, seg=10)

# ---- shear panels as rod diagonals ----
F = lambda x, y: (x, y, 0.25)
for a, b in zip(FLOOR_X[:-1], FLOOR_X[1:]):
    panel((a, 0.40, 0.25), (b, 0.40, 0.25), (b, 0.0, 0.35), (a, 0.0, 0.35), 9)
for a, b in ((-0.45, -0.85), (-0.85, -1.45), (-1.45, -2.25)):
    aa = (a, 0.72, 0.30) if a != -0.45 else (-0.45, 0.72, 0.30)
    panel(aa, (b, 0.72, 0.30), (b, 0.40, 0.25), (a if a != -0.45 else -0.55, 0.40, 0.25), 9)
panel((-1.05, 0.65, 1.38), (-1.60, 0.64, 1.42), (-1.60, 0.0, 1.42), (-1.05, 0.0, 1.38), 9)
panel((-1.60, 0.64, 1.42), (-2.35, 0.62, 1.38), (-2.35, 0.0, 1.38), (-1.60, 0.0, 1.42), 9)
panel((-0.45, 0.72, 0.85), (-1.05, 0.65, 1.38), (-1.05, 0.0, 1.38), (-0.45, 0.0, 0.85), 11)
panel((-2.35, 0.62, 1.38), (-2.90, 0.64, 0.95), (X_ST_R, 0.0, 0.95), (-2.35, 0.0, 1.38), 11)
panel((-0.45, 0.72, 0.85), (-0.45, 0.72, 0.40), (-0.45, 0.0, 0.40), (-0.45, 0.0, 0.85), 9)
panel((X_ST_R, 0.64, 0.95), (X_ST_R, 0.50, 0.40), (-3.70, 0.50, 0.40), (-3.65, 0.60, 0.85), 9)
cross(X_ST_R, 0.40, [0.50, 0.0], 5)
panel((-2.45, 0.50, 0.40), (X_ST_R, 0.50, 0.40), (X_ST_R, 0.0, 0.40), (-2.45, 0.0, 0.40), 9)

# ---- measurement nodes ----
def attach(nid, p, to, pid=14):
    node(p, nid)
    for q in to:
        member([q, p], pid, None, both=False, seg=10)

attach(9101, (-1.45, 0.37, 0.30), [(-1.45, 0.40, 0.25), (-1.45, 0.20, 0.30)])
attach(9102, (-2.25, 0.37, 0.32), [(-2.25, 0.40, 0.25), (-2.25, 0.20, 0.30)])
attach(9103, (-1.10, 0.20, 0.28), [(-1.10, 0.40, 0.25), (-1.10, 0.0, 0.35)])
node((-1.00, 0.37, 0.95), 9104)
member([(-0.70, 0.37, 0.80), (-0.85, 0.37, 0.87), (-1.00, 0.37, 0.95)], 15, None, both=False)

# ---- engine on three mounts ----
ENG = node((0.30, 0.0, 0.55), 8001)
mounts = []
for nid, p, rail in ((8011, (0.30, 0.40, 0.55), (0.30, 0.45, 0.45)),
                     (8012, (0.30, -0.40, 0.55), (0.30, -0.45, 0.45)),
                     (8013, (-0.30, 0.0, 0.42), None)):
    nodes[nid] = p  # engine side of the mount
    if rail:        # body side: a bracket from the rail to a node coincident with the mount
        b = nid + 10
        nodes[b] = p
        eid = next_elem[0]
        next_elem[0] += 1
        elems.append((eid, 16, node(rail), b, (0.0, 0.0, 1.0), "ENGINE_MOUNTS"))
    else:           # rear mount: on the subframe cross member
        b = node_at[(-0.3, 0.0, 0.42)]
    mounts.append((nid, b))
K_MOUNT = (3.0e6, 5.0e6, 4.0e6)  # dynamic stiffness per mount [N/m], x y z
for e, b in mounts:
    for c in range(3):
        springs.append((next_elem[0], K_MOUNT[c], e, c + 1, b, c + 1))
        next_elem[0] += 1
ENGINE_MASS, ENGINE_I = 185.0, (14.0, 9.0, 13.0)


# ---- section properties ----
PROPS = {  # pid: (type, dims, comment)
    1: ("BOX", (0.100, 0.120, 0.0020, 0.0020), "front and rear rails"),
    2: ("BOX", (0.100, 0.160, 0.0022, 0.0022), "sills"),
    3: ("BOX", (0.080, 0.060, 0.0016, 0.0016), "floor rails"),
    4: ("BOX", (0.200, 0.120, 0.0014, 0.0014), "tunnel"),
    5: ("BOX", (0.060, 0.080, 0.0016, 0.0016), "cross members"),
    6: ("BOX", (0.080, 0.120, 0.0022, 0.0022), "pillars and upper rails"),
    7: ("BOX", (0.060, 0.080, 0.0016, 0.0016), "roof and quarter rails"),
    8: ("BOX", (0.060, 0.060, 0.0015, 0.0015), "roof bows, headers, end panels"),
    9: ("ROD", (0.0090,), "steel panel shear diagonals"),
    10: ("BOX", (0.080, 0.080, 0.0025, 0.0025), "strut towers"),
    11: ("ROD", (0.0070,), "bonded glass shear diagonals"),
    12: ("BOX", (0.060, 0.100, 0.0020, 0.0020), "bumper beams"),
    13: ("TUBE", (0.030, 0.027), "instrument panel beam"),
    14: ("BOX", (0.040, 0.040, 0.0020, 0.0020), "seat risers and floor brackets"),
    15: ("TUBE", (0.025, 0.022), "steering column"),
    16: ("BOX", (0.050, 0.050, 0.0040, 0.0040), "engine mount brackets"),
}
STEEL = (2.1e11, 8.077e10, 0.3, 7850.0)
GLASS_PID = 11


def section_area(pid):
    t, d, _ = PROPS[pid]
    if t == "ROD":
        return math.pi * d[0] ** 2
    if t == "TUBE":
        return math.pi * (d[0] ** 2 - d[1] ** 2)
    b, h, t1, t2 = d
    return b * h - (b - 2 * t2) * (h - 2 * t1)


# ---- mass tuning: structural (lumped) mass, engine, then trim masses ----
def lumped():
    m = {}
    for eid, pid, ga, gb, v, g in elems:
        L = math.dist(nodes[ga], nodes[gb])
        half = STEEL[3] * section_area(pid) * L / 2
        m[ga] = m.get(ga, 0.0) + half
        m[gb] = m.get(gb, 0.0) + half
    return m


def sums(pm, local):
    """Sum of m, m x', m z', m x'^2, m y^2, m z'^2 about the target CG, plus local inertia."""
    s = [0.0] * 6
    for nid, m in pm.items():
        x, y, z = nodes[nid]
        xp, zp = x - CG_TARGET[0], z - CG_TARGET[2]
        for k, v in enumerate((1, xp, zp, xp * xp, y * y, zp * zp)):
            s[k] += m * v
    return s


def targets(local):
    Ixx, Iyy, Izz = (I_TARGET[k] - local[k] for k in range(3))
    Sxx = (Iyy + Izz - Ixx) / 2
    Syy = (Ixx + Izz - Iyy) / 2
    Szz = (Ixx + Iyy - Izz) / 2
    return [M_TARGET, 0.0, 0.0, Sxx, Syy, Szz]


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


def nnls(A, b):
    """Non-negative least squares (Lawson-Hanson active set) for a small system."""
    m, n = len(A), len(A[0])
    x, P = [0.0] * n, []
    def grad(x):
        r = [b[i] - sum(A[i][j] * x[j] for j in range(n)) for i in range(m)]
        return [sum(A[i][j] * r[i] for i in range(m)) for j in range(n)]
    for _ in range(3 * n):
        w = grad(x)
        cand = [j for j in range(n) if j not in P and w[j] > 1e-12]
        if not cand:
            break
        P.append(max(cand, key=lambda j: w[j]))
        while True:
            AtA = [[sum(A[i][p] * A[i][q] for i in range(m)) for q in P] for p in P]
            Atb = [sum(A[i][p] * b[i] for i in range(m)) for p in P]
            z = solve(AtA, Atb)
            if all(v > 0 for v in z):
                x = [0.0] * n
                for k, p in enumerate(P):
                    x[p] = z[k]
                break
            alpha = min(x[p] / (x[p] - z[k]) for k, p in enumerate(P) if z[k] <= 0)
            for k, p in enumerate(P):
                x[p] += alpha * (z[k] - x[p])
            P = [p for p in P if x[p] > 1e-12]
    return x


# trim-mass groups: lists of nodes sharing one mass value each
def pick(pred):
    return [n for n, p in nodes.items() if pred(*p) and n < 8000]


TRIM_GROUPS = [
    ("front end (bumper, radiator, lamps)", pick(lambda x, y, z: x > 0.65)),
    ("dash and instrument panel", pick(lambda x, y, z: abs(x + 0.70) < 0.01 and z > 0.7)),
    ("front floor, seats", pick(lambda x, y, z: -1.5 < x < -0.8 and z < 0.36)),
    ("rear floor, rear seat, fuel tank", pick(lambda x, y, z: -2.5 < x < -2.0 and z < 0.45)),
    ("sills and doors", pick(lambda x, y, z: abs(y) > 0.69 and z < 0.96 and -2.4 < x < -0.4)),
    ("roof, headliner", pick(lambda x, y, z: z > 1.3)),
    ("trunk, spare wheel, rear end", pick(lambda x, y, z: x < -3.2)),
    ("front subframe and suspension cradle", pick(lambda x, y, z: -0.35 < x < 0.35 and z < 0.46)),
    ("rear quarters and parcel shelf", pick(lambda x, y, z: -3.0 < x < -2.6 and z > 0.8)),
    ("front fenders, lamps, wheelhouse trim", pick(lambda x, y, z: x > 0.2 and abs(y) > 0.44)),
    ("rear lamps, bumper corners, quarter trim", pick(lambda x, y, z: x < -2.9 and abs(y) > 0.49)),
    ("sill trim and door bottoms", pick(lambda x, y, z: abs(y) > 0.69 and z < 0.35)),
    ("underbody: floor pan, exhaust, heat shields", pick(lambda x, y, z: z < 0.36 and abs(y) < 0.45)),
]


def tune():
    pm = lumped()
    pm[ENG] = pm.get(ENG, 0.0) + ENGINE_MASS
    pm[9104] = pm.get(9104, 0.0) + 6.0
    local = [ENGINE_I[k] + (0.15, 0.08, 0.08)[k] for k in range(3)]
    base = sums(pm, local)
    tgt = targets(local)
    rhs = [tgt[k] - base[k] for k in range(6)]
    A = [[0.0] * len(TRIM_GROUPS) for _ in range(6)]
    for j, (_, ns) in enumerate(TRIM_GROUPS):
        s = sums({n: 1.0 for n in ns}, None)
        for k in range(6):
            A[k][j] = s[k]
    # scale rows so that each equation counts alike
    w = [1.0 / M_TARGET, 1.0 / M_TARGET, 1.0 / M_TARGET] + [1.0 / max(abs(t), 1.0) for t in tgt[3:]]
    As = [[A[k][j] * w[k] for j in range(len(TRIM_GROUPS))] for k in range(6)]
    bs = [rhs[k] * w[k] for k in range(6)]
    x = nnls(As, bs)
    return pm, x


def coord(v, exact):
    """A grid coordinate: 4 decimals; the mount nodes as given (the hard points' digits)."""
    s = "%.4f" % v
    return repr(round(v, 10)) if exact and float(s) != round(v, 10) else s


# Lower-arm pivot hard points of the corner files (left side; vehicle frame with the axle
# offsets of vehicles/sedan_flex.yaml): (id left, id right, x, y, z).
PIVOTS = [
    (9201, 9203, 0.27051, 0.34544, -0.05969 + 0.3057),    # front lca_front
    (9202, 9204, -0.04318, 0.37338, -0.12573 + 0.3057),   # front lca_rear
    (9205, 9207, 0.20 - 2.757, 0.33, -0.08 + 0.3077),     # rear lca_front
    (9206, 9208, -0.20 - 2.757, 0.33, -0.08 + 0.3077),    # rear lca_rear
]


# The tie rod's and toe link's inner joints and the anti-roll bar link points of the corner
# files, placed the same way (the links' grids 9301-9304, the bars' 9311-9314).
LINKS = [
    (9301, 9302, -0.2, 0.2, -0.05 + 0.3057),              # front tierod_inner
    (9303, 9304, -0.22 - 2.757, 0.33, -0.04 + 0.3077),    # rear toe_inner
    (9311, 9312, 0.0, 0.60, -0.10 + 0.3057),              # front arb_link
    (9313, 9314, 0.0 - 2.757, 0.60, -0.10 + 0.3077),      # rear arb_link
]


def pivot_cards(out, points=PIVOTS, eid=900100):
    """A grid at each point, an RBE2 (all six DOFs) to the nearest frame grid (ids < 8000)."""
    frame = [(nid, p) for nid, p in nodes.items() if nid < 8000]
    for left, right, x, y, z in points:
        for nid, p in ((left, (x, y, z)), (right, (x, -y, z))):
            near = min(frame, key=lambda kv: (math.dist(kv[1], p), kv[0]))[0]
            eid += 1
            out("GRID,%d,,%s,%s,%s\n" % ((nid,) + tuple(repr(round(c, 10)) for c in p)))
            out("RBE2,%d,%d,123456,%d\n" % (eid, near, nid))


def main():
    links = "--links" in sys.argv[1:]
    pivots = links or "--pivots" in sys.argv[1:]
    pm, x = tune()
    out = sys.stdout.write
    out("$ %s -- beam-frame model of the sedan's trimmed body (flexride)\n"
        % ("sedan_body_links.bdf" if links else
           "sedan_body_pivots.bdf" if pivots else "sedan_body.bdf"))
    # the path from before tools/ was split by role: the line is part of the deck and of its
    # checksum (the bundled modal file and every body checksum in the outputs name it)
    out("$ Generated by tools/gen_sedan_body.py; edit the generator, not this file.\n")
    out("$ Units: SI (m, kg, s, N). Frame ISO 8855: x forward, y left, z up; origin on the\n")
    out("$ ground below the front axle centre; rear axle at x = -2.757, track 1.500.\n")
    out("$ Mass %.1f kg, centre of mass (%.3f, %.3f, %.3f) m, Ixx Iyy Izz %.0f %.0f %.0f kg m^2\n"
        % ((M_TARGET,) + CG_TARGET + I_TARGET))
    out("$ (targets of the sedan chassis; trim masses are CONM2 1000+).\n")
    out("$ Node ids read by the vehicle model:\n")
    out("$   9001 front left strut mount     9002 front right strut mount\n")
    out("$   9003 rear left strut mount      9004 rear right strut mount\n")
    out("$   (the strut mounts at the strut-top hard points of vehicles/sedan.yaml)\n")
    out("$   9101 driver seat track          9102 rear seat track\n")
    out("$   9103 floor (front footwell)     9104 steering wheel\n")
    out("$   8001 engine centre of mass (CONM2 on RBE2 to mounts 8011-8013, CELAS2 to 8021-8023)\n")
    out("$ Named groups ($GROUP NAME ... $END GROUP): STRUT_FL, STRUT_FR, STRUT_RL, STRUT_RR\n")
    out("$ (strut tower beams), ENGINE_MOUNTS (mount brackets).\n")
    out("$ Rod diagonals (PBARL ROD, pids 9 and 11) stand for the shear stiffness of the floor,\n")
    out("$ roof, dash and rear panels and of the bonded glass.\n")
    # a complete input file: cut short of its ENDDATA, the reader reports it truncated
    out("SOL 103\nCEND\nBEGIN BULK\n")
    out("PARAM,AUTOSPC,YES\n")
    out("MAT1,1,%.4E,%.4E,%.2f,%.1f\n" % STEEL)
    for pid, (t, d, comment) in sorted(PROPS.items()):
        out("$ %s\n" % comment)
        dims = ",".join("%.5g" % v for v in d)
        out("PBARL,%d,1,,%s\n,%s\n" % (pid, t, dims))
    out("$ grids\n")
    for nid in sorted(nodes):
        p = nodes[nid]
        exact = 9001 <= nid <= 9004
        out("GRID,%d,,%s,%s,%s\n" % ((nid,) + tuple(coord(c, exact) for c in p)))
    out("$ beams\n")
    cur = None
    for eid, pid, ga, gb, v, g in elems:
        if g != cur:
            if cur:
                out("$END GROUP\n")
            if g:
                out("$GROUP %s\n" % g)
            cur = g
        out("CBAR,%d,%d,%d,%d,%.1f,%.1f,%.1f\n" % (eid, pid, ga, gb, v[0], v[1], v[2]))
    if cur:
        out("$END GROUP\n")
    out("$ engine: CONM2 at 8001, rigid to its mounts, CELAS2 mount springs (N/m)\n")
    out("CONM2,%d,%d,,%.2f,,,,\n,%.2f,,%.2f,,,%.2f\n" % (900001, ENG, ENGINE_MASS, ENGINE_I[0],
                                                       ENGINE_I[1], ENGINE_I[2]))
    out("$ steering wheel\n")
    out("CONM2,900003,9104,,6.0,,,,\n,0.15,,0.08,,,0.08\n")
    out("RBE2,%d,%d,123456,%s\n" % (900002, ENG, ",".join(str(e) for e, b in mounts)))
    for eid, k, g1, c1, g2, c2 in springs:
        out("CELAS2,%d,%.4E,%d,%d,%d,%d\n" % (eid, k, g1, c1, g2, c2))
    out("$ trim and non-structural masses (CONM2, kg per node)\n")
    eid = 1000
    for (name, ns), m in zip(TRIM_GROUPS, x):
        if m <= 1e-6 or not ns:
            continue
        out("$ %s: %d nodes x %.3f kg\n" % (name, len(ns), m))
        for n in sorted(ns):
            eid += 1
            out("CONM2,%d,%d,,%.5f\n" % (eid, n, m))
    if pivots:
        out("$ lower-arm pivot grids 9201-9208 (FL front, rear; FR; RL; RR), RBE2 to the frame\n")
        pivot_cards(out)
    if links:
        out("$ tie rod / toe link inner grids 9301-9304 and anti-roll bar link grids 9311-9314\n")
        out("$ (FL, FR, RL, RR), RBE2 to the frame\n")
        pivot_cards(out, LINKS, 900200)
    out("ENDDATA\n")


if __name__ == "__main__":
    main()
