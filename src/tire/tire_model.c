/* Tire force element between a wheel body and the road: vertical force from the deflection
 * over the effective road of the contact model (tire_cam.c, tire_point.c), normal to the
 * effective road plane so an obstacle's slope gives a horizontal force; longitudinal and
 * lateral forces from contact deflections with first-order relaxation (du/dt + |Vx| u / sigma
 * = -V_s, integrated exactly over a step) through the carcass spring C/sigma and an optional
 * carcass damper, friction-limited; rolling resistance as a moment on the wheel spin. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "tire_internal.h"

#define FR_TIRE_MODELS_MAX 16

const frTireOps *const fr_tire_models[] = {&fr_tire_cam_ops, &fr_tire_point_ops, NULL};

const frTireOps *fr_tire_ops_find(const char *name) {
  for (size_t i = 0; fr_tire_models[i]; i++)
    if (!strcmp(fr_tire_models[i]->name, name)) return fr_tire_models[i];
  return NULL;
}

double fr_tire_half_length(const frTireParams *p, double rho) {
  if (rho <= 0.0) return 0.0;
  double s = rho / p->r0;
  return p->r0 * (p->q_ra2 * s + p->q_ra1 * sqrt(s));
}

/* Longitudinal and lateral force from the relaxation states s relaxed over the step h into
 * n (what the force uses; s itself is not moved), friction-limited. */
static void fr_tire_slip(const frTireParams *p, double fz, double vx, double vsx, double vsy,
                         double h, const frTireState *s, frTireState *n, double *fx, double *fy) {
  if (fz <= 0.0) {
    n->ux = n->uy = 0.0;
    *fx = *fy = 0.0;
    return;
  }
  /* exact over the step for constant slip velocity: u' = -V_s - (|Vx| / sigma) u */
  double ax = fabs(vx) / p->sigma_x, ay = fabs(vx) / p->sigma_y;
  double ex = exp(-ax * h), ey = exp(-ay * h);
  double gx = ax * h > 1e-9 ? (1.0 - ex) / ax : h, gy = ay * h > 1e-9 ? (1.0 - ey) / ay : h;
  n->ux = s->ux * ex - vsx * gx;
  n->uy = s->uy * ey - vsy * gy;
  /* carcass spring C/sigma and damper c in parallel, on the deflection and its rate */
  double lx = p->c_kappa * n->ux / p->sigma_x + p->c_x * (-vsx - ax * n->ux);
  double ly = p->c_alpha * n->uy / p->sigma_y + p->c_y * (-vsy - ay * n->uy);
  double mag = hypot(lx, ly), lim = p->mu * fz;
  double scale = mag > 1e-12 ? lim * tanh(mag / lim) / mag : 1.0;
  *fx = lx * scale;
  *fy = ly * scale;
}

void fr_tire_eval(const frTireParams *p, const frTireIn *in, double h, const frTireState *s,
                  frTireOut *out) {
  if (p->nslice > 1) { /* in's effective road under every slice */
    frTireSlices sl;
    for (int k = 0; k < p->nslice; k++)
      sl.height[k] = in->height, sl.slope[k] = in->slope;
    fr_tire_eval_slices(p, in, &sl, h, s, out);
    return;
  }
  double nn = sqrt(1.0 + in->slope * in->slope);
  double d = (in->wc[2] - in->height) * (1.0 / nn);
  double rho = p->r0 - d;
  double rho_dot = -(in->vwc[2] - in->slope * in->vwc[0]) * (1.0 / nn);
  double fz = rho > 0.0 ? p->cz * rho + p->kz * rho_dot : 0.0;
  if (fz < 0.0) fz = 0.0;
  fr_tire_finish(p, in, h, s, in->slope, fz, rho, 0.0, out);
}

