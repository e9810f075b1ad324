/* Tires: the vertical contact models behind their table of operations (each model's own
 * parameters touched only by its file, tire_<model>.c), the registry of all models, and the
 * tire force element with its relaxation state (tire_model.c). Not part of the public API. */
#ifndef FLEXRIDE_TIRE_INTERNAL_H
#define FLEXRIDE_TIRE_INTERNAL_H

#include "flexride/config.h"
#include "road_internal.h"

typedef struct frTireParams frTireParams;

/* Nodes of the cam's lift table, at v = k / FR_CAM_TABLE of the half-length. */
#define FR_CAM_TABLE 128

/* Parameters of the tandem elliptical cam (tire_cam.c only). */
typedef struct frTireCam {
  double shift, length, height, order; /* MF-Swift ELLIPS_SHIFT, _LENGTH, _HEIGHT, _ORDER [-] */
  double a_e, b_e, c_e, l_s;           /* derived: ellipse half-length, height [m], order [-], cam
                                          spacing [m] */
  double inv_a;                        /* 1 / a_e [1/m] */
  double lift[FR_CAM_TABLE];           /* lift at the nodes [m] */
  double lift_dv[FR_CAM_TABLE];        /* its derivative in v there [m] */
} frTireCam;

/* A contact model's own parameters: the member of the model in ops, which only its ops touch
 * (the tire parameters stay a flat value, copied left to right and saved with the model). */
typedef union frTireContact {
  frTireCam cam; /* "cam" */
} frTireContact;

/* Slots of the cam's cache of slope points (by segment index). */
#define FR_CAM_SLOTS 64

/* Work of the cam for one tire over a run: hints and a cache, no state: the effective road
 * is the same bit for bit whatever they hold (all zero is valid). */
typedef struct frTireCamSlot {
  double g;    /* slope of a segment [-] (the key) */
  double u;    /* offset where the contour has slope g [m] */
  double lift; /* lift there [m] */
} frTireCamSlot;
typedef struct frTireCamWork {
  size_t hint[2][3]; /* per cam (front, rear): segment last found at the contour's start, centre,
                        end */
  frTireCamSlot slot[FR_CAM_SLOTS]; /* by segment index */
} frTireCamWork;

/* A contact model's work for one tire over a run (in the vehicle's data, never in the model). */
typedef union frTireWork {
  frTireCamWork cam; /* "cam" */
} frTireWork;

/* A vertical contact model. */
typedef struct frTireOps {
  const char *name; /* "model:" in a tire mapping */
  /* optional: read the model's own keys of tire mapping m into p->contact, after the common
     parameters; file:line:col errors. NULL: the model has no keys of its own. */
  frStatus (*read)(frCfg m, frTireParams *p, frError *err);
  /* Effective road under the tire: height [m] and slope dz/dx [-] at wheel centre x [m]. */
  void (*effective_road)(const frTireParams *p, const frRoadTrack *t, double x, double *height,
                         double *slope);
  /* optional: effective_road with the tire's work w (hints, caches), the same result bit for
     bit. NULL: effective_road. */
  void (*effective_road_work)(const frTireParams *p, const frRoadTrack *t, double x, frTireWork *w,
                              double *height, double *slope);
} frTireOps;
extern const frTireOps fr_tire_cam_ops, fr_tire_point_ops;
/* Every contact model, NULL-terminated: the tire loader and the conformance test use it. */
extern const frTireOps *const fr_tire_models[];
const frTireOps *fr_tire_ops_find(const char *name);
/* Height of the lowest point of one elliptical cam centred at xc on the track [m]. */
double fr_cam_height(const frTireParams *p, const frRoadTrack *t, double xc);
/* The same with the work w and the cam's segment hints hint[3] (bit for bit). */
double fr_cam_height_work(const frTireParams *p, const frRoadTrack *t, double xc, size_t hint[3],
                          frTireCamWork *w);

struct frTireParams {
  const frTireOps *ops;  /* vertical contact model */
  double r0;             /* unloaded radius [m] */
  double cz;             /* vertical stiffness [N/m] */
  double kz;             /* vertical damping [N s/m] */
  double width;          /* section width [m] */
  double fz_nom;         /* nominal load [N] (contact length) */
  double q_ra1, q_ra2;   /* contact half-length a = r0 (q_ra2 rho/r0 + q_ra1 sqrt(rho/r0)) [-] */
  frTireContact contact; /* the contact model's own parameters */
  double c_kappa;        /* longitudinal slip stiffness [N] */
  double c_alpha;        /* cornering stiffness [N/rad] */
  double sigma_x;        /* longitudinal relaxation length [m] */
  double sigma_y;        /* lateral relaxation length [m] */
  double c_x, c_y;       /* carcass damping, longitudinal and lateral [N s/m] */
  double mu;             /* friction coefficient [-] */
  double f_rr;           /* rolling resistance coefficient [-] */
};
/* Read a "tire:" mapping (defaults: MF-Swift 205/60R15), the contact model by "model:" from
 * the registry (default cam). */
frStatus fr_tire_read(frCfg m, frTireParams *p, frError *err);
/* Half contact length [m] at deflection rho [m]. */
double fr_tire_half_length(const frTireParams *p, double rho);

/* Tire state and one evaluation. */
typedef struct frTireState {
  double ux, uy; /* contact deflections (relaxation states) [m] */
} frTireState;
typedef struct frTireIn {
  double wc[3];    /* wheel centre, world [m] */
  double vwc[3];   /* wheel centre velocity [m/s] */
  double spin[3];  /* unit spin axis, world, pointing to the vehicle's left [-] */
  double omega[3]; /* wheel angular velocity [rad/s] */
  double height;   /* effective road height [m] */
  double slope;    /* effective road slope [-] */
} frTireIn;
typedef struct frTireOut {
  double f[3];       /* force on the wheel, world [N] */
  double point[3];   /* application point, world [m] */
  double fz, fx, fy; /* normal, longitudinal, lateral [N] */
  double m_rr;       /* rolling resistance moment about the spin axis (left +) [N m] */
  double rho;        /* vertical deflection [m] */
  frTireState next;  /* the relaxation state at the step's end: what the forces use */
} frTireOut;
/* Tire forces over a step h [s] from the relaxation state s, which is not moved: the forces
 * use the state relaxed over h (out->next; h = 0: s itself), for the caller to commit. */
void fr_tire_eval(const frTireParams *p, const frTireIn *in, double h, const frTireState *s,
                  frTireOut *out);
/* fr_tire_eval and the commit: s advanced to out->next (the element on its own). */
void fr_tire_force(const frTireParams *p, const frTireIn *in, double h, frTireState *s,
                   frTireOut *out);

#endif
