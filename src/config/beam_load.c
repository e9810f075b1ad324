/* Reading a 1-D beam scenario (the paper's theoretical model): the beam and its stepped
 * regions, suspensions, output points, reference frequencies, the forced case and the
 * stiffened-region study. Physical consistency is checked here at each key's mark and
 * again, defensively, by fb_beam_validate. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flexride/beam_load.h"
#include "flexride/metrics.h"

/* One stepped region: inside [0, L], ordered ends, EI and m stay positive. */
static frStatus fr_beam_region(frCfg it, const fbBeamModel *m, fbBeamRegion *r, frError *err) {
  frStatus st;
  if ((st = fr_cfg_real(it, "x_a", FR_REQUIRED, FR_BOUND_ANY, &r->x_a, err)) ||
      (st = fr_cfg_real(it, "x_b", FR_REQUIRED, FR_BOUND_ANY, &r->x_b, err)) ||
      (st = fr_cfg_real(it, "d_EI", FR_OPTIONAL, FR_BOUND_ANY, &r->d_EI, err)) ||
      (st = fr_cfg_real(it, "d_m", FR_OPTIONAL, FR_BOUND_ANY, &r->d_m, err)))
    return st;
  if (r->x_a < 0.0 || r->x_a > m->L)
    return fr_cfg_error(it, "x_a", err, "expected a position in [0, L = %g] m, found %g", m->L,
                        r->x_a);
  if (r->x_b > m->L || r->x_b <= r->x_a)
    return fr_cfg_error(it, "x_b", err, "expected a position in (x_a = %g, L = %g] m, found %g",
                        r->x_a, m->L, r->x_b);
  if (!(m->EI + r->d_EI > 0.0))
    return fr_cfg_error(it, "d_EI", err, "expected > -EI = %g N m^2 (EI stays positive), found %g",
                        -m->EI, r->d_EI);
  if (!(m->m + r->d_m > 0.0))
    return fr_cfg_error(it, "d_m", err, "expected > -m = %g kg/m (m stays positive), found %g",
                        -m->m, r->d_m);
  return FR_OK;
}

/* The optional list key of c, of at most max entries (what: their name in the message). */
static frStatus fr_beam_list(frCfg c, const char *key, size_t max, const char *what, frCfg *seq,
                             size_t *n, frError *err) {
  *n = 0;
  frStatus st = fr_cfg_seq(c, key, FR_OPTIONAL, seq, n, err);
  if (st) return st;
  if (*n > max)
    return fr_cfg_error(c, key, err, "expected at most %zu %s, found %zu", max, what, *n);
  return FR_OK;
}

static frStatus fr_beam_regions(frCfg beam, fbBeamModel *m, frError *err) {
  frCfg seq;
  size_t n;
  frStatus st = fr_beam_list(beam, "regions", FB_BEAM_MAX_REGIONS, "regions", &seq, &n, err);
  if (st) return st;
  m->nregion = n;
  for (size_t i = 0; i < n; i++) {
    frCfg it = fr_cfg_item(seq, i);
    if ((st = fr_beam_region(it, m, &m->region[i], err))) return st;
    for (size_t j = 0; j < i; j++) {
      const fbBeamRegion *a = &m->region[i], *b = &m->region[j];
      if (a->x_a < b->x_b && b->x_a < a->x_b)
        return fr_cfg_error(it, "x_a", err,
                            "expected no overlap with region %zu [%g, %g] m, found [%g, %g]", j,
                            b->x_a, b->x_b, a->x_a, a->x_b);
    }
  }
  return FR_OK;
}

static frStatus fr_beam_section_read(frCfg root, fbBeamModel *m, frError *err) {
  frCfg beam;
  long ne = FB_BEAM_DEFAULT_ELEMENTS;
  m->zeta[0] = 0.01, m->zeta[1] = 0.1, m->zeta[2] = 1.0;
  frStatus st;
  if ((st = fr_cfg_expect_kind(root, "beam", "beam file", err)) ||
      (st = fr_cfg_map(root, "beam", FR_REQUIRED, &beam, err)) ||
      (st = fr_cfg_real(beam, "length", FR_REQUIRED, FR_BOUND_POS, &m->L, err)) ||
      (st = fr_cfg_real(beam, "EI", FR_REQUIRED, FR_BOUND_POS, &m->EI, err)) ||
      (st = fr_cfg_real(beam, "mass_per_length", FR_REQUIRED, FR_BOUND_POS, &m->m, err)) ||
      (st = fr_cfg_int(beam, "fe_elements", FR_OPTIONAL, 4, 2000, &ne, err)) ||
      (st = fr_cfg_reals(beam, "modal_damping", FR_OPTIONAL, 3, FR_BOUND_RANGE(0.0, 10.0), m->zeta,
                         err)))
    return st;
  m->fe_elements = (size_t)ne;
  return fr_beam_regions(beam, m, err);
}

