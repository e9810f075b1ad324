/* The K&C rig inside the library: one axle of the vehicle on ODE with its static solver, the
 * geometry of a wheel (kc_geom.c), the rig report (kc_report.c), the files (kc_out.c). */
#ifndef FLEXRIDE_KC_INTERNAL_H
#define FLEXRIDE_KC_INTERNAL_H

#include "flexride/kc.h"
#include "vehicle_internal.h"

#define FR_KC_CURV_DZ 1e-3 /* parallel travel either side of design for d MR/dz [m] */

/* Quantities of a wheel, left-wheel formulas on the mirrored vectors (right: y -> -y). */
enum {
  FR_KQ_CAMBER, /* [deg] */
  FR_KQ_TOE,
  FR_KQ_CASTER,
  FR_KQ_KPI,
  FR_KQ_TRAIL, /* [mm] */
  FR_KQ_SCRUB,
  FR_KQ_WCX, /* wheel centre from design, mirrored (dy outboard +) [mm] */
  FR_KQ_WCY,
  FR_KQ_WCZ,
  FR_KQ_L,  /* strut seat distance [m] */
  FR_KQ_CX, /* the design contact point carried by the knuckle, mirrored, vehicle frame [m] */
  FR_KQ_CY,
  FR_KQ_CZ,
  FR_KQ_COUNT
};

/* One axle on the rig. */
typedef struct frKcRig {
  const frVehicleModel *m;
  int axle;
  dWorldID world;
  frVehicle *v;
  frStatic *st;
  frStaticSpec spec; /* design: wheel centres held at their design heights */
  double wc0[2][3];  /* design wheel centres, left and right [m] */
  double r_c0[2][3]; /* design contact points in the knuckles' frames [m] */
  int have0[FR_KC_TEST_COUNT];
  double dq0[FR_KC_TEST_COUNT][2][FR_KQ_COUNT]; /* d quantity / d test value at design */
  double dh0[FR_KC_TEST_COUNT][2];              /* d wheel load / d test value at design */
  double fs0[2];                                /* spring force at design [N] */
  double fz0[2];          /* wheel loads at design [N] (0 until the design is solved) */
  double q0[FR_KQ_COUNT]; /* the left wheel's quantities at design (parallel test) */
  double mr_pm[2];        /* its motion ratio at design + and - FR_KC_CURV_DZ, NaN: none */
  double rch_pm[2];       /* its roll centre height there [mm], NaN: none */
} frKcRig;

/* Geometry of wheel s (0 left, 1 right) of the rig in its present pose. */
void fr_kc_geom(const frKcRig *k, int s, double q[FR_KQ_COUNT]);
/* Both wheels' quantities and their rates along the pose rates dx (per unit test value). */
void fr_kc_geom_rates(frKcRig *k, const double *dx, double q[2][FR_KQ_COUNT],
                      double dq[2][FR_KQ_COUNT]);
/* A row's geometry from q and the rates dq along a travel with dz/dt = dzdt. */
void fr_kc_row_fill(const frKcRig *k, int s, const double *q, const double *dq, double dzdt,
                    frKcRow *r);
/* Kinematic roll centre height [mm] from the carried contact point P and its rate v along
 * the travel: P_y v_y / v_z (mirrored, y from the centreline), above P. */
double fr_kc_rch(const double *q, const double *dq);
/* Strut seat distance of corner i [m]. */
double fr_kc_strut_length(const frKcRig *k, int i);
/* The tangent along the test's own value at the present (design) equilibrium, for the report. */
frStatus fr_kc_design(frKcRig *k, int test, frError *err);
void fr_kc_report_start(frKcAxle *a);
void fr_kc_report(const frKcRig *k, const frKcResult *res, frKcAxle *a);
/* The roll stiffness of the axle without its anti-roll bar (NaN where it has none). */
frStatus fr_kc_roll_no_arb(const frVehicleModel *m, int axle, frKcResult *res, frError *err);
/* Corner i's linkage at the present pose away from a lock, else status naming it; and the
 * checks of the increment solved at test value p (spec sp): each corner's linkage away
 * from a lock, its bushings within range, the wheel load near design where the test holds
 * the wheels at design height; FR_ERR_NUMERIC naming the corner and the element (kc_check.c). */
frStatus fr_kc_check_linkage(const frKcRig *k, const frStaticSpec *sp, int i, frStatus status,
                             frError *err);
frStatus fr_kc_check_row(const frKcRig *k, int test, double p, const frStaticSpec *sp,
                         const frStaticInfo *info, frError *err);
/* The rig of one axle of m (gravity as in a run, the chassis held, the wheel centres held). */
frStatus fr_kc_rig_make(frKcRig *k, const frVehicleModel *m, int axle, frError *err);
void fr_kc_rig_free(frKcRig *k);
/* The static spec at test value p, and its rate d spec / d p (rate may be NULL). */
void fr_kc_spec(const frKcRig *k, int test, double p, frStaticSpec *sp, frStaticSpec *rate);

#endif
