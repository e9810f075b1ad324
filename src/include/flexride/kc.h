/* Suspension kinematics and compliance (K&C): the corners of a vehicle model, built on ODE
 * as for a run, with the body held fixed and the wheel centres driven (or loaded) through a
 * test; each increment solved to static equilibrium (springs, stops, anti-roll bar and
 * bushings active, or ideal joints in place of the bushings for pure kinematics). Results
 * per increment and wheel (angles in degrees, lengths in mm as the column names say), the
 * rig report's gradients per axle, and the files (kc.csv, summary.json, PNG plots).
 * Definitions and signs: the README's K&C section (kc-definitions of the reference). ODE
 * belongs to the host (see flexride/vehicle.h). */
#ifndef FLEXRIDE_KC_H
#define FLEXRIDE_KC_H

#include <stddef.h>

#include "flexride/flexride.h"
#include "flexride/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum frKcTest {
  FR_KC_PARALLEL, /* both wheels of the axle through the travel together */
  FR_KC_OPPOSITE, /* left up, right down by the same travel (roll) */
  FR_KC_STEER,    /* rack travel, wheels held at design height */
  FR_KC_LATERAL,  /* lateral force at the contact patch, outboard + */
  FR_KC_BRAKING,  /* longitudinal force at the contact patch, forward + (braking -) */
  FR_KC_TRACTION, /* longitudinal force at the wheel centre, forward + */
  FR_KC_ALIGNING, /* torque about the vertical at the wheel, toe-out + (left +z, right -z) */
  FR_KC_TEST_COUNT
} frKcTest;
/* "parallel" ... "aligning"; and the test of a name, or -1. */
const char *fr_kc_test_name(int test);
int fr_kc_test_find(const char *name);

typedef struct frKcOptions {
  unsigned axles;     /* bit 0 front, bit 1 rear (0: every axle the vehicle has) */
  unsigned tests;     /* bit per frKcTest (0: all that apply) */
  double travel[3];   /* wheel travel from, to, step [m] (default -0.08, 0.08, 0.001) */
  double rack[3];     /* rack travel from, to, step [m] (default -0.03, 0.03, 0.001) */
  double force;       /* force tests: -force .. force [N] (default 2000) */
  double torque;      /* aligning: -torque .. torque [N m] (default 200) */
  int load_steps;     /* increments each side of zero of a force test (default 10) */
  int rigid_joints;   /* 1: ideal joints for the bushings */
  double brake_front; /* front share of the braking force (anti-dive, anti-lift) (0.7) */
} frKcOptions;
void fr_kc_options_default(frKcOptions *o);

/* One increment of one wheel. */
typedef struct frKcRow {
  int test, corner;
  double travel_mm; /* wheel-centre travel from design [mm] */
  double rack_mm;   /* rack travel [mm] */
  double force;     /* applied force [N] (aligning: torque [N m]) */
  double camber_deg, toe_deg, caster_deg, kpi_deg;
  double trail_mm, scrub_mm;
  double wc_d_mm[3]; /* wheel centre from design: dx, dy (outboard +),
                        dz [mm] */
  double strut_length_mm;
  double motion_ratio;        /* -dL/dz along the test's travel (parallel for
                                 steer and force tests) [-] */
  double wheel_rate_N_per_mm; /* d(wheel load)/dz, the same way */
  double wheel_load_N;        /* vertical force the rig puts on the wheel [N] */
  double rch_mm;              /* kinematic roll centre height [mm] */
} frKcRow;

/* The rig report of one axle (NaN where its test did not run). */
typedef struct frKcAxle {
  int on;
  double bump_steer_deg_per_m, bump_camber_deg_per_m, caster_change_deg_per_m;
  double caster_range_deg;                 /* max - min over the parallel travel */
  double camber_range_deg;                 /* max - min over the parallel travel */
  double wheel_rate_N_per_mm;              /* at design, parallel travel */
  double ride_rate_N_per_mm;               /* in series with the tire's vertical stiffness */
  double spring_wheel_rate_N_per_mm;       /* spring rate x motion ratio^2 at design */
  double rch_mm;                           /* roll centre height at design */
  double rch_migration_mm_per_mm;          /* its change per mm of parallel travel */
  double roll_stiffness_Nm_per_deg;        /* opposite travel at design */
  double roll_stiffness_no_arb_Nm_per_deg; /* the same without the anti-roll bar */
  double anti_dive_pct, anti_lift_pct, anti_squat_pct;
  double lat_toe_deg_per_kN, lat_camber_deg_per_kN, lat_wc_dy_mm_per_kN;
  double brake_toe_deg_per_kN, brake_caster_deg_per_kN, brake_wc_dx_mm_per_kN;
  double trac_toe_deg_per_kN, trac_wc_dx_mm_per_kN;
  double align_toe_deg_per_100Nm;
  double steer_toe_deg_per_mm; /* toe per mm of rack travel at centre */
} frKcAxle;

typedef struct frKcResult {
  frKcOptions opt;
  size_t nrow;
  frKcRow *row;
  frKcAxle axle[2];
  double f_res, m_res, g_res; /* largest residuals reached: force [N], moment [N m], joints */
  int iterations;             /* Newton iterations, all increments */
  double wall_s;              /* wall time of the solves [s] */
  int failed;                 /* 1: an increment failed (failure holds its message) */
  frError failure;
  char vehicle[1024];
} frKcResult;

/* Run the tests of o on the model m. On a failure at an increment (a joint that cannot
 * close, a strut outside its length range: FR_ERR_INPUT; an increment past what the rig can
 * trust, the linkage at or past a lock, a bushing beyond its range, a held wheel's load far
 * off design: FR_ERR_NUMERIC) *out still holds the increments solved before it, and the
 * error names the corner, the joint or element and the travel. Hard points whose design
 * pose is at a lock: FR_ERR_INPUT before any solve. Options outside their range:
 * FR_ERR_USAGE naming the option. */
frStatus fr_kc_run(const frVehicleModel *m, const frKcOptions *o, frKcResult **out, frError *err);
void fr_kc_result_free(frKcResult *r);
/* The files of a result: fr_kc_write (flexride_app, flexride/app.h). */

#ifdef __cplusplus
}
#endif
#endif
