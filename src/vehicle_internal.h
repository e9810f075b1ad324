/* Internal model and data of the rigid vehicle: corner templates, force elements, and the
 * ODE-side state of a built vehicle (tires and road features: tire_internal.h,
 * road_internal.h). Not part of the public plugin API. */
#ifndef FLEXRIDE_VEHICLE_INTERNAL_H
#define FLEXRIDE_VEHICLE_INTERNAL_H

#include "flexride/config.h"
#include "flexride/vehicle.h"
#include "road_internal.h"
#include "tire_internal.h"

#define FR_CURVE_MAX 32
#define FR_HP_MAX 12
#define FR_POINT_MAX 8
#define FR_CORNER_COUNT 4

/* ---- force elements ---- */
typedef struct frSpringModel {
  double rate;        /* linear rate [N/m] (used when ncurve == 0) */
  double free_length; /* length at zero force, preload excluded [m] */
  double preload;     /* force added at every length, compression + [N] */
  size_t ncurve;      /* points of the force-deflection curve (0: linear) */
  double curve[FR_CURVE_MAX * 2]; /* [deflection from free length m, force N] rows */
} frSpringModel;
/* Spring force, compression positive [N], at length L [m]. */
double fr_spring_force(const frSpringModel *s, double length);

typedef struct frDamperModel {
  size_t n;                   /* curve points */
  double curve[FR_CURVE_MAX * 2]; /* [velocity m/s (extension +), force N] rows, v ascending */
} frDamperModel;
/* Damper force, extension positive [N], at extension velocity v [m/s]; linear beyond ends. */
double fr_damper_force(const frDamperModel *d, double v);

typedef struct frStopModel {
  double clearance; /* travel from design before contact [m] */
  double k1;        /* linear rate [N/m] */
  double k3;        /* cubic rate [N/m^3] */
  double c;         /* damping when engaged [N s/m] */
} frStopModel;
/* Stop force [N] (>= 0) at penetration beyond the clearance, given travel [m] into the stop
 * and its rate [m/s]. */
double fr_stop_force(const frStopModel *s, double travel, double rate);

typedef struct frBushingModel {
  double k[6]; /* stiffness x y z [N/m], rx ry rz [N m/rad], in the bushing frame */
  double c[6]; /* damping x y z [N s/m], rx ry rz [N m s/rad] */
} frBushingModel;
/* Bushing load in its frame: d[6] relative displacement (translation, small rotation), w[6]
 * relative velocity; f[6] = -(K d + C w) is the load on the second body [N, N m]. */
void fr_bushing_load(const frBushingModel *b, const double d[6], const double w[6], double f[6]);

typedef struct frArbModel {
  double k;   /* torsional stiffness of the bar [N m/rad] */
  double c;   /* torsional damping [N m s/rad] */
  double arm; /* lever arm length [m] */
} frArbModel;
/* Vertical force on the left link [N] (the right gets the opposite) for link heights dz_l,
 * dz_r relative to the chassis from design [m] and their rates [m/s]. */
double fr_arb_force(const frArbModel *a, double dz_l, double dz_r, double vz_l, double vz_r);

/* Loaders of the force elements from a vehicle or corner file. */
frStatus fr_spring_load(frCfg m, frSpringModel *s, frError *err);
/* 1 if the inertia {Ixx Iyy Izz Ixy Ixz Iyz} [kg m^2] is positive definite with principal
 * moments that obey the triangle inequality (each at most the sum of the other two). */
int fr_inertia_valid(const double I[6]);
/* The same for principal moments I read at key of m: an input error at its mark if not. */
frStatus fr_inertia_check(frCfg m, const char *key, const double I[3], frError *err);
#define FR_WHEELBASE_TOL 1e-3 /* wheelbase against the wheel centres [m] */
frStatus fr_damper_load(frCfg m, frDamperModel *d, frError *err);
frStatus fr_stop_load(frCfg m, frStopModel *s, frError *err);
frStatus fr_bushing_read(frCfg m, frBushingModel *b, frError *err);
frStatus fr_arb_read(frCfg m, frArbModel *a, frError *err);
/* Piecewise-linear curve of rows [x, y], linear beyond the ends. */
double fr_curve_eval(const double *curve, size_t n, double x);
/* Input check: the first column of a curve read from key ascends strictly. */
frStatus fr_curve_check(frCfg m, const char *key, const double *curve, size_t n, frError *err);

