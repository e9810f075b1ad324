/* Independent kinematic reference of a strut corner, for the tests:
 * a Newton solve of the loop-closure equations, no ODE and no flexride source (libm and
 * flexbody/fb_math.h only), against which the K&C of the ODE corners is checked.
 *
 * MODEL (ideal joints, body fixed). Lower arm: a revolute about the axis lca_front ->
 * lca_rear. Ball joint at lca_ball between arm and knuckle. Strut: the design line
 * strut_lower -> strut_top is fixed in the knuckle (the tube); the rod slides in it without
 * relative rotation and its top is a spherical joint at strut_top on the body, so the
 * knuckle's strut line passes through strut_top (2 equations). Tie rod (front) or toe link
 * (rear): |link_outer (knuckle) - link_inner (body)| stays at its design length, the inner
 * point moved by rack_shift along vehicle y. The wheel centre and spin axis are fixed in the
 * knuckle; the wheel centre is driven vertically, z = design z + travel, free in x and y.
 *
 * UNKNOWNS AND EQUATIONS. theta (the arm's rotation about its unit pivot axis a, from
 * design) and the knuckle's rotation R (from design); the knuckle maps a design point p to
 * x(p) = B(theta) + R (p - lca_ball), B(theta) = the arm's ball point. Four residuals:
 *   r0 = x(wheel_centre)_z - wheel_centre_z - travel
 *   r1 = |x(link_outer) - link_inner'| - |link_outer - link_inner|  (inner' = rack-shifted)
 *   r2,3 = (R n_i) . (strut_top - x(strut_lower)), n_1, n_2 unit normals of the design strut
 * Analytic Jacobian (rotation increments dw applied on the left, R <- exp([dw]) R), a
 * continuation from design (first the rack shift at zero travel in steps of at most 5 mm,
 * then the travel in steps of at most 10 mm with a tangent predictor, halving a step that
 * fails down to 0.1 mm), each step converged to |r|_inf <= 1e-13 m (or to the rounding floor
 * below 1e-12 m).
 *
 * DEFINITIONS (left-wheel formulas; ISO 8855, x forward, y left, z up; angles in degrees,
 * lengths in mm unless noted). For the RIGHT wheel the hard points are mirrored (y -> -y),
 * the corner is solved in the vehicle frame, and every formula below is applied to the
 * mirrored vectors (each y component of s, k, W, C, G and of the rates negated), so a
 * symmetric suspension reports the same numbers left and right.
 *   s  = R s0, unit spin axis outboard, s0 = normalize(tan(toe0), 1, -tan(camber0)).
 *   k  = strut_top - B, the steer axis (lower ball joint to strut top), through B.
 *   camber = atan2(-s_z, s_y)           toe = atan2(s_x, s_y)   (toe-in positive)
 *   caster = atan2(-k_x, k_z)           KPI = atan2(-k_y, k_z)
 *   W  = x(wheel_centre); wc dx, dy, dz = W - W_design (dy outboard positive).
 *   C  = the contact point: the LOWEST POINT OF THE WHEEL CIRCLE (radius r, in the wheel
 *        plane through W normal to s): C = W + r * unit(s s_z - e_z). (Not W - r e_z: that
 *        gives a design scrub of 41.39 mm against the table's 52.63 mm.)
 *   ground plane: the horizontal plane z = C_z through the current contact point.
 *   G  = B + t k with G_z = C_z: the steer axis' ground point.
 *   h  = (s_y, -s_x, 0) / |.|, the wheel's heading along its ground line (forward);
 *   l  = (-h_y, h_x, 0), lateral outboard in the ground plane.
 *   trail = (G - C) . h   positive when the axis meets the ground ahead of the contact.
 *   scrub = (C - G) . l   positive when the axis meets the ground inboard of the contact.
 *        At zero toe h = e_x, l = e_y: trail = G_x - C_x, scrub = C_y - G_y. The table fixes
 *        only the design values 69.75 / 52.63 mm (zero toe), so the projection on the
 *        wheel's heading is a choice (ISO 8855's, along and across the wheel's ground line);
 *        on vehicle axes instead the E90 gives at -80 / +80 mm trail 66.81 / 71.69 and scrub
 *        55.96 / 48.69 mm against the heading values 68.80 / 70.08 and 53.49 / 50.98 mm.
 *   strut length L = |strut_top - x(strut_lower)|.
 *   motion ratio MR = -dL/dtravel, exact from the solved tangent dq/dtravel = J^-1 e0:
 *        MR = (strut_top - x_l) / L . dx_l/dtravel, x_l = x(strut_lower).
 *        (It reproduces all five tabulated MR to the printed digits, within 4.1e-5.)
 *   roll centre height RCH = P_y * v_y / v_z [mm] ("C_y dC_y/dC_z of the contact point carried
 *        by the knuckle"): P = x(C_0), the knuckle MATERIAL point that is at the contact point
 *        C_0 of the design pose (travel 0, rack 0; the lowest point of the wheel circle there),
 *        carried to the current pose; v = dP/dtravel = dB/dtheta dtheta' + w' x (P - B), exact
 *        from the tangent. P_y is measured from the vehicle centreline (y = 0); the height is
 *        above P itself (the front-view line through P normal to v meets y = 0 at P_z + RCH);
 *        P_z differs from the current ground C_z by under 0.001 mm over +-80 mm (E90).
 *        NOT the material point at the current contact C (E90: 248.46 / -328.41 mm at -80 /
 *        +80) and NOT the moving geometric contact dC/dtravel (248.82 / -328.00).
 *        E90 exact values 248.2533, 130.2028, 2.7803, -144.1341, -328.6494 mm: the table's
 *        -328.7 at +80 is the central difference over +-1 mm (-328.6585; +-0.5 mm: -328.6517),
 *        the exact derivative rounds to -328.6 (0.05 mm off the printed figure).
 *
 * STATUS. KCREF_NO_CLOSURE when Newton finds no solution on the path from design (a link
 * that cannot reach, a singular Jacobian, a step larger than half a radian); the optional
 * strut_min / strut_max [m] (0: none) give KCREF_STRUT_RANGE.
 *
 * BUNDLED REAR STRUT CORNER (vehicles/corners/strut_rear.yaml, kcref_strut_rear(); left
 * wheel, rigid joints, toe link held, r = 0.3186 m):
 *   travel camber    toe      caster   KPI      dx_wc  dy_wc   MR      RCH    trail  scrub  strut
 *   mm     deg       deg      deg      deg      mm     mm      -       mm     mm     mm     mm
 *   -80     0.7140   1.1657  -1.6670   8.6474   1.20  -11.30  0.9000  317.8  -6.50  37.72  558.98
 *   -40    -0.5193   0.6921  -1.7657  10.0070   0.68   -3.65  0.9178  220.4  -6.73  37.32  522.64
 *     0    -1.5000   0.1000  -1.8779  11.1292   0.00    0.00  0.9406  121.2  -6.79  36.84  485.49
 *    40    -2.1939  -0.6561  -2.0066  11.9836  -0.90   -0.18  0.9689   16.8  -6.64  36.23  447.32
 *    80    -2.5371  -1.6442  -2.1560  12.5113  -2.14   -4.15  1.0036  -97.5  -6.27  35.45  407.89
 *   (negative caster and trail: the strut top is 20 mm ahead of the ball joint; trail and
 *   scrub on the wheel's heading, see above.)
 *
 * E90 FRONT (kcref_e90_front(), the table of kc-definitions.md, reproduced at every travel):
 *   exact camber -0.506335 / -1.416542 / -2 / -2.144538 / -1.642206 deg, toe 2.081190 /
 *   0.933026 / 0 / -0.863811 / -1.856361 deg, MR 0.922119 / 0.952426 / 0.991472 / 1.042259 /
 *   1.111177, RCH 248.2533 / 130.2028 / 2.7803 / -144.1341 / -328.6494 mm, trail 68.80 /
 *   69.36 / 69.75 / 69.97 / 70.08 mm, scrub 53.49 / 53.13 / 52.63 / 51.95 / 50.98 mm, strut
 *   length 559.22 / 521.76 / 482.91 / 442.29 / 399.30 mm at -80 / -40 / 0 / 40 / 80 mm. The
 *   loop folds (no closure) above +201.9 mm and below -325.2 mm of travel, and at a rack
 *   shift below -0.1149 m (toe -51.1 deg: the tie rod normal to the path of its outer point
 *   about the steer axis).
 */
