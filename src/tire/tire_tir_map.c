/* A .tir file's Magic Formula keys as the rigid-wheel tire's parameters (MF 6.1/6.2, MF 5.2),
 * all at the nominal load Fz = FNOMIN (dfz = 0), zero camber and the nominal pressure:
 *   r0 = [DIMENSION] UNLOADED_RADIUS, width = WIDTH; cz, kz = [VERTICAL] VERTICAL_STIFFNESS,
 *   VERTICAL_DAMPING; fz_nom = FNOMIN; q_ra1, q_ra2 = Q_RA1, Q_RA2 ([VERTICAL] or
 *   [CONTACT_PATCH]);
 *   slip stiffness c_kappa = FNOMIN PKX1 LKX (MF 6.1 Eq. 4.E15: Kxk = Fz (pKx1 + pKx2 dfz)
 *   exp(pKx3 dfz) lKxk);
 *   cornering stiffness c_alpha = |PKY1 FNOMIN sin(PKY4 atan(1 / PKY2))| LKY (Eq. 4.E25 at
 *   gamma = 0; PKY4 = 2 where absent, the MF 5.2 form);
 *   relaxation lengths sigma_x = PTX1 UNLOADED_RADIUS LSGKP, sigma_y = |PTY1 sin(2 atan(1 /
 *   PTY2))| UNLOADED_RADIUS LSGAL (MF 5.2 transient keys), else from the carcass:
 *   sigma_x = c_kappa / LONGITUDINAL_STIFFNESS, sigma_y = c_alpha / LATERAL_STIFFNESS (MF 6.1);
 *   friction mu = |PDX1| LMUX; rolling resistance f_rr = QSY1.
 * The ring (MF-Swift) parameters kept: [INERTIA] BELT_MASS, BELT_IXX, BELT_IYY; [STRUCTURAL]
 * the stiffnesses, the mode frequencies and the damping ratios. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "tire_internal.h"
#include "tire_tir.h"

static const struct {
  const char *section, *key;
} fr_tire_ring_keys[FR_TIR_RING_N] = {{"INERTIA", "BELT_MASS"},
                                      {"INERTIA", "BELT_IXX"},
                                      {"INERTIA", "BELT_IYY"},
                                      {"STRUCTURAL", "LONGITUDINAL_STIFFNESS"},
                                      {"STRUCTURAL", "LATERAL_STIFFNESS"},
                                      {"STRUCTURAL", "YAW_STIFFNESS"},
                                      {"STRUCTURAL", "FREQ_LONG"},
                                      {"STRUCTURAL", "FREQ_LAT"},
                                      {"STRUCTURAL", "FREQ_YAW"},
                                      {"STRUCTURAL", "FREQ_WINDUP"},
                                      {"STRUCTURAL", "DAMP_LONG"},
                                      {"STRUCTURAL", "DAMP_LAT"},
                                      {"STRUCTURAL", "DAMP_YAW"},
                                      {"STRUCTURAL", "DAMP_WINDUP"},
                                      {"STRUCTURAL", "DAMP_RESIDUAL"},
                                      {"STRUCTURAL", "DAMP_VLOW"}};

const char *fr_tire_ring_key(int i) { return fr_tire_ring_keys[i].key; }

frStatus fr_tire_ring_check(const frTireRing *r, const unsigned char *need, frError *err) {
  for (int i = 0; i < FR_TIR_RING_N; i++) {
    if ((need && !need[i]) || r->has[i]) continue;
    int inertia = !strcmp(fr_tire_ring_keys[i].section, "INERTIA");
    size_t at = inertia ? r->inertia_line : r->structural_line;
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: [%s].%s: expected the rigid ring's "
                        "parameter%s, found none",
                        r->path[0] ? r->path : "tire", at ? at : r->lines,
                        fr_tire_ring_keys[i].section, fr_tire_ring_keys[i].key,
                        at ? "" : " (and its section)");
  }
  return FR_OK;
}

static void fr_tir_ring(const frTirFile *t, frTireRing *r) {
  memset(r, 0, sizeof *r);
  snprintf(r->path, sizeof r->path, "%s", t->path);
  r->inertia_line = t->section_line[fr_tir_section_index("INERTIA")];
  r->structural_line = t->section_line[fr_tir_section_index("STRUCTURAL")];
  r->lines = t->lines;
  for (int i = 0; i < FR_TIR_RING_N; i++) {
    const frTirEntry *e = fr_tir_get(t, fr_tire_ring_keys[i].section, fr_tire_ring_keys[i].key);
    if (e && isfinite(e->value)) r->v[i] = e->value, r->has[i] = 1, r->line[i] = e->line;
  }
}

/* Key of section (or of also, when given and key is not in section). */
static const frTirEntry *fr_tir_find(const frTirFile *t, const char *section, const char *also,
                                     const char *key) {
  const frTirEntry *e = fr_tir_get(t, section, key);
  return !e && also ? fr_tir_get(t, also, key) : e;
}

