/* Step stage "road contact": the effective road (height, slope) under each tire from its
 * contact model over the wheel's track (the road read at world x plus the frame's travel); a
 * tire of slices reads each slice's on its own road line (tire_slices.c). */
#include "vehicle_internal.h"

frStatus fr_stage_contact(frVehicle *v, const frStepArgs *a, frError *err) {
  (void)err;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    const frCornerModel *c = &v->model->corner[i];
    frCornerData *d = &v->d.c[i];
    const double *p = v->d.wheel[i].wc;
    fr_tire_contact(&c->tire, a->road, c->side > 0 ? FR_TRACK_LEFT : FR_TRACK_RIGHT,
                    p[0] + v->d.road_shift, v->d.wheel[i].spin, d->contact, &d->out.road_height,
                    &d->out.road_slope, &d->slices);
    /* rig: the post's plate under the tire and each of its slices (0 off the rig) */
    d->out.road_height += v->d.post_z[i];
    for (int k = 0; k < c->tire.nslice && c->tire.nslice > 1; k++)
      d->slices.height[k] += v->d.post_z[i];
  }
  v->d.next_set |= FR_NEXT_ROAD;
  return FR_OK;
}