#ifndef KC_REFERENCE_H
#define KC_REFERENCE_H

typedef enum {
  KCREF_OK = 0,
  KCREF_BAD_INPUT = 1,   /* non-finite value, coincident axis points, radius <= 0 */
  KCREF_NO_CLOSURE = 2,  /* the loop cannot close at that travel */
  KCREF_STRUT_RANGE = 3, /* the strut length left [strut_min, strut_max] */
} kcrefStatus;

typedef enum { KCREF_LEFT = 0, KCREF_RIGHT = 1 } kcrefSide;

/* A strut corner: LEFT-side hard points [m], vehicle frame (x fwd, y left, z up). */
typedef struct {
  double lca_front[3], lca_rear[3]; /* lower arm body pivots (the revolute axis) */
  double lca_ball[3];               /* lower ball joint (arm - knuckle) */
  double strut_top[3];              /* strut top mount (body) */
  double strut_lower[3];            /* strut lower point on the knuckle */
  double link_inner[3];             /* tie rod inner (rack) / toe link inner (body) */
  double link_outer[3];             /* tie rod / toe link outer (knuckle) */
  double wheel_centre[3];
  double camber_deg, toe_deg;  /* static camber and toe (toe-in positive) [deg] */
  double wheel_radius;         /* for the contact point, trail, scrub and RCH [m] */
  double rack_shift;           /* link_inner moved along VEHICLE y [m] (both corners) */
  double strut_min, strut_max; /* optional strut length range [m], 0 = none */
} kcrefCorner;