void fr_tire_finish(const frTireParams *p, const frTireIn *in, double h, const frTireState *s,
                    double slope, double fz, double rho, double y_c, frTireOut *out) {
  double nn = sqrt(1.0 + slope * slope);
  double n[3] = {-slope / nn, 0.0, 1.0 / nn};
  /* contact frame: lateral = spin axis in the road plane, longitudinal = lateral x normal */
  double lat[3], lon[3], sn = fb_dot3(in->spin, n);
  for (int k = 0; k < 3; k++)
    lat[k] = in->spin[k] - sn * n[k];
  double ln = sqrt(fb_dot3(lat, lat));
  for (int k = 0; k < 3; k++)
    lat[k] /= ln;
  fb_cross3(lat, n, lon);
  double rl = p->r0 - (rho > 0.0 ? rho : 0.0), arm[3], w_x_r[3], vc[3];
  for (int k = 0; k < 3; k++) {
    out->point[k] = in->wc[k] - rl * n[k];
    if (y_c != 0.0) out->point[k] += y_c * lat[k]; /* the slices' centre of pressure */
    arm[k] = out->point[k] - in->wc[k];
  }
  fb_cross3(in->omega, arm, w_x_r);
  for (int k = 0; k < 3; k++)
    vc[k] = in->vwc[k] + w_x_r[k];
  double vx = fb_dot3(in->vwc, lon), fx, fy;
  fr_tire_slip(p, fz, vx, fb_dot3(vc, lon), fb_dot3(vc, lat), h, s, &out->next, &fx, &fy);
  /* rolling resistance: a moment against the wheel's rolling (the normal pressure's offset
     ahead of the contact centre), so a free-rolling wheel needs f_rr Fz of longitudinal force */
  out->m_rr = -p->f_rr * fz * rl * tanh(vx / 0.5);
  for (int k = 0; k < 3; k++)
    out->f[k] = fz * n[k] + fx * lon[k] + fy * lat[k];
  out->fz = fz;
  out->fx = fx;
  out->fy = fy;
  out->rho = rho;
}

void fr_tire_force(const frTireParams *p, const frTireIn *in, double h, frTireState *s,
                   frTireOut *out) {
  fr_tire_eval(p, in, h, s, out);
  *s = out->next;
}

/* The contact model's own keys: every model's are read and checked, the chosen model's kept
 * (so a file switches model by its "model:" key alone). p->contact set on success only. */
static frStatus fr_tire_contact_read(frCfg m, frTireParams *p, frError *err) {
  void *keep = NULL;
  p->contact = NULL;
  for (size_t i = 0; fr_tire_models[i]; i++) {
    const frTireOps *o = fr_tire_models[i];
    if (!o->read && o != p->ops) continue;
    frTireParams other = *p;
    other.ops = o;
    other.contact = calloc(1, o->size ? o->size : 1);
    if (!other.contact) {
      free(keep);
      return fr_error_set(err, FR_ERR_NOMEM, "tire: out of memory");
    }
    frStatus st = o->read ? o->read(m, &other, err) : FR_OK;
    if (st != FR_OK) {
      free(other.contact);
      free(keep);
      return st;
    }
    if (o == p->ops)
      keep = other.contact;
    else
      free(other.contact);
  }
  p->contact = keep;
  return FR_OK;
}

frStatus fr_tire_params_copy(frTireParams *p, frError *err) {
  if (!p->contact) return FR_OK;
  void *c = malloc(p->ops->size ? p->ops->size : 1);
  if (!c) {
    p->contact = NULL;
    return fr_error_set(err, FR_ERR_NOMEM, "tire: out of memory");
  }
  memcpy(c, p->contact, p->ops->size);
  p->contact = c;
  return FR_OK;
}

void fr_tire_params_free(frTireParams *p) {
  free(p->contact);
  p->contact = NULL;
}

void *fr_tire_work_new(const frTireParams *p) {
  /* one work per slice, each on its own road line */
  size_t ns = p->nslice > 1 ? (size_t)p->nslice : 1;
  return calloc(ns, p->ops && p->ops->work_size ? p->ops->work_size : 1);
}