/* ---- corners ---- */
/* Hard points, common index list; a template uses a subset (names in its ops). */
enum {
  FR_HP_WHEEL_CENTRE, FR_HP_LCA_FRONT, FR_HP_LCA_REAR, FR_HP_LCA_BALL, FR_HP_STRUT_TOP,
  FR_HP_STRUT_LOWER, FR_HP_LINK_INNER, FR_HP_LINK_OUTER, FR_HP_ARB_LINK, FR_HP_COUNT
};
typedef struct frCornerModel frCornerModel;
typedef struct frCornerOps {
  const char *name;                    /* template name in vehicle files */
  const char *hp_names[FR_HP_COUNT];   /* YAML key per hard point (NULL: unused) */
  const char *link_name;               /* "tie rod" or "toe link" */
  int steerable;                       /* 1 if the link's inner end is the steering rack */
} frCornerOps;
extern const frCornerOps fr_corner_macpherson_ops, fr_corner_strut_rear_ops;
const frCornerOps *fr_corner_ops_find(const char *name);

typedef struct frBodyModel {
  double mass;    /* [kg] */
  double inertia[3]; /* moments about the CG along vehicle axes [kg m^2] */
  double products[3]; /* off-diagonal inertia entries Ixy Ixz Iyz [kg m^2] (chassis) */
  double cg[3];   /* centre of mass, vehicle frame [m] */
} frBodyModel;

struct frCornerModel {
  const frCornerOps *ops; /* template */
  int side;               /* +1 left, -1 right */
  double hp[FR_HP_COUNT][3]; /* hard points, vehicle frame [m] */
  double spin[3];         /* unit spin axis, outboard [-] */
  double camber_deg, toe_deg; /* static camber and toe [deg] */
  frBodyModel lca, knuckle, rod, wheel; /* bodies */
  frSpringModel spring;
  frDamperModel damper;
  frStopModel bump, rebound;
  frBushingModel top_mount; /* bushing frame: z along the strut axis */
  int lca_bushed;           /* 1: lower arm on two bushings instead of a revolute */
  frBushingModel lca_bushing; /* each pivot; frame x along the pivot axis, z up */
  double strut_min, strut_max; /* strut seat distance range [m] */
  double strut_design;    /* design seat distance [m] */
  frTireParams tire;
  int driven;             /* 1 if drive torque acts on this wheel */
};

typedef struct frMeasPoint {
  char name[32];  /* driver_seat, rear_seat, steering_wheel, floor */
  double r[3];    /* vehicle frame [m] */
} frMeasPoint;

struct frVehicleModel {
  char path[1024];
  frBodyModel chassis;
  frCornerModel corner[FR_CORNER_COUNT]; /* FL FR RL RR */
  frArbModel arb[2];                     /* front, rear */
  int arb_on[2];
  size_t npoint;
  frMeasPoint point[FR_POINT_MAX];
  double wheelbase;  /* [m] */
  void *resolved;    /* json_t * resolved values of the vehicle file */
};

/* Read a corner file into the left and right corners of an axle (hard points shifted by
 * offset[3]); overrides (NULL-terminated or NULL) are applied to it after a key prefix of skip
 * characters (fr_doc_set_at); names[2] are the corner names for messages. resolved gets a
 * json_t *. */
frStatus fr_corner_file_load(const char *path, const char *const *overrides, size_t skip,
                             const double offset[3], const char *names[2], frCornerModel *left,
                             frCornerModel *right, void **resolved, frError *err);
/* fr_vehicle_model_load with overrides whose first skip characters are a key prefix naming
 * the vehicle in an enclosing document ("vehicle." in a scenario's --set), named in messages. */
frStatus fr_vehicle_model_load_at(const char *path, const char *const *overrides, size_t skip,
                                  frVehicleModel **out, frError *err);

