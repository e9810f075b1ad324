/* Internal model and data of the rigid vehicle: corner templates, force elements, and the
 * ODE-side state of a built vehicle (tires and road features: tire_internal.h,
 * road_internal.h). Not part of the public plugin API. */
#ifndef FLEXRIDE_VEHICLE_INTERNAL_H
#define FLEXRIDE_VEHICLE_INTERNAL_H

#include <stdint.h>

#include "flexbody/fb_math.h"
#include "flexbody/modal_body.h"
#include "flexride/config.h"
#include "flexride/vehicle.h"
#include "road_internal.h"
#include "tire_internal.h"

#define FR_CURVE_MAX 32
#define FR_HP_MAX 12
#define FR_POINT_MAX 8
#define FR_CORNER_COUNT 4
#define FR_CORNER_JOINT_MAX 8 /* ODE joints a template builds per corner, link and hold aside */

typedef struct frCornerModel frCornerModel;

/* ---- force elements ---- */
/* A force element is an implementation from its kind's registry (force_element.c), chosen by
 * the "model:" key of the element's mapping, and that implementation's own parameters behind
 * a pointer (ops->size bytes of plain data, so a copy is a memcpy; owned by the model that
 * holds the element, freed with it). The kind's struct adds the common part that callers
 * read (free length, clearance, linear rates), which the implementation's read fills. The
 * force maps a deflection x[dim] and its rate v[dim] to a force f[dim]. */
enum {
  FR_FORCE_SPRING,
  FR_FORCE_DAMPER,
  FR_FORCE_STOP,
  FR_FORCE_BUSHING,
  FR_FORCE_ARB,
  FR_FORCE_KINDS
};
typedef struct frForceOps {
  const char *name; /* "model:" value in the element's mapping */
  int kind;         /* FR_FORCE_* */
  int dim;          /* components of x, v and f (1; 6 for a bushing) */
  size_t size;      /* bytes of the parameters */
  /* The implementation's keys of mapping m into p (size bytes, zeroed) and the common part of
     the kind's struct elem; file:line:col errors. */
  frStatus (*read)(frCfg m, void *elem, void *p, frError *err);
  /* Force f[dim] at deflection x[dim] and rate v[dim]. */
  void (*force)(const void *p, const double *x, const double *v, double *f);
  /* optional: its derivatives df/dx and df/dv [dim x dim, row-major], analytic. NULL: central
     differences (fr_force_deriv). */
  void (*deriv)(const void *p, const double *x, const double *v, double *dfdx, double *dfdv);
  /* optional: a check of the parameters read, at mapping m; NULL: none. */
  frStatus (*check)(frCfg m, const void *p, frError *err);
} frForceOps;
typedef struct frForceElem {
  const frForceOps *ops; /* implementation (NULL: none read) */
  void *p;               /* its parameters (ops->size bytes), owned by the holder */
} frForceElem;
/* Every implementation, NULL-terminated (the loaders and the conformance test use it); the
 * first of each kind is its default. */
extern const frForceOps *const fr_force_models[];
extern const frForceOps fr_spring_linear_ops, fr_spring_curve_ops, fr_spring_progressive_ops,
    fr_damper_table_ops, fr_stop_poly_ops, fr_bushing_linear_ops, fr_arb_torsion_ops;
const frForceOps *fr_force_ops_find(int kind, const char *name);
/* The element's implementation by the "model:" key of m (dflt where absent), its parameters
 * allocated and read, then checked (e empty before). The element owns what it holds on any
 * return. */
frStatus fr_force_elem_read(frCfg m, int kind, const char *dflt, void *elem, frForceElem *e,
                            frError *err);
/* df/dx and df/dv: the implementation's op, else central differences in each component of x
 * and v (steps FR_FORCE_DX, FR_FORCE_DV scaled by 1 + |x|, 1 + |v|). */
#define FR_FORCE_DX 1e-7
#define FR_FORCE_DV 1e-7
void fr_force_deriv(const frForceElem *e, const double *x, const double *v, double *dfdx,
                    double *dfdv);
void fr_force_deriv_central(const frForceElem *e, const double *x, const double *v, double *dfdx,
                            double *dfdv);
/* e's parameters replaced by a copy of their own (e shared them with another holder); on
 * failure e holds none. FR_ERR_NOMEM. */
frStatus fr_force_elem_copy(frForceElem *e, frError *err);
void fr_force_elem_free(frForceElem *e);

typedef struct frSpringModel {
  frForceElem e;      /* "linear" (rate), "curve" (the default with a curve key), "progressive" */
  double free_length; /* length at zero force, preload excluded [m] */
  double preload;     /* force added at every length, compression + [N] */
  double rate;        /* the linear rate [N/m]; 0 where the implementation is not linear */
} frSpringModel;
/* Spring force, compression positive [N], at length L [m]: preload + f(free_length - L). */
static inline double fr_spring_force(const frSpringModel *s, double length) {
  double defl = s->free_length - length, v = 0.0, f;
  s->e.ops->force(s->e.p, &defl, &v, &f);
  return s->preload + f;
}

typedef struct frDamperModel {
  frForceElem e;    /* "table": a force-velocity curve or a linear coefficient */
  double slope_max; /* the steepest slope of its force in velocity [N s/m] (step bound) */
} frDamperModel;
/* Damper force, extension positive [N], at extension velocity v [m/s]. */
static inline double fr_damper_force(const frDamperModel *d, double v) {
  double x = 0.0, f;
  d->e.ops->force(d->e.p, &x, &v, &f);
  return f;
}

typedef struct frStopModel {
  frForceElem e;    /* "poly": k1 d + k3 d^3 + c d' */
  double clearance; /* travel from design before contact [m] */
} frStopModel;
/* Stop force [N] (>= 0) at penetration beyond the clearance, given travel [m] into the stop
 * and its rate [m/s]. */
static inline double fr_stop_force(const frStopModel *s, double travel, double rate) {
  double d = travel - s->clearance, f;
  s->e.ops->force(s->e.p, &d, &rate, &f);
  return f;
}

typedef struct frBushingModel {
  frForceElem e; /* "linear" */
  double k[6];   /* stiffness at zero deflection x y z [N/m], rx ry rz [N m/rad], in the bushing
                    frame (the implicit share, the flexible coupling and the step bound use it) */
  double c[6];   /* damping at zero rate x y z [N s/m], rx ry rz [N m s/rad] */
} frBushingModel;
/* Bushing load in its frame: d[6] relative displacement (translation, small rotation), w[6]
 * relative velocity; f[6] is the load on the second body [N, N m]. */
static inline void fr_bushing_load(const frBushingModel *b, const double d[6], const double w[6],
                                   double f[6]) {
  b->e.ops->force(b->e.p, d, w, f);
}
/* b a linear bushing of its k and c (set by hand). FR_ERR_NOMEM. */
frStatus fr_bushing_linear_set(frBushingModel *b, frError *err);

typedef struct frArbModel {
  frForceElem e; /* "torsion": a torsion bar on two lever arms */
} frArbModel;
/* Vertical force on the left link [N] (the right gets the opposite) for link heights dz_l,
 * dz_r relative to the chassis from design [m] and their rates [m/s]. */
static inline double fr_arb_force(const frArbModel *a, double dz_l, double dz_r, double vz_l,
                                  double vz_r) {
  double x = dz_l - dz_r, v = vz_l - vz_r, f;
  a->e.ops->force(a->e.p, &x, &v, &f);
  return f;
}

/* Loaders of the force elements from a vehicle or corner file. */
frStatus fr_spring_read(frCfg m, frSpringModel *s, frError *err);
/* 1 if the inertia {Ixx Iyy Izz Ixy Ixz Iyz} [kg m^2] is positive definite with principal
 * moments that obey the triangle inequality (each at most the sum of the other two). */
int fr_inertia_valid(const double I[6]);
/* The same for principal moments I read at key of m: an input error at its mark if not. */
frStatus fr_inertia_check(frCfg m, const char *key, const double I[3], frError *err);
#define FR_WHEELBASE_TOL 1e-3 /* wheelbase against the wheel centres [m] */
frStatus fr_damper_read(frCfg m, frDamperModel *d, frError *err);
frStatus fr_stop_read(frCfg m, frStopModel *s, frError *err);
frStatus fr_bushing_read(frCfg m, frBushingModel *b, frError *err);
frStatus fr_arb_read(frCfg m, frArbModel *a, frError *err);
/* The elements' parameters of a corner, its tire's contact parameters included (of a vehicle:
 * its corners and bars), replaced by copies of their own after the struct was copied from
 * another (FR_ERR_NOMEM), and freed. */
