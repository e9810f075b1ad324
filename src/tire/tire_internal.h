/* Tires: the vertical contact models behind their table of operations (each model's own
 * parameters and work behind pointers, their types in its own file, tire_<model>.c), the
 * registry of all models, and the tire force element with its relaxation state
 * (tire_model.c). Not part of the public API. */
#ifndef FLEXRIDE_TIRE_INTERNAL_H
#define FLEXRIDE_TIRE_INTERNAL_H

#include "flexride/config.h"
#include "road_internal.h"
#include "tire_tir.h" /* frTireRing (the .tir reader) */

typedef struct frTireParams frTireParams;

#define FR_TIRE_SLICES_MAX 16 /* lateral slices of a tire's tread, at most */
/* A tire of slices: each slice's effective road (the contact stage's) on its own road line. */
typedef struct frTireSlices {
  double height[FR_TIRE_SLICES_MAX]; /* effective road height under slice k [m] (nslice) */
  double slope[FR_TIRE_SLICES_MAX];  /* its slope dz/dx [-] (nslice) */
  double fz[FR_TIRE_SLICES_MAX];     /* its normal load, the tire's last evaluation [N] */
} frTireSlices;

/* A vertical contact model. Its own parameters (size bytes of plain data: a copy is a memcpy)
 * hang behind p->contact, allocated by the loader, owned by the holder of the parameters and
 * freed with it; its work for one tire (work_size bytes of hints and caches, no state: all
 * zero is valid) is the host's (fr_tire_work_new). */
typedef struct frTireOps {
  const char *name; /* "model:" in a tire mapping */
  size_t size;      /* bytes of its parameters (0: none) */
  size_t work_size; /* bytes of its work for one tire (0: none) */
  /* optional: read the model's own keys of tire mapping m into p->contact (size bytes,
     zeroed), after the common parameters; file:line:col errors. NULL: no keys of its own. */
  frStatus (*read)(frCfg m, frTireParams *p, frError *err);
  /* Effective road under the tire: height [m] and slope dz/dx [-] at wheel centre x [m]. */
  void (*effective_road)(const frTireParams *p, const frRoadTrack *t, double x, double *height,
                         double *slope);
  /* optional: effective_road with the tire's work w (hints, caches), the same result bit for
     bit. NULL: effective_road. */
  void (*effective_road_work)(const frTireParams *p, const frRoadTrack *t, double x, void *w,
                              double *height, double *slope);
} frTireOps;
extern const frTireOps fr_tire_cam_ops, fr_tire_point_ops;
/* Every contact model, NULL-terminated: the tire loader and the conformance test use it. */
extern const frTireOps *const fr_tire_models[];
const frTireOps *fr_tire_ops_find(const char *name);

struct frTireParams {
  const frTireOps *ops; /* vertical contact model */
  double r0;            /* unloaded radius [m] */
  double cz;            /* vertical stiffness [N/m] */
  double kz;            /* vertical damping [N s/m] */
  double width;         /* section width [m] */
  double fz_nom;        /* nominal load [N] (contact length) */
  double q_ra1, q_ra2;  /* contact half-length a = r0 (q_ra2 rho/r0 + q_ra1 sqrt(rho/r0)) [-] */
  void *contact;        /* the contact model's own parameters (ops->size bytes), owned */
  double c_kappa;       /* longitudinal slip stiffness [N] */
  double c_alpha;       /* cornering stiffness [N/rad] */
  double sigma_x;       /* longitudinal relaxation length [m] */
  double sigma_y;       /* lateral relaxation length [m] */
  double c_x, c_y;      /* carcass damping, longitudinal and lateral [N s/m] */
  double mu;            /* friction coefficient [-] */
  double f_rr;          /* rolling resistance coefficient [-] */
  int nslice;           /* lateral slices across the width, each on its own road line [-]
                           (1: one line contact under the wheel centre) */
  frTireRing ring;      /* a .tir file's rigid-ring parameters, for the ring model (tire_tir.h) */
};
/* Read a "tire:" mapping (defaults: MF-Swift 205/60R15), the contact model by "model:" from
 * the registry (default cam); p->contact allocated on success only (free it with
 * fr_tire_params_free). */
frStatus fr_tire_read(frCfg m, frTireParams *p, frError *err);
/* p's contact parameters replaced by a copy of their own (p was copied from another holder);
 * on failure p holds none. FR_ERR_NOMEM. */
frStatus fr_tire_params_copy(frTireParams *p, frError *err);
void fr_tire_params_free(frTireParams *p);
/* A zeroed work of p's contact model for one tire (NULL: out of memory), and its release. */
void *fr_tire_work_new(const frTireParams *p);
void fr_tire_work_free(void *w);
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

/* The tire's slices (tire_slices.c). Lateral offset of slice k's centre line from the wheel
 * centre along the spin axis (left +) [m]. */
double fr_tire_slice_offset(const frTireParams *p, int k);
/* The slices' offsets into out (p->nslice of them; none for a tire of one slice): the road
 * lines a road needs for this tire, either side of each track (fr_road_build_lines). */
size_t fr_tire_slice_offsets(const frTireParams *p, double *out);
/* Effective road under the tire at wheel centre x [m] on track (FR_TRACK_LEFT/RIGHT) of road,
 * spin the unit spin axis: one slice, the contact model on the track (with its work w, may be
 * NULL); several, each slice's on its road line at x + offset spin[0] into sl, *height and
 * *slope their means. */
void fr_tire_contact(const frTireParams *p, const frRoad *road, int track, double x,
                     const double spin[3], void *w, double *height, double *slope,
                     frTireSlices *sl);
/* fr_tire_eval of a tire of slices (p->nslice > 1) on each slice's effective road (sl's
 * height and slope, from fr_tire_contact), the slices' loads into sl->fz. fr_tire_eval of such
 * a tire takes in's effective road under every slice. */
void fr_tire_eval_slices(const frTireParams *p, const frTireIn *in, frTireSlices *sl, double h,
                         const frTireState *s, frTireOut *out);
/* The tire forces from the normal load fz [N] at deflection rho [m] on the effective slope
 * [-], its centre of pressure y_c [m] across the contact along the spin axis (fr_tire_eval's
 * second half, shared). */
void fr_tire_finish(const frTireParams *p, const frTireIn *in, double h, const frTireState *s,
                    double slope, double fz, double rho, double y_c, frTireOut *out);

#endif
