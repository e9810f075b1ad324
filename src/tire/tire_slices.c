/* The tire's width: N lateral slices of equal width across the tread, each a contact of the
 * tire's model (tandem cam, point) on its own road line at the slice's offset from the wheel
 * track. Each slice carries 1/N of the vertical stiffness and damping on its own deflection,
 * the wheel's camber included (the slice's centre lies along the spin axis); the normal load
 * is their sum, the effective slope their load-weighted mean, the contact point shifted across
 * to the centre of pressure (the overturning moment of the lateral distribution); the
 * longitudinal and lateral forces come from the summed load as for one line contact. */
#include <math.h>

#include "flexbody/fb_math.h"
#include "tire_internal.h"

double fr_tire_slice_offset(const frTireParams *p, int k) {
  return p->width * (((double)k + 0.5) / (double)p->nslice - 0.5);
}

size_t fr_tire_slice_offsets(const frTireParams *p, double *out) {
  if (p->nslice <= 1) return 0;
  for (int k = 0; k < p->nslice; k++)
    out[k] = fr_tire_slice_offset(p, k);
  return (size_t)p->nslice;
}

/* The contact model on one line, with its work w when it has one. */
static void fr_tire_line(const frTireParams *p, const frRoadTrack *t, double x, void *w,
                         double *height, double *slope) {
  if (p->ops->effective_road_work && w)
    p->ops->effective_road_work(p, t, x, w, height, slope);
  else
    p->ops->effective_road(p, t, x, height, slope);
}

void fr_tire_contact(const frTireParams *p, const frRoad *road, int track, double x,
                     const double spin[3], void *w, double *height, double *slope,
                     frTireSlices *sl) {
  if (p->nslice <= 1) {
    fr_tire_line(p, &road->track[track], x, w, height, slope);
    return;
  }
  size_t ws = p->ops->work_size;
  double hs = 0.0, gs = 0.0;
  for (int k = 0; k < p->nslice; k++) {
    double s = fr_tire_slice_offset(p, k);
    void *wk = w && ws ? (char *)w + (size_t)k * ws : NULL;
    fr_tire_line(p, fr_road_line(road, track, s), x + s * spin[0], wk, &sl->height[k],
                 &sl->slope[k]);
    hs += sl->height[k];
    gs += sl->slope[k];
  }
  *height = hs / p->nslice;
  *slope = gs / p->nslice;
}

/* Normal load of slice k at offset o [m] on a road of height hr [m] and slope g [-]: its share
 * of the stiffness and damping on its own deflection, the slice's centre the wheel centre
 * moved o along the spin axis (so camber lifts one side); *rho its deflection [m]. ws is the
 * velocity of a point on the spin axis per metre of offset. */
static double fr_slice_load(const frTireParams *p, const frTireIn *in, const double ws[3], double o,
                            double hr, double g, double *rho) {
  double nz = 1.0 / sqrt(1.0 + g * g);
  double z = in->wc[2] + o * in->spin[2];
  double vz = in->vwc[2] + o * ws[2], vx = in->vwc[0] + o * ws[0];
  *rho = p->r0 - (z - hr) * nz;
  double rho_dot = -(vz - g * vx) * nz;
  double f = *rho > 0.0 ? (p->cz * *rho + p->kz * rho_dot) / (double)p->nslice : 0.0;
  return f > 0.0 ? f : 0.0;
}

void fr_tire_eval_slices(const frTireParams *p, const frTireIn *in, frTireSlices *sl, double h,
                         const frTireState *s, frTireOut *out) {
  double ws[3], share = 1.0 / (double)p->nslice, h_mean = 0.0, g_mean = 0.0;
  fb_cross3(in->omega, in->spin, ws);
  for (int k = 0; k < p->nslice; k++)
    h_mean += share * sl->height[k], g_mean += share * sl->slope[k];
  /* the sum, the load-weighted slope, and the centre of pressure from the slices' loads less
     those on the level road at their mean height: the road's shape across the tread shifts
     it, the camber on a level road does not (that moment is the tire's own characteristic, as
     for one line contact) */
  double fz = 0.0, fg = 0.0, fy = 0.0, rho_mean = 0.0, rho, rho_level;
  for (int k = 0; k < p->nslice; k++) {
    double o = fr_tire_slice_offset(p, k), g = sl->slope[k];
    double f = fr_slice_load(p, in, ws, o, sl->height[k], g, &rho);
    double f_level = fr_slice_load(p, in, ws, o, h_mean, g_mean, &rho_level);
    sl->fz[k] = f;
    fz += f, fg += f * g, fy += (f - f_level) * o;
    rho_mean += share * rho;
  }
  /* the rolling radius from the wheel centre's deflection over the slices' mean road (the
     centre's on a level road, whatever the camber); off the ground, the mean slope */
  double slope = fz > 0.0 ? fg / fz : g_mean;
  fr_tire_finish(p, in, h, s, slope, fz, rho_mean, fz > 0.0 ? fy / fz : 0.0, out);
}
