/* Step stage "road contact": the effective road (height, slope) under each tire from its
 * contact model over the wheel's track (the road read at world x plus the frame's travel). */
#include "vehicle_internal.h"

void fr_stage_contact(frVehicle *v, const frRoad *road) {
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    const frCornerModel *c = &v->model->corner[i];
    double p[3];
    fr_wheel_centre(v, i, p, NULL);
    const frRoadTrack *t = &road->track[c->side > 0 ? FR_TRACK_LEFT : FR_TRACK_RIGHT];
    c->tire.ops->effective_road(&c->tire, t, p[0] + v->road_shift, &v->c[i].out.road_height,
                                &v->c[i].out.road_slope);
  }
}