/* ---- the built vehicle ---- */
typedef struct frCornerData {
  dBodyID lca, knuckle, rod; /* the wheel's translation and camber ride on the knuckle */
  dJointID j_lca, j_ball, j_slider, j_link;
  dJointID j_hold;          /* wheel-centre height servo (linear motor) for quasi-static use */
  double hold_z;            /* target wheel-centre height, world [m] */
  double r_top_rod[3];      /* strut top in the rod frame [m] */
  double r_low_knuckle[3];  /* strut lower point in the knuckle frame [m] */
  double r_arb_lca[3];      /* anti-roll bar link point in the LCA frame [m] */
  double r_piv_lca[2][3];   /* lower-arm pivots (front, rear) in the LCA frame [m] */
  double r_wc_knuckle[3];   /* wheel centre in the knuckle frame [m] */
  double r_spin_knuckle[3]; /* spin axis (outboard) in the knuckle frame [-] */
  double spin_rate;         /* wheel spin about the left-pointing axis, forward + [rad/s] */
  double spin_inertia;      /* wheel inertia about its spin axis [kg m^2] */
  double drive_torque;      /* [N m] */
  frTireState tire;         /* relaxation state */
  frCornerOut out;          /* last forces */
} frCornerData;

struct frVehicle {
  const frVehicleModel *model;
  dWorldID world;
  dBodyID chassis;
  dJointID j_fix;           /* chassis-to-world hold, or 0 */
  double offset[3];         /* placement of the vehicle frame in the world [m] */
  double r_mount[FR_MOUNT_COUNT][3];   /* top mounts, chassis frame [m] */
  double r_point[FR_POINT_MAX][3];     /* measurement points, chassis frame [m] */
  double r_arb_chassis[FR_CORNER_COUNT][3]; /* ARB link points, chassis frame [m] */
  double r_wc_chassis[FR_CORNER_COUNT][3];  /* design wheel centres, chassis frame [m] */
  double R_mount[FR_MOUNT_COUNT][3][3]; /* top mount bushing frames: rows x y z in the
                                           chassis frame, z along the strut [-] */
  double R_lca[FR_CORNER_COUNT][3][3];  /* lower-arm bushing frames, x along the pivots [-] */
  double r_piv_chassis[FR_CORNER_COUNT][2][3]; /* lower-arm pivots, chassis frame [m] */
  frCornerData c[FR_CORNER_COUNT];
  frBodyPointFn point_fn;   /* body point function (rigid default) */
  void *point_user;
  double damper_scale;      /* [-] */
  double ground_speed;      /* world frame speed over the ground, along world x [m/s] */
  double road_shift;        /* distance the world frame has travelled [m] */
  double load_force[3];     /* constant chassis load, world [N] */
  double load_torque[3];    /* constant chassis torque, world [N m] */
};

/* Step stages, one file each (sim_contact.c, sim_tire.c, sim_suspension.c, sim_world.c). */
void fr_stage_contact(frVehicle *v, const frRoad *road);
void fr_stage_tire(frVehicle *v, double h);
void fr_stage_suspension(frVehicle *v);
frStatus fr_stage_world(frVehicle *v, double t, double h, frError *err);
void fr_vehicle_corner_forces(frVehicle *v, int i);
void fr_vehicle_arb_forces(frVehicle *v);
/* Helpers on ODE bodies. */
void fr_body_point_world(dBodyID b, const double r[3], double p[3], double v[3]);
/* ODE's 3x4 row-major rotation R times r, and its transpose times r. */
static inline void fr_ode_rot(const dReal *R, const double r[3], double o[3]) {
  for (int k = 0; k < 3; k++) o[k] = R[4 * k] * r[0] + R[4 * k + 1] * r[1] + R[4 * k + 2] * r[2];
}
static inline void fr_ode_rot_t(const dReal *R, const double r[3], double o[3]) {
  for (int k = 0; k < 3; k++) o[k] = R[k] * r[0] + R[4 + k] * r[1] + R[8 + k] * r[2];
}
/* Wheel centre position and velocity, world [m, m/s]; spin axis pointing to the vehicle's
 * left, world [-]. */
void fr_wheel_centre(const frVehicle *v, int i, double p[3], double vel[3]);
void fr_wheel_axis_left(const frVehicle *v, int i, double s[3]);
void fr_vehicle_rigid_point(const frVehicle *v, int id, const double r0[3], double pos[3],
                            double vel[3], void *user);

#endif