static frStatus fr_beam_supports(frCfg root, frBeamScenario *sc, frError *err) {
  fbBeamModel *m = &sc->model;
  frCfg seq;
  size_t n = 0;
  frStatus st = fr_cfg_seq(root, "suspensions", FR_REQUIRED, &seq, &n, err);
  if (st) return st;
  if (n < 1 || n > FB_BEAM_MAX_SUPPORTS)
    return fr_cfg_error(root, "suspensions", err, "expected 1 to %d suspensions, found %zu",
                        FB_BEAM_MAX_SUPPORTS, n);
  m->nsupport = n;
  for (size_t i = 0; i < n; i++) {
    frCfg it = fr_cfg_item(seq, i);
    fbBeamSupport *p = &m->support[i];
    if (i == 0 || i + 1 == n)
      snprintf(sc->support_name[i], sizeof sc->support_name[i], "%s", i == 0 ? "front" : "rear");
    else
      snprintf(sc->support_name[i], sizeof sc->support_name[i], "middle%zu", i);
    if ((st = fr_cfg_string(it, "name", FR_OPTIONAL, sc->support_name[i],
                            sizeof sc->support_name[i], err)) ||
        (st = fr_cfg_real(it, "x", FR_REQUIRED, FR_BOUND_RANGE(0.0, m->L), &p->x, err)) ||
        (st = fr_cfg_real(it, "k_s", FR_REQUIRED, FR_BOUND_POS, &p->k_s, err)) ||
        (st = fr_cfg_real(it, "c_s", FR_OPTIONAL, FR_BOUND_NONNEG, &p->c_s, err)) ||
        (st = fr_cfg_real(it, "m_u", FR_REQUIRED, FR_BOUND_POS, &p->m_u, err)) ||
        (st = fr_cfg_real(it, "k_t", FR_REQUIRED, FR_BOUND_POS, &p->k_t, err)) ||
        (st = fr_cfg_real(it, "c_t", FR_OPTIONAL, FR_BOUND_NONNEG, &p->c_t, err)))
      return st;
  }
  return FR_OK;
}

static frStatus fr_beam_points(frCfg root, frBeamScenario *sc, frError *err) {
  fbBeamModel *m = &sc->model;
  frCfg seq;
  size_t n;
  frStatus st = fr_beam_list(root, "outputs", FB_BEAM_MAX_POINTS, "points", &seq, &n, err);
  if (st) return st;
  if (n == 0) { /* the paper's seats */
    m->npoint = 2;
    m->point_x[0] = fmin(2.2, m->L), m->point_x[1] = fmin(2.85, m->L);
    snprintf(sc->point_name[0], sizeof sc->point_name[0], "driver");
    snprintf(sc->point_name[1], sizeof sc->point_name[1], "rear_passenger");
    return FR_OK;
  }
  m->npoint = n;
  for (size_t i = 0; i < n; i++) {
    frCfg it = fr_cfg_item(seq, i);
    snprintf(sc->point_name[i], sizeof sc->point_name[i], "point%zu", i);
    if ((st = fr_cfg_string(it, "name", FR_OPTIONAL, sc->point_name[i], sizeof sc->point_name[i],
                            err)) ||
        (st = fr_cfg_real(it, "x", FR_REQUIRED, FR_BOUND_RANGE(0.0, m->L), &m->point_x[i], err)))
      return st;
  }
  return FR_OK;
}

/* A list of mode counts (integers 2 .. FB_BEAM_MAX_MODES). */
static frStatus fr_beam_conv(frCfg f, frBeamScenario *sc, frError *err) {
  double v[FR_BEAM_MAX_CONV];
  size_t n = 0;
  if (!fr_cfg_has(f, "convergence")) return FR_OK;
  frStatus st = fr_cfg_real_list(f, "convergence", FR_OPTIONAL, FR_BEAM_MAX_CONV,
                                 FR_BOUND_RANGE(2, FB_BEAM_MAX_MODES), v, &n, err);
  if (st) return st;
  for (size_t i = 0; i < n; i++) {
    if (v[i] != floor(v[i]))
      return fr_cfg_error(f, "convergence", err, "expected whole mode counts, found %g", v[i]);
    sc->conv[i] = (size_t)v[i];
  }
  sc->nconv = n;
  return FR_OK;
}

