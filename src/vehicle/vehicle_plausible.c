/* Physical plausibility of a run's vehicle, checked before the static solve so that a value
 * far off (a spring rate of 1 N/m, a preload of 1 MN, a chassis of 1e6 kg, a tire of 1 N/m)
 * is refused at its key with a value that works, not found later as a linkage that does not
 * close. Each corner's static load (the chassis weight shared by the wheel centres' lever
 * arms, the unsprung parts added at the tire) against what its spring pushes at the stops
 * (at the wheel: times the template's seat ratio, the unit's travel per wheel travel). */
#include <math.h>
#include <stdio.h>

#include "vehicle_internal.h"

/* The strut carries the corner's sprung load times a motion ratio near 1 (0.98-1.0 on the
 * bundled corners): a factor of 1.25 either way leaves room for other geometry, so a refused
 * vehicle is refused whatever its ratio. */
#define FR_PL_MARGIN 1.25
/* Largest static tire deflection, a fraction of the unloaded radius: 0.15 r0 is 48 mm on the
 * sedan's tire (13 mm at its 310.5 kN/m), beyond it the rim would stand on the road. */
#define FR_PL_TIRE_SAG 0.15

typedef struct frPlCorner {
  double share;  /* fraction of the chassis weight on the corner [-] */
  double ws, wt; /* sprung load, load on the tire [N] */
  double hold;   /* spring push at the bump stop's contact [N] */
  double lift;   /* spring push at the rebound stop's contact [N] */
  double ratio;  /* the template's seat ratio: pushes at the wheel are ratio times the
                    spring's (hold, lift are at the wheel) [-] */
  double span_b; /* spring deflection from free length at the bump contact [m] */
  double span_r; /* the same at the rebound contact [m] */
} frPlCorner;

static const char *const fr_pl_axle[2] = {"front", "rear"};

/* Corner i's loads and spring pushes; share from the wheel centres (the chassis centre of
 * mass between them, lengthwise and across each axle). */
static void fr_pl_corner(const frVehicleModel *m, int i, frPlCorner *p) {
  const frCornerModel *c = &m->corner[i];
  const double *w[4];
  for (int k = 0; k < 4; k++)
    w[k] = m->corner[k].hp[FR_HP_WHEEL_CENTRE];
  double xf = 0.5 * (w[0][0] + w[1][0]), xr = 0.5 * (w[2][0] + w[3][0]);
  double ax = i < 2 ? (m->chassis.cg[0] - xr) / (xf - xr) : (xf - m->chassis.cg[0]) / (xf - xr);
  const double *l = w[i & ~1], *r = w[i | 1];
  double side = (m->chassis.cg[1] - r[1]) / (l[1] - r[1]);
  p->share = ax * ((i & 1) ? 1.0 - side : side);
  p->ws = p->share * m->chassis.mass * FR_GRAVITY;
  double mu = fr_corner_mass(c);
  p->wt = p->ws + mu * FR_GRAVITY;
  double lb = c->strut_design - c->bump.clearance, lr = c->strut_design + c->rebound.clearance;
  p->ratio = c->seat_ratio;
  p->hold = p->ratio * fr_spring_force(&c->spring, lb);
  p->lift = p->ratio * fr_spring_force(&c->spring, lr);
  p->span_b = c->spring.free_length - lb, p->span_r = c->spring.free_length - lr;
}

/* The chassis mass when every corner fails alike: too heavy for all springs or too light. */
static frStatus fr_pl_mass(const frVehicleModel *m, const frPlCorner *p, frError *err) {
  const char *at = m->at_mass[0] ? m->at_mass : m->body.at_model;
  const char *key = m->at_mass[0] ? "vehicle.chassis.mass" : "vehicle.body.model";
  double hi = INFINITY, lo = 0.0;
  int sink = 0, rise = 0;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    hi = fmin(hi, p[i].hold / (p[i].share * FR_GRAVITY)); /* the values that work: no margin */
    lo = fmax(lo, p[i].lift / (p[i].share * FR_GRAVITY));
    sink += p[i].hold * FR_PL_MARGIN < p[i].ws;
    rise += p[i].lift > FR_PL_MARGIN * p[i].ws;
  }
  if (sink == FR_CORNER_COUNT)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: %s: expected a chassis mass the springs hold above their bump "
                        "stops, at most about %.4g kg, found %g kg (the static load of corner "
                        "FL %.4g N against its spring's %.4g N at the bump stop)",
                        at, key, hi, m->chassis.mass, p[0].ws, p[0].hold);
  if (rise == FR_CORNER_COUNT)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: %s: expected a chassis mass that compresses the springs below "
                        "their rebound stops, at least about %.4g kg, found %g kg",
                        at, key, lo, m->chassis.mass);
  return FR_OK;
}