frStatus fr_corner_forces_copy(frCornerModel *c, frError *err);
void fr_corner_forces_free(frCornerModel *c);
frStatus fr_vehicle_forces_copy(frVehicleModel *m, frError *err);
void fr_vehicle_forces_free(frVehicleModel *m);
/* Piecewise-linear curve of rows [x, y], linear beyond the ends. */
double fr_curve_eval(const double *curve, size_t n, double x);
/* Input check: the first column of a curve read from key ascends strictly. */
frStatus fr_curve_check(frCfg m, const char *key, const double *curve, size_t n, frError *err);

/* Physical plausibility of a run's vehicle before its static solve (vehicle_plausible.c):
 * the static load of each corner from the chassis mass and centre of mass against what its
 * spring holds between the stops and its tire's static deflection; a failure names the key
 * (the mass where every corner fails alike) and a value that works. FR_ERR_INPUT. */
frStatus fr_vehicle_model_plausible(const frVehicleModel *m, frError *err);

/* ---- corners ---- */
/* Hard points: the common ones the shared code reads, then slots for a template's own.
 * STRUT_TOP and STRUT_LOWER are the spring-damper unit's upper (chassis or rod side) and lower
 * ends: the strut's top and lower points, a coil-over's damper_upper and damper_lower;
 * LCA_BALL is the lower arm's outer ball joint; LINK_* the tie rod's or toe link's ends. A
 * template's own hard points take FR_HP_TPL0 .. FR_HP_COUNT - 1, named in its own file (keys
 * in its ops' hp_names). */
enum {
  FR_HP_WHEEL_CENTRE,
  FR_HP_LCA_FRONT,
  FR_HP_LCA_REAR,
  FR_HP_LCA_BALL,
  FR_HP_STRUT_TOP,
  FR_HP_STRUT_LOWER,
  FR_HP_LINK_INNER,
  FR_HP_LINK_OUTER,
  FR_HP_ARB_LINK,
  FR_HP_TPL0, /* the first of a template's own */
  FR_HP_COUNT = FR_HP_MAX
};
/* Bodies of a corner, by role: a template uses the first ops->nrole of them, the lower arm
 * and the knuckle (the wheel carrier) common, its own from FR_ROLE_TPL0 (named in its file
 * and its ops' role_names). */
enum { FR_ROLE_LCA, FR_ROLE_KNUCKLE, FR_ROLE_TPL0, FR_ROLE_MAX };
#define FR_ROLE_COUNT FR_ROLE_MAX
/* A template's private block in frCornerModel and frCornerGeom: its own struct cast onto the
 * bytes by an accessor in its file, its size checked there against the block's by
 * FR_CORNER_TPL_FITS. Plain data (a model copy is a struct copy). */