static frStatus fr_beam_forced_read(frCfg root, frBeamScenario *sc, frError *err) {
  frCfg f, imp;
  double kmh = 40.0;
  long nm = 12;
  char wname[32] = "Wk";
  frWeighting w = FR_W_K;
  frStatus st;
  if ((st = fr_cfg_map(root, "forced", FR_OPTIONAL, &f, err))) return st;
  if (fr_cfg_is_null(f)) return FR_OK;
  if ((st = fr_cfg_real(f, "speed_kmh", FR_OPTIONAL, FR_BOUND_POS, &kmh, err)) ||
      (st = fr_cfg_map(f, "impulse", FR_OPTIONAL, &imp, err)))
    return st;
  if (!fr_cfg_is_null(imp) &&
      ((st = fr_cfg_real(imp, "width", FR_OPTIONAL, FR_BOUND_POS, &sc->road.width, err)) ||
       (st = fr_cfg_real(imp, "height", FR_OPTIONAL, FR_BOUND_ANY, &sc->road.height, err)) ||
       (st = fr_cfg_real(imp, "start", FR_OPTIONAL, FR_BOUND_NONNEG, &sc->road.t0, err))))
    return st;
  if ((st = fr_cfg_real(f, "duration", FR_OPTIONAL, (frBound){0.0, 3600.0, 1, 0}, &sc->run.t_end,
                        err)) ||
      (st = fr_cfg_real(f, "sample_rate", FR_OPTIONAL, FR_BOUND_RANGE(10.0, 1e6), &sc->run.fs,
                        err)) ||
      (st = fr_cfg_int(f, "modes", FR_OPTIONAL, 2, FB_BEAM_MAX_MODES, &nm, err)) ||
      (st = fr_cfg_real(f, "rmsi_window", FR_OPTIONAL, FR_BOUND_POS, &sc->rmsi_window_s, err)) ||
      (st = fr_cfg_string(f, "weighting", FR_OPTIONAL, wname, sizeof wname, err)) ||
      (st = fr_cfg_real(f, "rtol", FR_OPTIONAL, FR_BOUND_RANGE(1e-14, 1e-2), &sc->run.rtol, err)) ||
      (st = fr_cfg_real(f, "atol", FR_OPTIONAL, FR_BOUND_RANGE(1e-20, 1e-3), &sc->run.atol, err)) ||
      (st = fr_cfg_bool(f, "newmark", FR_OPTIONAL, &sc->newmark, err)) ||
      (st = fr_beam_conv(f, sc, err)))
    return st;
  if (sc->run.t_end * sc->run.fs > 1e8)
    return fr_cfg_error(f, fr_cfg_has(f, "duration") ? "duration" : "sample_rate", err,
                        "expected at most 1e8 samples (duration x sample_rate), found %g",
                        sc->run.t_end * sc->run.fs);
  if (!(sc->rmsi_window_s < sc->run.t_end))
    return fr_cfg_error(f, "rmsi_window", err,
                        "expected a window shorter than the record %g s, "
                        "found %g",
                        sc->run.t_end, sc->rmsi_window_s);
  if (fr_weighting_parse(wname, &w) != FR_OK)
    return fr_cfg_error(f, "weighting", err,
                        "expected Wk, Wd, Wc, We, Wj, Wf, Wb or none, found '%s'", wname);
  sc->weighting = (int)w;
  if (sc->run.fs < fr_weighting_rate_min(w))
    return fr_cfg_error(f, "sample_rate", err,
                        "expected a rate of at least %g Hz (the %s weighting's band ends at %g "
                        "Hz, carried up to %g of the rate), found %g Hz",
                        fr_weighting_rate_min(w), fr_weighting_name(w), fr_weighting_band_hi(w),
                        FR_W_BAND_FS, sc->run.fs);
  sc->road.speed = kmh / 3.6;
  sc->nmode_forced = (size_t)nm;
  return FR_OK;
}