/* A spring that cannot hold its corner's load above the bump stop: the rate (or curve) that
 * would. */
static frStatus fr_pl_sink(const frCornerModel *c, int i, const frPlCorner *p, frError *err) {
  const char *ax = fr_pl_axle[i / 2], *name = fr_corner_name(i);
  double need = p->ws / p->ratio; /* the spring's push that holds the load: works whatever
                                     the margin */
  if (c->spring.rate > 0 && p->span_b > 0)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: vehicle.%s.spring.rate: corner %s: the spring pushes %.4g N at its "
                        "bump stop (%g mm of compression from design) against a static load of "
                        "about %.4g N: the corner would sink onto its stops; expected a rate of "
                        "at least %.4g N/m, found %g",
                        c->at_rate, ax, name, p->hold / p->ratio, 1e3 * c->bump.clearance, need,
                        (need - c->spring.preload) / p->span_b, c->spring.rate);
  return fr_error_set(err, FR_ERR_INPUT,
                      "%s: vehicle.%s.spring: corner %s: the spring pushes %.4g N at its bump "
                      "stop against a static load of about %.4g N (the corner would sink onto "
                      "its stops): expected a spring (rate or curve, free_length, preload) "
                      "pushing at least %.4g N there",
                      c->at_rate, ax, name, p->hold / p->ratio, need, need);
}

/* A spring that lifts its corner onto the rebound stop: the preload (or free length) that
 * would not. */
static frStatus fr_pl_rise(const frCornerModel *c, int i, const frPlCorner *p, frError *err) {
  const char *ax = fr_pl_axle[i / 2], *name = fr_corner_name(i);
  double excess = (p->lift - p->ws) / p->ratio, lift = p->lift / p->ratio, ws = p->ws / p->ratio;
  if (c->spring.preload > 0)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: vehicle.%s.spring.preload: corner %s: the spring pushes %.4g N at "
                        "its rebound stop (%g mm of extension from design) against a static "
                        "load of about %.4g N: the corner would lift onto its stop; expected a "
                        "preload of at most %.4g N, found %g",
                        c->at_preload, ax, name, lift, 1e3 * c->rebound.clearance, ws,
                        fmax(0.0, c->spring.preload - excess), c->spring.preload);
  double k = c->spring.rate;
  return fr_error_set(err, FR_ERR_INPUT,
                      "%s: vehicle.%s.spring.free_length: corner %s: the spring pushes %.4g N "
                      "at its rebound stop against a static load of about %.4g N (the corner "
                      "would lift onto its stop): expected a free length of at most %.6g m, "
                      "found %g",
                      c->at_free, ax, name, lift, ws,
                      k > 0 ? c->spring.free_length - excess / k : c->strut_design,
                      c->spring.free_length);
}

frStatus fr_vehicle_model_plausible(const frVehicleModel *m, frError *err) {
  frPlCorner p[FR_CORNER_COUNT];
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    fr_pl_corner(m, i, &p[i]);
    if (!(p[i].share > 0) || !(p[i].share < 1)) return FR_OK; /* the centre-of-mass check's */
  }
  frStatus st = fr_pl_mass(m, p, err);
  for (int i = 0; i < FR_CORNER_COUNT && st == FR_OK; i++) {
    const frCornerModel *c = &m->corner[i];
    if (p[i].hold * FR_PL_MARGIN < p[i].ws)
      st = fr_pl_sink(c, i, &p[i], err);
    else if (p[i].lift > FR_PL_MARGIN * p[i].ws)
      st = fr_pl_rise(c, i, &p[i], err);
    else if (p[i].wt / c->tire.cz > FR_PL_TIRE_SAG * c->tire.r0)
      st = fr_error_set(err, FR_ERR_INPUT,
                        "%s: vehicle.%s.tire.vertical_stiffness: corner %s: a static load of "
                        "about %.4g N deflects the tire %.4g mm, beyond %g of its radius "
                        "(%.4g mm): expected a stiffness of at least %.4g N/m, found %g",
                        c->at_tire_k, fr_pl_axle[i / 2], fr_corner_name(i), p[i].wt,
                        1e3 * p[i].wt / c->tire.cz, FR_PL_TIRE_SAG,
                        1e3 * FR_PL_TIRE_SAG * c->tire.r0, p[i].wt / (FR_PL_TIRE_SAG * c->tire.r0),
                        c->tire.cz);
  }
  return st;
}