void fr_tire_work_free(void *w) { free(w); }

/* Tire parameters from a "tire:" mapping; defaults follow the MF-Swift 205/60R15 set. */
frStatus fr_tire_read(frCfg m, frTireParams *p, frError *err) {
  const char *models[FR_TIRE_MODELS_MAX + 1];
  size_t nm = 0;
  for (; fr_tire_models[nm] && nm < FR_TIRE_MODELS_MAX; nm++)
    models[nm] = fr_tire_models[nm]->name;
  models[nm] = NULL;
  int model = 0;
  frStatus st = FR_OK;
  p->contact = NULL;
  p->kz = 150.0, p->width = 0.205, p->fz_nom = 4000.0, p->q_ra1 = 0.6715, p->q_ra2 = 0.7308;
  p->c_kappa = 1.0e5, p->c_alpha = 8.0e4, p->sigma_x = 0.15;
  p->sigma_y = 0.4, p->mu = 1.0, p->f_rr = 0.01, p->c_x = 0.0, p->c_y = 0.0;
  /* a .tir file (file:, tire_tir_map.c) fills them first; the mapping's keys override it */
  int from_file = 0;
  memset(&p->ring, 0, sizeof p->ring);
  if ((st = fr_tire_file_read(m, p, &from_file, err))) return st;
  frNeed need = from_file ? FR_OPTIONAL : FR_REQUIRED; /* .tir: r0 and stiffness given */
  struct {
    const char *key;
    double *v;
    frBound b;
    frNeed need;
  } keys[] = {
      {"r0", &p->r0, FR_BOUND_POS, need},
      {"vertical_stiffness", &p->cz, FR_BOUND_POS, need},
      {"vertical_damping", &p->kz, FR_BOUND_NONNEG, FR_OPTIONAL},
      {"width", &p->width, FR_BOUND_POS, FR_OPTIONAL},
      {"fz_nominal", &p->fz_nom, FR_BOUND_POS, FR_OPTIONAL},
      {"q_ra1", &p->q_ra1, FR_BOUND_POS, FR_OPTIONAL},
      {"q_ra2", &p->q_ra2, FR_BOUND_NONNEG, FR_OPTIONAL},
      {"slip_stiffness", &p->c_kappa, FR_BOUND_POS, FR_OPTIONAL},
      {"cornering_stiffness", &p->c_alpha, FR_BOUND_POS, FR_OPTIONAL},
      {"relaxation_long", &p->sigma_x, FR_BOUND_POS, FR_OPTIONAL},
      {"relaxation_lat", &p->sigma_y, FR_BOUND_POS, FR_OPTIONAL},
      {"carcass_damping_long", &p->c_x, FR_BOUND_NONNEG, FR_OPTIONAL},
      {"carcass_damping_lat", &p->c_y, FR_BOUND_NONNEG, FR_OPTIONAL},
      {"friction", &p->mu, FR_BOUND_POS, FR_OPTIONAL},
      {"rolling_resistance", &p->f_rr, FR_BOUND_NONNEG, FR_OPTIONAL},
  };
  if ((st = fr_cfg_choice(m, "model", FR_OPTIONAL, models, &model, err))) return st;
  p->ops = fr_tire_models[model];
  for (size_t i = 0; i < sizeof keys / sizeof keys[0] && st == FR_OK; i++)
    st = fr_cfg_real(m, keys[i].key, keys[i].need, keys[i].b, keys[i].v, err);
  long nslice = 1; /* read where given (absent, one slice: the summary's inputs as before) */
  if (st == FR_OK && fr_cfg_has(m, "slices"))
    st = fr_cfg_int(m, "slices", FR_OPTIONAL, 1, FR_TIRE_SLICES_MAX, &nslice, err);
  p->nslice = (int)nslice;
  if (st == FR_OK) st = fr_tire_contact_read(m, p, err);
  return st;
}