static frStatus fr_beam_study_read(frCfg root, frBeamScenario *sc, frError *err) {
  fbBeamStudy *s = &sc->study;
  frCfg c;
  long nm = (long)sc->nmode_forced;
  frStatus st;
  if ((st = fr_cfg_map(root, "study", FR_OPTIONAL, &c, err))) return st;
  sc->has_study = !fr_cfg_is_null(c);
  if (!sc->has_study) return FR_OK;
  /* Lists read only when given, so the defaults stand otherwise. */
  if ((fr_cfg_has(c, "positions") &&
       (st = fr_cfg_real_list(c, "positions", FR_OPTIONAL, 32, FR_BOUND_RANGE(0.0, 1.0), s->pos,
                              &s->npos, err))) ||
      (fr_cfg_has(c, "scales") &&
       (st = fr_cfg_real_list(c, "scales", FR_OPTIONAL, 16, FR_BOUND_NONNEG, s->scale, &s->nscale,
                              err))) ||
      (st = fr_cfg_real(c, "length", FR_OPTIONAL, FR_BOUND_RANGE(1e-6, sc->model.L), &s->length,
                        err)) ||
      (st = fr_cfg_real(c, "d_EI", FR_OPTIONAL, FR_BOUND_RANGE(-sc->model.EI * (1 - 1e-9), 1e300),
                        &s->d_EI, err)) ||
      (st = fr_cfg_real(c, "d_m", FR_OPTIONAL, FR_BOUND_RANGE(-sc->model.m * (1 - 1e-9), 1e300),
                        &s->d_m, err)) ||
      (st = fr_cfg_int(c, "modes", FR_OPTIONAL, 2, FB_BEAM_MAX_MODES, &nm, err)))
    return st;
  s->nmode = (size_t)nm;
  return FR_OK;
}

/* Defaults: the paper's forced case and a study of a region 0.1 L long doubling EI. */
static void fr_beam_defaults(frBeamScenario *sc) {
  memset(sc, 0, sizeof *sc);
  sc->nmode_table = 8;
  sc->road = (fbBeamRoad){40.0 / 3.6, 0.01, 0.01, 0.1};
  sc->run = (fbBeamRun){2.0, 2000.0, 1e-8, 1e-12, 0.0};
  sc->nmode_forced = 12;
  sc->rmsi_window_s = 0.04;
  sc->weighting = FR_W_K;
  const size_t conv[] = {4, 6, 8, 10, 12, 16, 20, 24};
  sc->nconv = sizeof conv / sizeof conv[0];
  memcpy(sc->conv, conv, sizeof conv);
  sc->newmark = 1;
  fbBeamStudy *s = &sc->study;
  s->npos = 9;
  for (size_t i = 0; i < 9; i++)
    s->pos[i] = 0.1 * (double)(i + 1);
  s->nscale = 5;
  const double sc5[5] = {0.0, 0.5, 1.0, 2.0, 4.0};
  memcpy(s->scale, sc5, sizeof sc5);
  s->window_s = 0.04;
}

frStatus fr_beam_read(frDoc *doc, frBeamScenario *sc, frError *err) {
  fr_beam_defaults(sc);
  frCfg root = fr_doc_root(doc);
  long nt = 8;
  frStatus st;
  if ((st = fr_beam_section_read(root, &sc->model, err))) return st;
  sc->study.length = 0.1 * sc->model.L;
  sc->study.d_EI = sc->model.EI;
  if ((st = fr_beam_supports(root, sc, err)) || (st = fr_beam_points(root, sc, err)) ||
      (st = fr_cfg_int(root, "modes", FR_OPTIONAL, 1, FB_BEAM_MAX_MODES, &nt, err)) ||
      (st = fr_cfg_real_list(root, "reference_hz", FR_OPTIONAL, FB_BEAM_MAX_MODES, FR_BOUND_POS,
                             sc->ref_hz, &sc->nref, err)) ||
      (st = fr_beam_forced_read(root, sc, err)))
    return st;
  sc->nmode_table = (size_t)nt;
  sc->study.nmode = sc->nmode_forced;
  sc->study.window_s = sc->rmsi_window_s;
  if ((st = fr_beam_study_read(root, sc, err)) || (st = fr_doc_check_unknown(doc, err))) return st;
  /* The same checks, defensively, in flexbody. */
  fbError fe;
  if (fb_beam_validate(&sc->model, &fe) != FB_OK) return fr_error_from_fb(err, &fe);
  return FR_OK;
}

size_t fr_beam_event_warnings(const frBeamScenario *sc, char (*msg)[256], size_t cap) {
  const fbBeamModel *m = &sc->model;
  if (!m->nsupport) return 0;
  double x_front = m->support[0].x;
  for (size_t k = 1; k < m->nsupport; k++)
    x_front = fmin(x_front, m->support[k].x);
  size_t n = 0;
  for (size_t s = 0; s < m->nsupport && n < cap; s++) {
    /* as fb_beam_road: a support at x meets the impulse at t0 + (x - x_front) / v */
    double ts = sc->road.t0 + (m->support[s].x - x_front) / sc->road.speed;
    if (ts < sc->run.t_end) continue;
    snprintf(msg[n++], 256,
             "forced.impulse.start: the %s suspension meets the impulse at t = %g s, not before "
             "the record ends (forced.duration %g s)",
             sc->support_name[s], ts, sc->run.t_end);
  }
  return n;
}