static double fr_tir_or(const frTirFile *t, const char *section, const char *key, double dflt) {
  const frTirEntry *e = fr_tir_get(t, section, key);
  return e && isfinite(e->value) ? e->value : dflt;
}

/* A value from the file for dst: finite and > 0 (>= 0 where zero_ok), else refused at from's
 * line. */
static frStatus fr_tir_set(const frTirFile *t, const frTirEntry *from, const char *what, double v,
                           int zero_ok, double *dst, frError *err) {
  if (isnan(from->value))
    return fr_error_set(err, FR_ERR_INPUT, "%s:%zu:1: [%s].%s: expected a number, found a string",
                        t->path, from->line, from->section, from->key);
  if (isfinite(v) && (v > 0.0 || (zero_ok && v == 0.0))) return *dst = v, FR_OK;
  return fr_error_set(err, FR_ERR_INPUT, "%s:%zu:1: [%s].%s: expected %s %s 0, found %g", t->path,
                      from->line, from->section, from->key, what, zero_ok ? ">=" : ">", v);
}

/* The keys taken as they are; UNLOADED_RADIUS and VERTICAL_STIFFNESS required. */
static frStatus fr_tir_direct(const frTirFile *t, frTireParams *p, frError *err) {
  static const struct {
    const char *section, *also, *key;
    size_t offset;
    int required, zero_ok;
  } direct[] = {
      {"DIMENSION", NULL, "UNLOADED_RADIUS", offsetof(frTireParams, r0), 1, 0},
      {"VERTICAL", NULL, "VERTICAL_STIFFNESS", offsetof(frTireParams, cz), 1, 0},
      {"VERTICAL", NULL, "VERTICAL_DAMPING", offsetof(frTireParams, kz), 0, 1},
      {"DIMENSION", NULL, "WIDTH", offsetof(frTireParams, width), 0, 0},
      {"VERTICAL", NULL, "FNOMIN", offsetof(frTireParams, fz_nom), 0, 0},
      {"VERTICAL", "CONTACT_PATCH", "Q_RA1", offsetof(frTireParams, q_ra1), 0, 0},
      {"VERTICAL", "CONTACT_PATCH", "Q_RA2", offsetof(frTireParams, q_ra2), 0, 1},
  };
  for (size_t i = 0; i < sizeof direct / sizeof direct[0]; i++) {
    const frTirEntry *e = fr_tir_find(t, direct[i].section, direct[i].also, direct[i].key);
    double *dst = (double *)((char *)p + direct[i].offset);
    if (!e && direct[i].required) {
      size_t at = t->section_line[fr_tir_section_index(direct[i].section)];
      return fr_error_set(err, FR_ERR_INPUT, "%s:%zu:1: [%s].%s: expected the key%s, found none",
                          t->path, at ? at : t->lines, direct[i].section, direct[i].key,
                          at ? "" : " (and its section)");
    }
    if (!e) continue;
    frStatus st = fr_tir_set(t, e, "a number", e->value, direct[i].zero_ok, dst, err);
    if (st != FR_OK) return st;
  }
  return FR_OK;
}

