/* Tire contact model "point": the road height and slope directly below the wheel centre (a
 * point follower, no enveloping). A reference for the enveloping models. */
#include "tire_internal.h"

static void fr_point_effective(const frTireParams *p, const frRoadTrack *t, double x,
                               double *height, double *slope) {
  (void)p;
  size_t i = fr_road_segment(t, x);
  double x0 = t->x[i], x1 = t->x[i + 1];
  double g = (t->z[i + 1] - t->z[i]) / (x1 - x0);
  double s = x < x0 ? x0 : (x > x1 ? x1 : x);
  *height = t->z[i] + g * (s - x0);
  *slope = (x >= x0 && x <= x1) ? g : 0.0;
}

/* no keys of its own: the table's read is absent */
const frTireOps fr_tire_point_ops = {.name = "point", .effective_road = fr_point_effective};