/* One solved position (see the definitions above). */
typedef struct {
  double travel; /* [m] */
  double camber_deg, toe_deg, caster_deg, kpi_deg;
  double trail_mm, scrub_mm;
  double wc_dx_mm, wc_dy_mm, wc_dz_mm; /* dy outboard positive */
  double strut_length_mm;
  double motion_ratio; /* -dL/dtravel */
  double rch_mm;
  /* vehicle-frame vectors of the solved corner (right wheel: not mirrored) [m] */
  double contact[3], wheel_centre[3], spin_axis[3], steer_axis[3], steer_ground[3];
  double arm_ball[3];        /* the arm's ball point = knuckle's ball point */
  double contact_carried[3]; /* the knuckle point at the design contact, in this pose */
  /* its d/dtravel [-]: the RCH's v; carried_rate[0] / carried_rate[2] is dC_x/dC_z of the
     anti-dive formula */
  double carried_rate[3];
  double arm_angle;           /* theta [rad], right-handed about unit(lca_rear - lca_front) as
                                 solved (the mirrored points for the right wheel) */
  double rot[3][3], trans[3]; /* knuckle pose: design point p -> rot p + trans */
  double dstate_dtravel[4];   /* dtheta/dtravel, dw/dtravel [1/m] */
  double residual;            /* |r|_inf of the closure at the solution [m] */
  int iterations;             /* Newton iterations, all continuation steps */
} kcrefResult;

/* Solves the corner at a travel [m]; out is zeroed and filled on KCREF_OK. */
kcrefStatus kcref_solve(const kcrefCorner *c, kcrefSide side, double travel, kcrefResult *out);

/* n solves at from + i * step; returns how many succeeded (the first failure's status in
 * *status, KCREF_OK when all did). */
int kcref_sweep(const kcrefCorner *c, kcrefSide side, double from, double step, int n,
                kcrefResult *out, kcrefStatus *status);

const char *kcref_status_text(kcrefStatus st);

/* The BMW E90 front MacPherson of docs/kc-reference.md (= the hard points
 * of vehicles/corners/macpherson_front.yaml), camber -2, toe 0, r 0.3186 m. */
void kcref_e90_front(kcrefCorner *c);

/* The bundled rear strut corner, vehicles/corners/strut_rear.yaml: camber -1.5, toe 0.1,
 * r 0.3186 m (the toe link as the link). */
void kcref_strut_rear(kcrefCorner *c);

#endif