/* The slip stiffnesses, relaxation lengths, friction and rolling resistance (see above). */
static frStatus fr_tir_derived(const frTirFile *t, frTireParams *p, frError *err) {
  static const char lon[] = "LONGITUDINAL_COEFFICIENTS", lat[] = "LATERAL_COEFFICIENTS",
                    sc[] = "SCALING_COEFFICIENTS";
  const frTirEntry *e;
  frStatus st = FR_OK;
  double fz0 = p->fz_nom, r0 = p->r0;
  if ((e = fr_tir_get(t, lon, "PKX1")))
    st = fr_tir_set(t, e, "c_kappa = FNOMIN PKX1 LKX",
                    fabs(fz0 * e->value) * fr_tir_or(t, sc, "LKX", 1.0), 0, &p->c_kappa, err);
  if (st == FR_OK && (e = fr_tir_get(t, lat, "PKY1"))) {
    double pky2 = fr_tir_or(t, lat, "PKY2", 1.0), pky4 = fr_tir_or(t, lat, "PKY4", 2.0);
    double k = fabs(e->value * fz0 * sin(pky4 * atan2(1.0, pky2))) * fr_tir_or(t, sc, "LKY", 1.0);
    st = fr_tir_set(t, e, "c_alpha = |PKY1 FNOMIN sin(PKY4 atan(1/PKY2))| LKY", k, 0, &p->c_alpha,
                    err);
  }
  const frTirEntry *cx = fr_tir_get(t, "STRUCTURAL", "LONGITUDINAL_STIFFNESS"),
                   *cy = fr_tir_get(t, "STRUCTURAL", "LATERAL_STIFFNESS");
  if (st == FR_OK && (e = fr_tir_get(t, lon, "PTX1")))
    st = fr_tir_set(t, e, "sigma_x = PTX1 UNLOADED_RADIUS LSGKP",
                    fabs(e->value) * r0 * fr_tir_or(t, sc, "LSGKP", 1.0), 0, &p->sigma_x, err);
  else if (st == FR_OK && cx && isfinite(cx->value))
    st = fr_tir_set(t, cx, "sigma_x = c_kappa / LONGITUDINAL_STIFFNESS", p->c_kappa / cx->value, 0,
                    &p->sigma_x, err);
  if (st == FR_OK && (e = fr_tir_get(t, lat, "PTY1"))) {
    double s = fabs(e->value * sin(2.0 * atan2(1.0, fr_tir_or(t, lat, "PTY2", 1.0)))) * r0;
    st = fr_tir_set(t, e, "sigma_y = |PTY1 sin(2 atan(1/PTY2))| UNLOADED_RADIUS LSGAL",
                    s * fr_tir_or(t, sc, "LSGAL", 1.0), 0, &p->sigma_y, err);
  } else if (st == FR_OK && cy && isfinite(cy->value)) {
    st = fr_tir_set(t, cy, "sigma_y = c_alpha / LATERAL_STIFFNESS", p->c_alpha / cy->value, 0,
                    &p->sigma_y, err);
  }
  if (st == FR_OK && (e = fr_tir_get(t, lon, "PDX1")))
    st = fr_tir_set(t, e, "mu = |PDX1| LMUX", fabs(e->value) * fr_tir_or(t, sc, "LMUX", 1.0), 0,
                    &p->mu, err);
  if (st == FR_OK && (e = fr_tir_get(t, "ROLLING_COEFFICIENTS", "QSY1")))
    st = fr_tir_set(t, e, "f_rr = QSY1", e->value, 1, &p->f_rr, err);
  return st;
}

frStatus fr_tire_file_read(frCfg m, frTireParams *p, int *from_file, frError *err) {
  char path[1024];
  *from_file = 0;
  if (!fr_cfg_has(m, "file")) return FR_OK;
  frStatus st = fr_cfg_file(m, "file", FR_REQUIRED, path, sizeof path, err);
  if (st != FR_OK) return st;
  frTirFile t;
  frError e2;
  fr_error_clear(&e2);
  st = fr_tir_load(path, &t, &e2);
  if (st == FR_OK) st = fr_tir_direct(&t, p, &e2);
  if (st == FR_OK) st = fr_tir_derived(&t, p, &e2);
  if (st == FR_OK) fr_tir_ring(&t, &p->ring);
  fr_tir_free(&t);
  if (st == FR_ERR_NOMEM) return *err = e2, st;
  if (st != FR_OK) return fr_cfg_error(m, "file", err, "%s", e2.msg);
  *from_file = 1;
  return FR_OK;
}