#define FR_CORNER_MODEL_TPL_SIZE 64 /* [bytes] */
#define FR_CORNER_GEOM_TPL_SIZE 256 /* [bytes] */
#define FR_CORNER_TPL_FITS(type, size)                                                             \
  _Static_assert(sizeof(type) <= (size), #type " fits the template block")
typedef struct frCornerModel frCornerModel;
typedef struct frJointSet frJointSet;
/* The input checks a template's check op may use besides the hard points: the file's
 * bodies.lca.radius and link_length (0: not given). */
typedef struct frCornerCheckIn {
  double lca_radius, link_length; /* [m] */
} frCornerCheckIn;
/* An explicit element of a corner that bounds the step (sim_step_stability.c): stiffness k
 * [N/m] and damping c [N s/m] on the mass m [kg] they move, named in messages. */
#define FR_STEP_ELEM_MAX 4
typedef struct frStepElem {
  const char *what;
  double k, c, m;
} frStepElem;
/* A corner template: its keys and, as functions, what differs between topologies. The shared
 * code (vehicle_corner.c, vehicle_build.c, vehicle_static.c, src/kc, sim_suspension.c) calls
 * these and holds no branch on the template. */
typedef struct frCornerOps {
  const char *name;                    /* template name in vehicle files */
  const char *hp_names[FR_HP_COUNT];   /* YAML key per hard point (NULL: unused) */
  const char *link_name;               /* "tie rod" or "toe link" */
  const char *unit_key;                /* key of its seat distance range: "strut" */
  int steerable;                       /* 1 if the link's inner end is the steering rack */
  int nrole;                           /* bodies per corner (<= FR_ROLE_MAX) */
  const char *role_names[FR_ROLE_MAX]; /* "lower arm", "knuckle", "strut rod" */
  const char *body_keys[FR_ROLE_MAX];  /* their keys under bodies: */
  /* The template's own keys besides hard points, bodies and the common force elements
     (a top mount): read into c; an input error at the key's mark. */
  frStatus (*read)(frCfg root, frCornerModel *c, frError *err);
  /* Centres of mass from the hard points where the file gives none (given[4]: lca, knuckle,
     third body, wheel); the design seat distance. */
  void (*derive)(frCornerModel *c, const int given[4]);
  /* Geometry checks of corner c (named name) read from hpm: an input error at the offending
     hard point's mark naming the corner and the joint. */
  frStatus (*check)(frCfg hpm, const frCornerModel *c, const char *name, const frCornerCheckIn *in,
                    frError *err);
  /* The corner's bodies (v->body[fr_body_index(i, role)]), ODE joints and compiled geometry
     (v->geo.c[i]); hp: its hard points, world. */
  void (*build)(frVehicle *v, int i, const double hp[FR_HP_COUNT][3]);
  /* Its joint constraints for the static solver and K&C (fr_joint_* on s), ideal: the ideal
     joints in place of bushings (a rigid-joint model's, the linkage check's). */
  void (*joints)(frJointSet *s, const frVehicle *v, int i, int ideal);
  /* Its force elements into the force buffer (sim_suspension.c's stage): spring, damper and
     stops between its seats, its bushings; the corner's outputs. */
  void (*forces)(frVehicle *v, int i);
  /* Its explicit elements bounded by the step (at most FR_STEP_ELEM_MAX into e; the tire's
     is the shared code's): the spring-damper unit on the body its upper end moves, the top
     mount's; rigid_joints: those of the rigid-joint model. Returns their number. */
  int (*step_elems)(const frCornerModel *c, int rigid_joints, frStepElem *e);
  int top_mount; /* 1: a top mount bushing joins the unit's upper end to the chassis (where a
                    flexible body couples, body.mounts) */
} frCornerOps;
const frCornerOps *fr_corner_ops_find(const char *name);
/* The registered templates, NULL-terminated (their names are the template key's choices). */
extern const frCornerOps *const fr_corner_types[];
/* The checks every template with a lower arm, a ball joint, a link and a steer axis from the
 * lower ball joint to hard point kp_top shares (vehicle_corner.c): pivots distinct, the ball
 * off the arm axis (on bodies.lca.radius where given), the link's length and its lever about
 * the steer axis, the wheel centre outboard of the ball joint. */
frStatus fr_corner_check_common(frCfg hpm, const frCornerModel *c, const char *name,
                                const frCornerCheckIn *in, int kp_top, frError *err);
double fr_dist(const double a[3], const double b[3]);

typedef struct frBodyModel {
  double mass;        /* [kg] */
  double inertia[3];  /* moments about the CG along vehicle axes [kg m^2] */
  double products[3]; /* off-diagonal inertia entries Ixy Ixz Iyz [kg m^2] (chassis) */
  double cg[3];       /* centre of mass, vehicle frame [m] */
} frBodyModel;

struct frCornerModel {
  const frCornerOps *ops;          /* template */
  int side;                        /* +1 left, -1 right */
  double hp[FR_HP_COUNT][3];       /* hard points, vehicle frame [m] */
  double spin[3];                  /* unit spin axis, outboard [-] */
  double camber_deg, toe_deg;      /* static camber and toe [deg] */
  union {                          /* bodies by role (FR_ROLE_*; the template's own from */
    frBodyModel body[FR_ROLE_MAX]; /* FR_ROLE_TPL0), the common ones also by name */
    struct {
      frBodyModel lca, knuckle;
    };
  };
  frBodyModel wheel;
  frSpringModel spring;
  frDamperModel damper;
  frStopModel bump, rebound;
  frBushingModel top_mount;    /* bushing frame: z along the strut axis (a strut's) */
  int lca_bushed;              /* 1: lower arm on two bushings instead of a revolute */
  frBushingModel lca_bushing;  /* each pivot; frame x along the pivot axis, z up */
  double strut_min, strut_max; /* seat distance range of the spring-damper unit [m] */
  double strut_design;         /* design seat distance [m] */
  double seat_ratio;           /* the unit's travel per wheel travel at design, estimated from
                                  the hard points by the template (1 for a strut) [-] */
  int steerable;               /* 1: the link's inner end is the steering rack (the template's
                                  default, or the file's steered key) */
  const char *link_name;       /* "tie rod" or "toe link" */
  _Alignas(double) unsigned char tpl[FR_CORNER_MODEL_TPL_SIZE]; /* the template's own fields
                                  (its file's struct, through its accessor) */
  frTireParams tire;
  int driven; /* 1 if drive torque acts on this wheel */
  /* "file:line:col" of spring.rate (or curve), spring.preload (or spring), spring.free_length
     and tire.vertical_stiffness, for the plausibility messages (vehicle_plausible.c) */
  char at_rate[1100], at_preload[1100], at_free[1100], at_tire_k[1100];
};

/* The corner's mass [kg]: its bodies by role, then the wheel (summed in that order). */
static inline double fr_corner_mass(const frCornerModel *c) {
  double m = c->body[0].mass;
  for (int r = 1; r < FR_ROLE_MAX; r++)
    m += c->body[r].mass;
  return m + c->wheel.mass;
}

typedef struct frMeasPoint {
  char name[32]; /* driver_seat, rear_seat, steering_wheel, floor */
  double r[3];   /* vehicle frame [m] */
} frMeasPoint;

/* A chassis-side hard point joined to a node of the body model (body.attachments): the
 * load of its joint on the chassis also acts on the elastic modes at the node. A lower-arm
 * pivot's bushing joins the arm to the deformed node (two-way); the tie rod's or toe link's
 * inner joint and the anti-roll bar's chassis point load the node (one-way: the joint's
 * chassis anchor does not follow the deformation). */
#define FR_ATTACH_MAX 16
typedef struct frBodyAttach {
  int corner;  /* FL FR RL RR */
  int hp;      /* the hard point, FR_HP_* (lower-arm pivot, link inner, ARB link) */
  int node;    /* body node id */
  double dist; /* node to hard point [m] */
} frBodyAttach;

/* The body model a vehicle file names (its body section): the chassis's mass properties
 * and the measurement points' positions come from it in every run, and a flexible run
 * couples its elastic modes at the mount nodes (vehicle_body.c). */
typedef struct frBodyRef {
  int on;                              /* 1: the vehicle file has a body section */
  char model[1024];                    /* body.model: a .bdf deck or a .fbm modal file */
  char modal[1024];                    /* body.modal: the deck's modes (.fbm), or "" */
  int model_fbm;                       /* 1: body.model is a modal file */
  uint64_t checksum;                   /* the deck's (a modal file's: its source deck's) */
  int mount[FR_CORNER_COUNT];          /* body.mounts: mount node per corner FL FR RL RR */
  double mount_tol;                    /* body.mount_tol: node to strut-top hard point [m] */
  double mount_dist[FR_CORNER_COUNT];  /* the distances found [m] */
  int point[FR_POINT_MAX];             /* body.points: node per measurement point */
  frBodyAttach attach[FR_ATTACH_MAX];  /* body.attachments, in the file's order */
  size_t nattach;                      /* their number */
  double rigid_coupling;               /* of a modal file (body.model or body.modal), or -1 */
  double dynamic_cutoff_hz;            /* body.dynamic_cutoff_hz: the flexible body's coupled
                                          eigen-blocks above it condensed (quasi-static), 0:
                                          none [Hz] */
  int mount_rotation;                  /* body.mount_rotation: FR_MOUNT_ROT_* */
  int step_precision;                  /* body.step_precision: FR_STEP_PREC_* */
  char at_model[1100], at_modal[1100]; /* "file:line:col" of the keys, for messages */
} frBodyRef;
#define FR_MOUNT_TOL 1e-3        /* default body.mount_tol [m] */
#define FR_BODY_CUTOFF_HZ 1000.0 /* default body.dynamic_cutoff_hz [Hz] */
/* body.mount_rotation: coupled: each top mount bushing joins the rod to the deformed mount
 * node in all six DOFs; rigid: in its translations alone, its rotational rows acting between
 * the rod and the rigid chassis (the elastic modes take no mount moment, the rod's rotation
 * is relative to the undeformed node). */
enum { FR_MOUNT_ROT_COUPLED, FR_MOUNT_ROT_RIGID };
#define FR_MOUNT_ROT_DEFAULT FR_MOUNT_ROT_RIGID
/* body.step_precision: the storage of the matrices the flexible body's step reads each step
 * (fbModalBodyOptions.single_step): double, or single (binary32, products and sums in double) */
enum { FR_STEP_PREC_DOUBLE, FR_STEP_PREC_SINGLE };
#define FR_STEP_PREC_DEFAULT FR_STEP_PREC_SINGLE

struct frVehicleModel {
  char path[1024];
  frBodyRef body;
  frBodyModel chassis;
  frCornerModel corner[FR_CORNER_COUNT]; /* FL FR RL RR */
  frArbModel arb[2];                     /* front, rear */
  int arb_on[2];
  size_t npoint;
  frMeasPoint point[FR_POINT_MAX];
  double wheelbase;   /* [m] */
  int axle_on[2];     /* front, rear: 1 where the file has the axle (a K&C vehicle may have one) */
  char at_mass[1100]; /* "file:line:col" of chassis.mass (of body.model with a body) */
  int driven_set[2];  /* front, rear: 1 where the axle has a driven key */
  char driven_at[2][1100]; /* "file:line:col" of each axle's driven key (of the axle without
                              one), for messages */
  int rigid_joints;        /* 1: ideal joints for the bushings (top mount spherical, lower arm
                              revolute), the kinematics of the hard points (a K&C variant) */
  void *resolved;          /* json_t * resolved values of the vehicle file */
};
/* A variant of m: rigid_joints set as given, the anti-roll bar of axle a removed where bit a
   of arb_off is set; the resolved values shared with m (m must outlive it). */
frStatus fr_vehicle_model_variant(const frVehicleModel *m, int rigid_joints, int arb_off,
                                  frVehicleModel **out, frError *err);
static inline int fr_corner_on(const frVehicleModel *m, int i) { return m->axle_on[i / 2]; }

/* The body section of a vehicle file (vehicle_body.c): the model loaded for its mass
 * properties (into m->chassis) and node positions (the measurement points, into m->point),
 * its node ids checked, each mount node against its corner's strut-top hard point (the
 * corners must be read). */
frStatus fr_body_section_read(frCfg root, frVehicleModel *m, void *resolved, frError *err);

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
/* Bodies, one array: the chassis, then per corner FR_ROLE_MAX slots (the lower arm, the
 * knuckle carrying the wheel and the template's third body; a slot a template does not use
 * holds no body). */
#define FR_BODY_CHASSIS 0
#define FR_BODY_COUNT (1 + FR_ROLE_MAX * FR_CORNER_COUNT)
static inline int fr_body_index(int corner, int role) { return 1 + FR_ROLE_MAX * corner + role; }
/* "chassis", or the corner and part of body k named by its template's role_names: "FL lower
   arm" (m: the model the bodies were built from; NULL: the first registered template's). */
void fr_body_name_of(const frVehicleModel *m, int k, char *buf, size_t size);
void fr_body_name(int k, char *buf, size_t size); /* with the first template's names */

/* The static solver's joint rows as templates give them (vehicle_static.c): each adds its
 * rows where one of the bodies a, b (FR_BODY_* index; b < 0: the world) is free, named
 * joint in messages, for corner i. Points and vectors in the bodies' frames (from the centre
 * of mass). point: 3 rows, a's ra on b's rb; dot: 1 row, (R_a ua).(R_b ub) = c; slide: 1
 * row, n.(x_b - x_a - R_a d0) = 0 with n = R_a ua (b moves along a's axis); dist: 1 row,
 * |p_a - p_b| = c (rack: the axle whose rack moves rb along the chassis y, or -1); revolute:
 * the point and the two dot rows that hold axis (same in both frames at build). */
void fr_joint_point(frJointSet *s, int i, const char *joint, int a, const double ra[3], int b,
                    const double rb[3]);
void fr_joint_dot(frJointSet *s, int i, const char *joint, int a, const double ua[3], int b,
                  const double ub[3], double c);
void fr_joint_slide(frJointSet *s, int i, const char *joint, int a, const double ua[3], int b,
                    const double d0[3]);
void fr_joint_dist(frJointSet *s, int i, const char *joint, int a, const double ra[3], int b,
                   const double rb[3], double c, int rack);
void fr_joint_revolute(frJointSet *s, int i, const char *joint, int a, const double ra[3], int b,
                       const double rb[3], const double axis[3]);
/* A slider: no relative rotation (3 dot rows), b's centre of mass on the line through a's
 * along axis at d0 from a's (2 slide rows). */
void fr_joint_slider(frJointSet *s, int i, const char *joint, int a, int b, const double axis[3],
                     const double d0[3]);

/* Compiled geometry: everything derived once from the model and the placement at build,
 * read-only afterwards. Points in a body's frame are relative to its centre of mass. */
typedef struct frCornerGeom {
  /* The spring-damper unit's ends (upper, lower): the body each is on (FR_BODY_* index) and
     the point in its frame; the steer axis's upper point likewise (its lower one is the
     lower ball joint on the knuckle); whether a top mount bushing joins the unit's upper end
     to the chassis. */
  int seat_body[2];
  double r_seat[2][3]; /* [m] */
  int kp_body;         /* steer axis upper point's body (FR_BODY_* index) */
  double r_kp[3];      /* [m] */
  int mount_on;        /* 1: a top mount bushing (r_mount, R_mount) joins the unit's upper
                          end (seat_body[0], r_seat[0]) to the chassis */
  /* The template's own compiled geometry (its file's struct, through its accessor): its
     build fills it, its joints and forces ops read it. */
  _Alignas(double) unsigned char tpl[FR_CORNER_GEOM_TPL_SIZE];
  double r_arb_lca[3];        /* anti-roll bar link point in the LCA frame [m] */
  double r_piv_lca[2][3];     /* lower-arm pivots (front, rear) in the LCA frame [m] */
  double r_wc_knuckle[3];     /* wheel centre in the knuckle frame [m] */
  double r_spin_knuckle[3];   /* spin axis (outboard) in the knuckle frame [-] */
  double spin_inertia;        /* wheel inertia about its spin axis [kg m^2] */
  double r_mount[3];          /* top mount (else the unit's chassis end), chassis frame [m] */
  double R_mount[3][3];       /* top mount bushing frame: rows x y z in the chassis frame, z
                                 along the strut [-] */
  double R_lca[3][3];         /* lower-arm bushing frame, x along the pivots [-] */
  double r_piv_chassis[2][3]; /* lower-arm pivots, chassis frame [m] */
  double r_arb_chassis[3];    /* ARB link point, chassis frame [m] */
  double r_wc_chassis[3];     /* design wheel centre, chassis frame [m] */
  /* The joints, as the build gives them to ODE and as the static solver's constraints
     (vehicle_static.c) hold them: every body is built with the vehicle frame's axes, so an
     axis is the same vector in each body's frame. */
  double r_hinge_chassis[3], r_hinge_lca[3];   /* lower-arm revolute: pivots' midpoint [m] */
  double hinge_axis[3];                        /* its axis, front pivot minus rear, unit [-] */
  double r_ball_lca[3], r_ball_knuckle[3];     /* ball joint [m] */
  double r_link_chassis[3], r_link_knuckle[3]; /* tie rod or toe link ends [m] */
  double link_length;                          /* [m] */
  /* The lower arm's rocking about its ball joint at design, for the bushings' implicit share
     (chassis frame): its mass, its inertia about the ball, the pivots from the ball, the
     pivots' translational stiffness and damping and both pivots' rotational ones. */
  double lca_mass;     /* [kg] */
  double lca_Ib[3][3]; /* [kg m^2] */
  double lca_r[2][3];  /* [m] */
  double lca_K[3][3], lca_C[3][3], lca_Kr[3][3],
      lca_Cr[3][3]; /* [N/m, N s/m, N m/rad, N m s/rad] */
} frCornerGeom;
typedef struct frVehicleGeom {
  double offset[3]; /* placement of the vehicle frame in the world [m] */
  frCornerGeom c[FR_CORNER_COUNT];
  double r_point[FR_POINT_MAX][3]; /* measurement points, chassis frame [m] */
} frVehicleGeom;

/* Stages, in order (vehicle_step.c holds the list). The force stages read the data only
 * (the mirror of the bodies, the settings and states) and write the force buffer and the
 * step's look-ahead values (v->d.c[i].next, v->d.drive_next), never a state: evaluated twice
 * at one state they give the same forces. "apply" hands the buffer to ODE, "world" steps ODE
 * and mirrors the bodies into the data, "integrate" commits the look-ahead values. */
enum {
  FR_STAGE_KINEMATICS, /* the bodies mirrored from ODE into the data (after a host moved them) */
  FR_STAGE_CLEAR,      /* force buffer zeroed */
  FR_STAGE_CONTROL,    /* the host's control hook (drive torques, ground), if installed */
  FR_STAGE_HOLD,       /* quasi-static corner holds: the servo velocities */
  FR_STAGE_CONTACT,    /* effective road under each tire (sim_contact.c) */
  FR_STAGE_TIRE,       /* tire forces, the spin and relaxation over the step (sim_tire.c) */
  FR_STAGE_SUSPENSION, /* struts, bushings, anti-roll bars, chassis load (sim_suspension.c) */
  FR_STAGE_IMPLICIT,   /* the lower-arm bushings' change over the step (sim_suspension.c) */
  FR_STAGE_APPLY,      /* the force buffer and the holds onto ODE (sim_world.c) */
  FR_STAGE_WORLD,      /* dWorldStep, the bodies mirrored (sim_world.c) */
  FR_STAGE_INTEGRATE,  /* the look-ahead committed (spin, relaxation, driver), bounds checked */
  FR_STAGE_BODY,       /* the flexible body's modal coordinates over the step (vehicle_flex.c) */
  FR_STAGE_COUNT
};
/* The look-ahead values a force evaluation filled (frVehicleData.next_set). */
#define FR_NEXT_TIRE 1u   /* the corners' next (tire stage) */
#define FR_NEXT_DRIVER 2u /* drive_next (the driver's control) */
#define FR_NEXT_ROAD 4u   /* the corners' out.road_height (contact stage), for road_last */
/* Stage masks: bit s runs stage s. */
#define FR_STAGE_BIT(s) (1u << (s))
#define FR_STAGES_RANGE(first, last) ((FR_STAGE_BIT((last) + 1) - 1u) & ~(FR_STAGE_BIT(first) - 1u))
/* The force stages (what a force evaluation runs after the mirror is current). */
#define FR_STAGES_FORCES FR_STAGES_RANGE(FR_STAGE_CLEAR, FR_STAGE_IMPLICIT)
/* Timers (wall seconds, accumulated while timing is on), each over a run of consecutive
 * stages (the clock is read where the timer changes, once per group and step); the last one
 * is the host's own work after a step (outputs). */
enum {
  FR_TIMER_SETUP,    /* mirror, force buffer cleared, control hook, corner holds */
  FR_TIMER_TIRE,     /* road contact and tires */
  FR_TIMER_FORCES,   /* suspension force elements */
  FR_TIMER_IMPLICIT, /* the lower-arm bushings' implicit share */
  FR_TIMER_ODE,      /* the buffer handed to ODE, dWorldStep, state mirrored, committed, checked */
  FR_TIMER_BODY,     /* the flexible body's modal update */
  FR_TIMER_OUTPUT,   /* the host's work after the step (monitors, sampling) */
  FR_TIMER_COUNT
};
typedef struct frStepArgs {
  const frRoad *road;
  double t; /* time at the start of the step [s] */
  double h; /* step [s]: the look-ahead of the force stages (0: the forces at the state itself) */
} frStepArgs;
typedef frStatus (*frStageFn)(frVehicle *v, const frStepArgs *a, frError *err);
typedef struct frStage {
  const char *name;
  frStageFn fn;
  int timer; /* FR_TIMER_*: where its time is counted */
} frStage;
extern const frStage fr_stages[FR_STAGE_COUNT];
/* The one stage runner, over any list of count stages on an object (the vehicle's fr_stages,
 * the plugin flexible body's step): the stages of mask (bit s: stage s) in list order, each
 * by call(obj, s, ...), stopping at the first failure; with a clock, timed into
 * timer[timer_of(s)] by groups of consecutive stages of one timer (the clock read where the
 * timer changes; the start is *clock where *chained is set, else a read; the end left in
 * *clock). Like MuJoCo's mj_forwardSkip: a caller picks its stages by the mask. */
typedef struct frStageList {
  int count;
  frStatus (*call)(void *obj, int s, const frStepArgs *a, frError *err);
  int (*timer)(int s);
} frStageList;
typedef struct frStageClock {
  double *timer; /* [s] per timer */
  double *clock; /* [s] */
  int *chained;
} frStageClock;
frStatus fr_stage_list_run(const frStageList *l, void *obj, unsigned mask, const frStepArgs *a,
                           frStageClock *ck, frError *err);
/* The last contact's road heights as the corners' road_last (the integrate stage; a settle at
 * its settled state). */
void fr_vehicle_commit_road(frVehicle *v);
/* The vehicle's stages of mask (FR_STAGE_BIT) through the runner, timed while v's timing is
 * on (v->d.timer, the clock in v->d.clock, chained by v->d.clock_chained). */
frStatus fr_stages_mask(frVehicle *v, unsigned mask, const frStepArgs *a, frError *err);
/* fr_stages_mask over stages first..last (inclusive). */
static inline frStatus fr_stages_run(frVehicle *v, int first, int last, const frStepArgs *a,
                                     frError *err) {
  return fr_stages_mask(v, FR_STAGES_RANGE(first, last), a, err);
}

/* Wrench on a body: force and torque about its centre of mass, world [N, N m], accumulated as
 * ODE's add-force-at-position and add-torque calls do (same operations, same order). */
typedef struct frWrench {
  double f[3];
  double t[3];
} frWrench;
/* The load an attachment puts on one of its bodies: force and torque at point p, world. */
typedef struct frAttachWrench {
  double f[3]; /* [N] */
  double t[3]; /* [N m] about p */
  double p[3]; /* [m] */
} frAttachWrench;

/* Pose and velocity of a body, mirrored from ODE after each step. */
typedef struct frBodyState {
  double pos[3];  /* centre of mass, world [m] */
  double quat[4]; /* orientation, ODE's (w, x, y, z) [-] */
  double lvel[3]; /* [m/s] */
  double avel[3]; /* [rad/s] */
} frBodyState;

/* The driver's speed control (driver.c): PI on the body's speed, its proportional part moved
 * onto the driven wheels above a corner frequency (the drive split); also the moving world
 * frame. Settings and states, in the vehicle's data. */
typedef struct frDriver {
  int on;          /* 1 while the driver is the control hook's work */
  double v_ref;    /* target speed, also the world frame's speed [m/s] */
  double kp;       /* proportional gain [N m s/m] */
  double ki;       /* integral gain [N m/m] */
  double t_shift;  /* time the frame has travelled at t = 0 (the run-in) [s] */
  double integral; /* integral of the speed error [m] */
  double torque;   /* last total drive torque [N m] */
  double dv_prev;  /* body minus driven-wheel speed at the last step [m/s] */
  double dv_high;  /* the same, high-passed [m/s] */
} frDriver;
void fr_driver_init(frDriver *d, double v_ref, double kp, double ki, double t_ff);
/* New total drive torque [N m] for measured speed v [m/s] over step h [s] (the PI part). */
double fr_driver_update(frDriver *d, double v, double h);

typedef struct frCornerData {
  double hold_z;         /* target wheel-centre height, world [m] */
  double spin_rate;      /* wheel spin about the left-pointing axis, forward + [rad/s] */
  double drive_torque;   /* [N m] */
  frTireState tire;      /* relaxation state */
  struct {               /* the step's look-ahead (the force stages', committed by the */
    frTireState tire;    /*   integrate stage; not state): relaxation at the step's end, */
    double spin_rate;    /*   spin at the step's end [rad/s], the step's drive torque */
    double drive_torque; /*   (the setting or the driver's) [N m] */
  } next;
  double hold_vel;         /* the height servo's velocity over the step (hold stage) [m/s] */
  double road_last;        /* effective road height of the last step's contact (committed; the
                              driver's rolling radius reads it before the step's own) [m] */
  frCornerOut out;         /* last forces */
  frAttachWrench w_mount;  /* top mount's load on the chassis (body side) */
  frAttachWrench w_lca[2]; /* lower-arm bushings' loads on the chassis (front, rear pivot) */
  frAttachWrench w_tire;   /* tire's load on the knuckle at the wheel centre */
  void *contact;           /* the contact model's work: hints and caches (not state) */
  frTireSlices slices;     /* a tire of slices: their effective roads and loads (not state) */
  struct {                 /* the arm bushings' implicit share at step h (a cache, not state) */
    double h;              /*   the step it holds (0: none) */
    double M[2][3][3];     /* each pivot's load change per torque about the ball, chassis frame */
    double N[3][3];        /* the rotational rows' torque change per torque */
  } arm;
} frCornerData;

/* Data: settings, states and the force buffer of a built vehicle. */
typedef struct frVehicleData {
  frBodyState body[FR_BODY_COUNT]; /* mirrored from ODE after each step */
  frCornerData c[FR_CORNER_COUNT];
  double damper_scale;   /* [-] */
  double ground_speed;   /* world frame speed over the ground, along world x [m/s] */
  double road_shift;     /* distance the world frame has travelled [m] */
  double load_force[3];  /* constant chassis load, world [N] */
  double load_torque[3]; /* constant chassis torque, world [N m] */
  double arb_force[2];   /* each axle's anti-roll bar: its force on the left arm along the
                            chassis z (the right arm's is minus it), the last step's [N] */
  frDriver drive;
  frDriver drive_next;           /* the driver over the step (control stage; not state) */
  unsigned next_set;             /* FR_NEXT_*: the look-ahead values filled since the last
                                    commit (bookkeeping, not state) */
  double rot[FR_BODY_COUNT][12]; /* each body's rotation, ODE's 3x4 row-major, mirrored with
                                    body[] (derived from its quaternion, not saved) */
  double gravity[3];             /* the world's, mirrored with body[] [m/s^2] */
  struct {                       /* each wheel from the mirror (the stages read it): */
    double wc[3], vwc[3];        /*   centre and its velocity, world [m, m/s] */
    double spin[3];              /*   spin axis, to the vehicle's left, world [-] */
  } wheel[FR_CORNER_COUNT];
  double fix_pos[3];  /* the chassis pose the chassis-to-world hold (j_fix) keeps: where it */
  double fix_quat[4]; /*   stood when the hold was made, world [m], [-], 3x4 row-major */
  double fix_rot[12]; /*   (its fixed joint is made again from it on a restore) */
  frWrench force[FR_BODY_COUNT]; /* force buffer of the step (per body) */
  int timing;                    /* 1: the stage timers run */
  double timer[FR_TIMER_COUNT];  /* [s] */
  double clock;                  /* the clock where the last timed stage list ended [s] */
  int clock_chained;             /* 1: the next timed stage list starts at clock (the host
                                    read it last, ending its own timer) */
  /* four-poster rig (sim_rig.c): each tire's plate, set by the rig before each step; zero
     (a plain road) otherwise: added to the effective road height (contact stage), its rate
     taken from the tire's deflection rate (tire stage) */
  double post_z[FR_CORNER_COUNT];  /* plate height over the road [m] */
  double post_vz[FR_CORNER_COUNT]; /* its rate [m/s] */
} frVehicleData;

/* The flexible chassis (vehicle_flex.c): the modal body coupled at the four top mounts and
 * the lower-arm pivot bushings of body.attachments, its points those attachments (slots: the
 * mounts 0..3, then the pivots), the measurement points, then the nodes of the one-way loads
 * (tie rods, toe links, anti-roll bars) that are none of those. */
#define FR_FLEX_SLOTS (FR_MOUNT_COUNT + FR_ATTACH_MAX)
#define FR_FLEX_LOAD_COILOVER ((size_t)-1) /* load_attach of a coil-over's chassis end */
typedef struct frVehicleFlex {
  fbModalBody *mb;                  /* NULL: a rigid chassis */
  int settle;                       /* 1: each step sets the static deflection (the settle) */
  size_t npoint;                    /* attachments (mounts included) + measurement points */
  size_t nattach;                   /* the body.attachments coupled (slots 4 ..) */
  int lca_slot[FR_CORNER_COUNT][2]; /* slot + 1 of each lower-arm pivot (front, rear), 0: on
                                       the rigid chassis alone */
  double r0[FR_FLEX_SLOTS * 6], v0[FR_FLEX_SLOTS * 6]; /* each attachment's other end (strut
                                                          rod end, arm pivot) at the */
  double r1[FR_FLEX_SLOTS * 6], v1[FR_FLEX_SLOTS * 6]; /*   step's start and end (chassis
                                                          frame, from the undeformed node) */
  double disp[(FR_FLEX_SLOTS + FR_POINT_MAX) * 6];     /* elastic motion of the attachments */
  double vel[(FR_FLEX_SLOTS + FR_POINT_MAX) * 6];      /*   (mounts first), chassis frame:
                                                          T1 T2 T3 R1 R2 R3 (the other points'
                                                          from fb_modal_body_point_motion) */
  /* The bushing slots' body.attachments (slot 4 + k holds attach[slot_attach[k]]) and the
     one-way loads (tie rod, toe link, anti-roll bar): attach[load_attach[l]] loads point
     load_point[l] of the modal body (a point of the same node, else one appended after the
     measurement points). */
  size_t slot_attach[FR_ATTACH_MAX];
  size_t nload;                                        /* one-way loads */
  size_t load_attach[FR_ATTACH_MAX + FR_CORNER_COUNT]; /* (nload; FR_FLEX_LOAD_COILOVER: */
  size_t load_point[FR_ATTACH_MAX + FR_CORNER_COUNT];  /*   corner i's coil-over at point i) */
  dJointFeedback link_fb[FR_CORNER_COUNT];          /* the links' reactions after the world step */
  double load0[(FR_FLEX_SLOTS + FR_POINT_MAX) * 6]; /* point loads at the step's start and */
  double load1[(FR_FLEX_SLOTS + FR_POINT_MAX) * 6]; /*   end, chassis frame [N] (6 per point) */
} frVehicleFlex;

struct frVehicle {
  const frVehicleModel *model;
  frVehicleFlex flex;
  frVehicleGeom geo; /* compiled at build, read-only afterwards */
  dWorldID world;
  dBodyID body[FR_BODY_COUNT];
  struct {
    const dReal *pos, *quat, *lvel, *avel, *rot; /* rot: 3x4 row-major */
    double mass;                                 /* the body's mass [kg] */
  } ode[FR_BODY_COUNT]; /* each body's state in ODE: the getters return the body's own
                           storage, fixed for its lifetime (taken once at build) */
  dJointID j_fix;       /* chassis-to-world hold, or 0 */
  struct {
    dJointID link, hold;                /* tie rod or toe link, height servo (or 0) */
    dJointID part[FR_CORNER_JOINT_MAX]; /* the template's other joints (arm revolutes, */
    int npart;                          /*   ball joints, strut slider, ...), built order */
  } j[FR_CORNER_COUNT];
  frBodyPointFn point_fn; /* body point function (rigid default) */
  void *point_user;
  frControlFn control; /* control hook, or NULL */
  void *control_user;
  frVehicleData d;
};

/* Helpers of the templates' build ops (vehicle_build.c): every body is built with the
 * vehicle frame's axes, so a vector is the same in each body's frame at build. A body of
 * role for corner i (its model b; the knuckle with the wheel's mass and transverse inertia)
 * into v->body; a world point's coordinates in body b; an orthonormal frame (rows) with x
 * along a - b, y the part of hint normal to it; a joint of corner i kept for destruction. */
dBodyID fr_build_body(frVehicle *v, int i, int role, const frBodyModel *b);
dBodyID fr_build_knuckle(frVehicle *v, int i);
void fr_body_local(dBodyID b, const double p[3], double r[3]);
void fr_frame_rows(const double a[3], const double b[3], const double hint[3], double R[3][3]);
void fr_build_keep(frVehicle *v, int i, dJointID j);
/* An arm of corner i on a revolute to the chassis about pivots pf, pr (ODE hinge where
 * joint is set): its midpoint in the chassis's and the arm's frames, the unit axis pf - pr. */
void fr_build_revolute(frVehicle *v, int i, dBodyID arm, const double pf[3], const double pr[3],
                       int joint, double r_chassis[3], double r_arm[3], double axis[3]);
/* The lower arm of corner i: revolute to the chassis about its pivots (or the two bushings of
 * lca_bushings), their frame, its rocking about the ball joint, the ball joint to the
 * knuckle (LCA_BALL). */
void fr_build_lower_arm(frVehicle *v, int i, const double hp[FR_HP_COUNT][3]);
/* The tie rod or toe link (fixed distance from the chassis to the knuckle), the wheel's spin
 * axis and centre, the anti-roll bar link on the lower arm. */
void fr_build_link_wheel(frVehicle *v, int i, const double hp[FR_HP_COUNT][3]);

/* Take body k's state storage from ODE into v->ode[k] (the build does it for every body). */
void fr_vehicle_bind_body(frVehicle *v, int k);

static inline dBodyID fr_corner_body(const frVehicle *v, int corner, int role) {
  return v->body[fr_body_index(corner, role)];
}

/* Step stages, one file each (sim_contact.c, sim_tire.c, sim_suspension.c, sim_world.c). */
frStatus fr_stage_contact(frVehicle *v, const frStepArgs *a, frError *err);
frStatus fr_stage_tire(frVehicle *v, const frStepArgs *a, frError *err);
frStatus fr_stage_suspension(frVehicle *v, const frStepArgs *a, frError *err);
frStatus fr_stage_implicit(frVehicle *v, const frStepArgs *a, frError *err);
frStatus fr_stage_apply(frVehicle *v, const frStepArgs *a, frError *err);
/* The one place that adds loads to ODE bodies (sim_world.c): force f at world point p (at the
 * centre of mass where p is NULL), then torque t, on body b; the apply stage and the flexible
 * body on a host's bodies (flex_body.c) use it. */
void fr_ode_add_load(dBodyID b, const double f[3], const double p[3], const double t[3]);
frStatus fr_stage_world(frVehicle *v, const frStepArgs *a, frError *err);
/* The bounds of a valid state: every body finite, |v| <= FR_MAX_SPEED and |w| <= FR_MAX_SPIN
 * per world axis, every wheel spin within FR_MAX_SPIN; beyond them FR_ERR_DIVERGED naming the
 * body (or wheel spin) furthest beyond and the time t (sim_world.c). */
#define FR_MAX_SPEED 1e3 /* [m/s] */
#define FR_MAX_SPIN 1e4  /* [rad/s] */
frStatus fr_vehicle_check_bounds(const frVehicle *v, double t, frError *err);
void fr_vehicle_corner_forces(frVehicle *v, int i);
/* A bushing between the chassis point pb (velocity vb, world) and point r of body k (in its
 * frame): the relative displacement and small rotation (skew part of Rc^T Rb) in the bushing
 * frame R (rows, chassis frame), its load -(K d + C w) added to body k and the opposite to the
 * chassis in the force buffer; w gets the load on the chassis at pb, world. */
void fr_bushing_apply(frVehicle *v, const double pb[3], const double vb[3], int k,
                      const double r[3], const double R[3][3], const frBushingModel *bm,
                      const double *u, frAttachWrench *w);
/* The relative motion fr_bushing_apply works on, chassis frame: d (translation of body k's
 * point r from pb, small rotation), w (rates); p gets the point on body k, world. */
void fr_bushing_rel(const frVehicle *v, const double pb[3], const double vb[3], int k,
                    const double r[3], double d[6], double w[6], double p[3]);
/* Stage "body" (vehicle_flex.c), and the elastic motion (12: displacement and rate, chassis
 * frame) of attachment slot i (the top mount of corner i for i < 4, a body.attachments node
 * after them) for its bushing, or NULL for a rigid chassis. */
frStatus fr_stage_body(frVehicle *v, const frStepArgs *a, frError *err);
const double *fr_flex_mount_motion(frVehicle *v, int i, double u[12]);
/* The slot of lower-arm pivot k (0 front, 1 rear) of corner i on a flexible chassis, or -1
 * where the pivot loads the rigid chassis alone. */
static inline int fr_flex_lca_slot(const frVehicle *v, int i, int k) {
  return v->flex.mb ? v->flex.lca_slot[i][k] - 1 : -1;
}
/* The modal state's share of the flat state array (0 for a rigid chassis). */
size_t fr_flex_state_size(const frVehicle *v);
void fr_flex_state_save(const frVehicle *v, double *x);
void fr_flex_state_restore(frVehicle *v, const double *x);
void fr_vehicle_arb_forces(frVehicle *v);
/* ---- the kinematics (vehicle_kinematics.c): bodies between ODE and the data ---- */
/* The pose, rotation and velocity of every body copied from ODE into the data (the world and
 * kinematics stages; after a build, a restore, a pose set): what every stage reads. */
void fr_vehicle_mirror(frVehicle *v);
/* Every body put where the data's mirror has it (pose, quaternion exactly, velocity; the
 * accumulated force and torque cleared): a restore. */
void fr_vehicle_bodies_restore(frVehicle *v);
/* Body k at pos with quaternion quat and rotation rot (ODE's 3x4) exactly as given. */
void fr_body_pose_exact(frVehicle *v, int k, const double pos[3], const double quat[4],
                        const double rot[12]);
/* Body k at pose p, q (the quaternion normalised by ODE), at rest. */
void fr_body_place(frVehicle *v, int k, const double p[3], const double q[4]);
/* Body k's linear and angular velocity, world [m/s, rad/s]. */
/* Body k's mass [kg] and its inertia about the centre of mass in its own frame (3x3 row-major)
 * [kg m^2], as the build gave them to ODE. */
void fr_body_mass_get(const frVehicle *v, int k, double *mass, double I[9]);
void fr_body_vel_set(frVehicle *v, int k, const double lvel[3], const double avel[3]);
/* ---- the world's side (sim_world.c) ---- */
/* A run's world with a threading implementation of its own (ODE's built-in default is one for
 * all worlds, and two worlds stepped at once in two threads through it crash), gravity -z;
 * FR_ERR_ODE. Freed (either may be 0). */
frStatus fr_world_make(dWorldID *world, dThreadingImplementationID *threading, frError *err);
void fr_world_free(dWorldID world, dThreadingImplementationID threading);
/* The world's linear and angular damping set (the settle's), the old ones into old (or
 * NULL). */
void fr_vehicle_world_damping(frVehicle *v, const double set[2], double old[2]);
/* Corner i's tie rod or toe link reports its reaction into fb after each world step. */
void fr_vehicle_link_feedback(frVehicle *v, int i, dJointFeedback *fb);
/* The chassis fixed to the world where it stands (j_fix made and its pose kept in the data,
 * so that a restore makes the same joint again); the fixed joint set again to where the
 * chassis stands now (a restore, after the chassis is put at the kept pose). */
void fr_vehicle_fix_chassis(frVehicle *v);
void fr_vehicle_fix_set(frVehicle *v);

/* The force buffer: force f at world point p on body k, a force at its centre of mass, a
 * torque (ODE's add-force-at-position, add-force and add-torque, on the buffer). */
static inline void fr_force_at(frVehicle *v, int k, const double f[3], const double p[3]) {
  const double *x = v->d.body[k].pos;
  frWrench *w = &v->d.force[k];
  double q[3] = {p[0] - x[0], p[1] - x[1], p[2] - x[2]}, c[3];
  w->f[0] += f[0], w->f[1] += f[1], w->f[2] += f[2];
  fb_cross3(q, f, c);
  w->t[0] += c[0], w->t[1] += c[1], w->t[2] += c[2];
}
static inline void fr_force_add(frVehicle *v, int k, const double f[3]) {
  frWrench *w = &v->d.force[k];
  w->f[0] += f[0], w->f[1] += f[1], w->f[2] += f[2];
}
static inline void fr_torque_add(frVehicle *v, int k, const double t[3]) {
  frWrench *w = &v->d.force[k];
  w->t[0] += t[0], w->t[1] += t[1], w->t[2] += t[2];
}

/* Helpers on ODE bodies. */
void fr_body_point_world(dBodyID b, const double r[3], double p[3], double v[3]);
/* ODE's 3x4 row-major rotation R times r, and its transpose times r. */
static inline void fr_ode_rot(const dReal *R, const double r[3], double o[3]) {
  for (int k = 0; k < 3; k++)
    o[k] = R[4 * k] * r[0] + R[4 * k + 1] * r[1] + R[4 * k + 2] * r[2];
}
static inline void fr_ode_rot_t(const dReal *R, const double r[3], double o[3]) {
  for (int k = 0; k < 3; k++)
    o[k] = R[k] * r[0] + R[4 + k] * r[1] + R[8 + k] * r[2];
}
/* The relative motion fbModalBody takes for an attachment, and a bushing's (the one adapter of
 * the vehicle's flexible chassis, its bushings and the plugin's flexible body, flex_body.c):
 * the other end's point po (velocity vo, world) against the base point pb (vb), in the frame
 * of the base body's rotation R (ODE's 3x4; angular velocity wb): d = R^T (po - pb), then the
 * small rotation, the skew part of Q Q0^T for Q = R^T Ro (Ro NULL: the world; Q0 NULL: the
 * identity, the other end's orientation in the base frame at design); w = R^T (vo - vb),
 * then R^T (wo - wb) (wo NULL: at rest). */
static inline void fr_rel_motion(const double *R, const double wb[3], const double pb[3],
                                 const double vb[3], const double *Ro, const double *wo,
                                 const double po[3], const double vo[3], const double (*Q0)[3],
                                 double d[6], double w[6]) {
  static const double I[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  const double *Rr = Ro ? Ro : I;
  double dp[3], dv[3], dw[3];
  for (int k = 0; k < 3; k++)
    dp[k] = po[k] - pb[k], dv[k] = vo[k] - vb[k], dw[k] = (wo ? wo[k] : 0.0) - wb[k];
  fr_ode_rot_t(R, dp, d);
  fr_ode_rot_t(R, dv, w);
  fr_ode_rot_t(R, dw, w + 3);
  /* Q = R^T Ro: Q_ij = sum_k R_ki Ro_kj (the skew pairs alone where Q0 is the identity) */
#define FR_RQ(i, j) (R[i] * Rr[j] + R[4 + (i)] * Rr[4 + (j)] + R[8 + (i)] * Rr[8 + (j)])
  if (!Q0) {
    d[3] = 0.5 * (FR_RQ(2, 1) - FR_RQ(1, 2));
    d[4] = 0.5 * (FR_RQ(0, 2) - FR_RQ(2, 0));
    d[5] = 0.5 * (FR_RQ(1, 0) - FR_RQ(0, 1));
    return;
  }
  double Q[3][3], dQ[3][3]; /* against the design orientation: dQ = Q Q0^T */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      Q[i][j] = FR_RQ(i, j);
#undef FR_RQ
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      dQ[i][j] = Q[i][0] * Q0[j][0] + Q[i][1] * Q0[j][1] + Q[i][2] * Q0[j][2];
  d[3] = 0.5 * (dQ[2][1] - dQ[1][2]);
  d[4] = 0.5 * (dQ[0][2] - dQ[2][0]);
  d[5] = 0.5 * (dQ[1][0] - dQ[0][1]);
}
/* Point r (body frame) of body k in world, and its velocity if vel is not NULL: x + R r,
 * v + w x (R r) (fr_body_point_world on the data's mirror of the body). */
static inline void fr_vehicle_point(const frVehicle *v, int k, const double r[3], double p[3],
                                    double vel[3]) {
  const double *x = v->d.body[k].pos;
  double q[3];
  fr_ode_rot(v->d.rot[k], r, q);
  for (int j = 0; j < 3; j++)
    p[j] = x[j] + q[j];
  if (vel) {
    const double *lv = v->d.body[k].lvel, *w = v->d.body[k].avel;
    vel[0] = lv[0] + w[1] * q[2] - w[2] * q[1];
    vel[1] = lv[1] + w[2] * q[0] - w[0] * q[2];
    vel[2] = lv[2] + w[0] * q[1] - w[1] * q[0];
  }
}
/* Wheel centre position and velocity, world [m, m/s]; spin axis pointing to the vehicle's
 * left, world [-]; the strut's lower point on the knuckle. */
void fr_wheel_centre(const frVehicle *v, int i, double p[3], double vel[3]);
void fr_wheel_axis_left(const frVehicle *v, int i, double s[3]);
/* The wheel's contact point: the lowest point of the wheel circle of radius r [m] (in the
 * wheel plane through the wheel centre), world. */
void fr_wheel_contact_point(const frVehicle *v, int i, double r, double p[3]);
void fr_strut_lower_point(const frVehicle *v, int i, double p[3], double vel[3]);
/* End `end` (0 upper, 1 lower: frCornerGeom's seats) of corner i's spring-damper unit, world,
 * and its velocity if vel is not NULL (fr_strut_lower_point is end 1). */
void fr_seat_point(const frVehicle *v, int i, int end, double p[3], double vel[3]);
/* The spring, damper and stops of corner i between its seats (force buffer and outputs);
 * the unit's axial force (pushing the seats apart [N]) and its axis (upper minus lower, unit)
 * into fax and e (sim_suspension.c). The lower-arm bushings where the corner has them. */
void fr_seat_forces(frVehicle *v, int i, double *fax, double e[3]);
void fr_lca_bushings(frVehicle *v, int i);
/* The top mount bushing between the unit's upper end (seat_body[0], r_seat[0]) and the
 * chassis at r_mount (sim_suspension.c). */
void fr_top_mount(frVehicle *v, int i);
void fr_vehicle_rigid_point(const frVehicle *v, int id, const double r0[3], double pos[3],
                            double vel[3], void *user);

/* The driver at speed (driver.c): gains kp, ki, the world frame moving at speed [m/s] having
 * travelled for t_shift [s] at t = 0, the rolling-resistance feed-forward as the integral's
 * start, the drive split's filter started at its steady state; installed as v's control
 * hook. fr_driver_control is that hook. */
void fr_driver_start(frVehicle *v, double speed, double t_shift, double kp, double ki);
frStatus fr_driver_control(frVehicle *v, double t, double h, void *user, frError *err);
/* The driver's step committed (the integrate stage): its states, and the world frame at the
 * step's end time t_end [s]. */
void fr_driver_commit(frVehicle *v, double t_end);

/* ---- static equilibrium (vehicle_static.c) ---- */
/* A static problem: the bodies solved for (the others held where they are), wheel-centre
 * heights held, loads on the wheels, the rack. The force residual is the stage list's (force
 * buffer cleared, suspension; road contact and tires where tires is set) with gravity and the
 * loads; the joints are the build's (frCornerGeom), each a constraint with a multiplier. */
typedef struct frStaticSpec {
  unsigned free_mask;             /* bit k: body k solved for */
  int hold[FR_CORNER_COUNT];      /* 1: wheel-centre height held at hold_z */
  double hold_z[FR_CORNER_COUNT]; /* world [m] */
  double f_contact[FR_CORNER_COUNT]
                  [3]; /* force at the contact point (radius r_contact), world [N] */
  double f_centre[FR_CORNER_COUNT][3]; /* force at the wheel centre, world [N] */
  double m_z[FR_CORNER_COUNT];         /* torque about the world vertical on the knuckle [N m] */
  double rack[2];                      /* rack travel per axle: the steering link's inner end moved
                                          along the chassis y [m] */
  double r_contact[FR_CORNER_COUNT];   /* radius of the contact point [m] */
  const frRoad *road;                  /* with tires: the road (NULL: no tire forces) */
  /* with a road, the tires at rest: free to spin (no longitudinal deflection), laterally the
     deflection the contact's material point has made since the start, the knuckle point
     tire_r (knuckle frame) that was at tire_p0 (world) there */
  double tire_r[FR_CORNER_COUNT][3], tire_p0[FR_CORNER_COUNT][3];
  int fix_x;      /* 1: the chassis's centre of mass held at x = x_fixed (a free-rolling
                     vehicle has no longitudinal stiffness at rest) */
  double x_fixed; /* [m] */
} frStaticSpec;
typedef struct frStaticInfo {
  int iterations;                     /* Newton iterations of the last solve */
  double f_res;                       /* largest force residual reached [N] */
  double m_res;                       /* largest moment residual reached [N m] */
  double g_res;                       /* largest joint residual reached [m or rad] */
  double hold_force[FR_CORNER_COUNT]; /* upward force each hold puts on its wheel [N] */
} frStaticInfo;
#define FR_STATIC_FTOL 1e-8  /* force tolerance [N] */
#define FR_STATIC_MTOL 1e-8  /* moment tolerance [N m] */
#define FR_STATIC_GTOL 1e-11 /* joint tolerance [m, rad] */
typedef struct frStatic frStatic;
/* The solver for problems shaped as spec (free bodies, holds; the values may change between
 * solves). */
frStatus fr_static_make(frVehicle *v, const frStaticSpec *spec, frStatic **out, frError *err);
void fr_static_free(frStatic *s);
/* Newton on the force and joint residuals from the bodies' present poses to the
 * equilibrium of spec (warm started from the last solve's multipliers); the bodies left
 * there at rest. FR_ERR_NUMERIC naming the joint or body that does not close. */
frStatus fr_static_solve(frStatic *s, const frStaticSpec *spec, frStaticInfo *info, frError *err);
/* Tangent of the equilibrium along a change of spec at rate `rate` (the fields of spec that
 * are values: hold_z, loads, rack): the free bodies' pose rates (6 per body: velocity of the
 * centre of mass, angular rate; world) into dx, the holds' force rates into dhold (may be
 * NULL). After fr_static_solve. */
frStatus fr_static_tangent(frStatic *s, const frStaticSpec *spec, const frStaticSpec *rate,
                           double *dx, double dhold[FR_CORNER_COUNT], frError *err);
/* The whole vehicle's static equilibrium at rest on the road from its present pose (the
 * dynamic settle's alternative, fr_vehicle_settle): every body free, the tires at rest as
 * in frStaticSpec, the chassis held in x; a flexible body's static deflection iterated with
 * it. The corner results then hold the static loads. */
frStatus fr_vehicle_settle_static(frVehicle *v, const frRoad *road, frStaticInfo *info,
                                  frError *err);
/* A flexible body's static deflection under the present mount loads; change gets the largest
 * change of the mounts' elastic motion [m or rad] (0 for a rigid chassis). */
frStatus fr_flex_static_update(frVehicle *v, double *change, frError *err);
/* Each corner's tie rod or toe link force on the chassis at the last solve (world [N]; zero
 * where the solve has no link). */
void fr_static_link_forces(const frStatic *s, const frStaticSpec *spec,
                           double f[FR_CORNER_COUNT][3]);
/* A flexible body's one-way loads (tie rods, toe links, anti-roll bars) at rest: the links'
 * forces on the chassis link_w (world) and the bars' v->d.arb_force, as the loads of the last
 * step (what fr_vehicle_flex_static and the next step start from). */
void fr_flex_static_loads(frVehicle *v, const double link_w[FR_CORNER_COUNT][3]);
/* Number of pose rates fr_static_tangent gives (6 per free body). */
size_t fr_static_dof(const frStatic *s);
/* The multipliers a solve starts from (the last solve's), fr_static_mult_count of them: taken
 * and put back with the poses (fr_vehicle_state_save) around solves aside, the next solve
 * runs as if those had not been made. */
size_t fr_static_mult_count(const frStatic *s);
void fr_static_mult_get(const frStatic *s, double *lam);
void fr_static_mult_set(frStatic *s, const double *lam);
/* The rate of point r (body k's frame) under the pose rates dx: v + w x (R r) (zero for a
 * body held). */
void fr_static_point_rate(const frStatic *s, const double *dx, int k, const double r[3],
                          double rate[3]);
/* Move the free bodies by eps times the pose rates dx (from the solved poses), or back to
 * them (dx NULL). */
void fr_static_move(frStatic *s, const double *dx, double eps);
/* The ideal-joint linkage of corner i at the present pose: the Jacobian of the rigid-joint
 * model's joints of the corner (lower-arm revolute, ball joint, strut, tie rod or toe link,
 * spherical top mount, the wheel-centre hold of spec; ideal joints in place of bushings) in
 * the corner's bodies' pose rates (by role: 6 each, velocity of the centre
 * of mass then angular rate, world; zero for a body held), and each row's joint. Returns the
 * number of rows (0: out of memory). Singular where the linkage is at a lock. */
#define FR_LINKAGE_ROWS 18
#define FR_LINKAGE_COLS (6 * FR_ROLE_COUNT)
int fr_static_linkage(const frStatic *s, const frStaticSpec *sp, int i,
                      double J[FR_LINKAGE_ROWS][FR_LINKAGE_COLS],
                      const char *joint[FR_LINKAGE_ROWS]);

/* The linear model's access to a solver (src/linear): the body of pose slot `slot`; the row
 * of the chassis x hold (-1: none); the residual (6 per free body: force, moment about the
 * centre of mass, world, with the reactions J^T lambda of the solved multipliers; then the
 * joint rows) at the solved poses moved by eps dx (dx NULL: not moved) with the free bodies'
 * velocities vel (6 per body: centre-of-mass velocity, angular rate, world; NULL: at rest),
 * the joints' Jacobian (rows x 6 per free body) into J where not NULL; the bodies put back at
 * the solved poses at rest afterwards (the corner results stay those of the evaluation). */
int fr_static_body(const frStatic *s, int slot);
int fr_static_xfix_row(const frStatic *s);
frStatus fr_static_eval(frStatic *s, const frStaticSpec *sp, const double *dx, double eps,
                        const double *vel, double *r, double *J, frError *err);

#endif
