/* Internal helpers of the 1-D beam modules: constants and the Krylov-Duncan functions of
 * a uniform Euler-Bernoulli member, shared by the exact method and the forced response. */
#ifndef FLEXBODY_BEAM_INTERNAL_H
#define FLEXBODY_BEAM_INTERNAL_H

#include "flexbody/beam.h"

#include "flexbody/fb_math.h"

/* A uniform member between two break points. */
typedef struct fbBeamMember {
  double x0, l;  /* start [m], length [m] */
  double EI, mu; /* bending stiffness [N m^2], mass per length [kg/m] */
} fbBeamMember;

/* Krylov-Duncan functions S, T, U, V of z (series for small z). */
void fb_beam_krylov(double z, double *S, double *T, double *U, double *V);
/* Members of the exact model (between the break points of the system). Returns count. */
size_t fb_beam_members(const fbBeamModel *m, fbBeamSystem sys, fbBeamMember *mem, size_t max);
/* Allocate a response record of t_end * fs + 1 samples (zeroed). */
fbStatus fb_beam_response_alloc(const fbBeamModel *m, const fbBeamRun *run, fbBeamResponse *r,
                                fbError *err);
/* Times where the impulse starts or ends under a tire, sorted, then t_end; returns count
 * (tb holds at least 2 nsupport + 1). */
size_t fb_beam_road_breaks(const fbBeamModel *m, const fbBeamRoad *road, double t_end, double *tb);

/* The model valid (fb_beam_validate) and a road it can be driven over: speed > 0, width > 0,
 * t0 >= 0, a support (FB_ERR_INPUT otherwise). */
fbStatus fb_beam_validate_road(const fbBeamModel *m, const fbBeamRoad *road, fbError *err);

#endif
