/* Step stage "road contact": the effective road (height, slope) under each tire from its
 * contact model over the wheel's track (the road read at world x plus the frame's travel). */
#include "vehicle_internal.h"

frStatus fr_stage_contact(frVehicle *v, const frStepArgs *a, frError *err) {
  (void)err;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    const frCornerModel *c = &v->model->corner[i];
    frCornerOut *o = &v->d.c[i].out;
    const double *p = v->d.wheel[i].wc;
    const frRoadTrack *t = &a->road->track[c->side > 0 ? FR_TRACK_LEFT : FR_TRACK_RIGHT];
    const frTireOps *ops = c->tire.ops;
    if (ops->effective_road_work)
      ops->effective_road_work(&c->tire, t, p[0] + v->d.road_shift, v->d.c[i].contact,
                               &o->road_height, &o->road_slope);
    else
      ops->effective_road(&c->tire, t, p[0] + v->d.road_shift, &o->road_height, &o->road_slope);
    o->road_height += v->d.post_z[i]; /* rig: the post's plate under the tire (0 off the rig) */
  }
  v->d.next_set |= FR_NEXT_ROAD;
  return FR_OK;
}
