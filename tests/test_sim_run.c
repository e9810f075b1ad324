/* Tests of src/sim/sim_run.c (the scripted run, end to end through the library): a symmetric bar
 * gives equal left and right responses; halving the default step changes every rmsi_peak by
 * less than 1 %; at 1 km/h the vertical tire force over the bar is a smooth pulse longer
 * than the bar by about the contact length (plotted to tire_pulse_1kph.png); the same input
 * gives the same output bit for bit; the bump-bar values match their golden values, each of
 * which is also checked by an independent calculation; the stage timers add up to the whole
 * step. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <jansson.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "flexride/output.h"
#include "flexride/run.h"
#include "vehicle_internal.h"
#include "vehicle_test.h"

#define SCN(name) FR_SOURCE_DIR "/scenarios/" name
#define OUT(name) FR_BINARY_DIR "/tests/sim_run_" name

static void fr_run(const char *scn, const char *const *ov, const char *out) {
  frError err;
  fr_error_clear(&err);
  frStatus st = fr_run_scenario(scn, ov, out, NULL, NULL, &err);
  if (st != FR_OK) printf("  %s\n", err.msg);
  assert_int_equal(st, FR_OK);
}

static void fr_load(const char *out, frTable *t) {
  char p[1024];
  snprintf(p, sizeof p, "%s/channels.csv", out);
  frError err;
  assert_int_equal(fr_csv_load(p, t, &err), FR_OK);
}

static double fr_col_max_diff(const frTable *t, const char *a, const char *b, double *scale) {
  int ca = fr_table_column(t, a), cb = fr_table_column(t, b);
  assert_true(ca >= 0 && cb >= 0);
  double d = 0, s = 0;
  for (size_t i = 0; i < t->nrow; i++) {
    double x = t->data[i * t->ncol + (size_t)ca], y = t->data[i * t->ncol + (size_t)cb];
    d = fmax(d, fabs(x - y)), s = fmax(s, fabs(x));
  }
  *scale = s;
  return d;
}

static void test_symmetric_bar(void **state) {
  (void)state;
  const char *ov[] = {"duration=1.0", "output.plots=false", NULL};
  fr_run(SCN("bump_bar_40kph.yaml"), ov, OUT("sym"));
  frTable t;
  fr_load(OUT("sym"), &t);
  const char *ch[] = {"tire_fz",    "travel",     "spring_force", "damper_force",
                      "knuckle_az", "knuckle_ax", "wheel_az",     "strut_force"};
  double worst = 0, worst_acc = 0;
  for (int pair = 0; pair < 2; pair++)
    for (size_t k = 0; k < sizeof ch / sizeof ch[0]; k++) {
      char a[64], b[64];
      snprintf(a, sizeof a, "%s_%s", pair ? "RL" : "FL", ch[k]);
      snprintf(b, sizeof b, "%s_%s", pair ? "RR" : "FR", ch[k]);
      double s, d = fr_col_max_diff(&t, a, b, &s);
      /* accelerations are velocity differences: round-off shows first there */
      if (strstr(ch[k], "_a"))
        worst_acc = fmax(worst_acc, d / s);
      else
        worst = fmax(worst, d / s);
    }
  /* a lateral response would show at the body centreline: floor y stays zero */
  double s, d = fr_col_max_diff(&t, "floor_ay", "floor_ay", &s);
  (void)d;
  assert_true(s < 1e-9);
  printf("  largest left/right difference relative to the signal: forces and travel %.2e, "
         "accelerations %.2e\n",
         worst, worst_acc);
  /* at constant speed before the bar the drive torque carries the rolling resistance:
     f_rr (sum of Fz) r_l at the loaded radius r_l = r0 - Fz / Cz */
  frVehicleModel *m = NULL;
  frError err;
  assert_int_equal(fr_vehicle_model_load(FR_SOURCE_DIR "/vehicles/sedan.yaml", NULL, &m, &err),
                   FR_OK);
  double T = t.data[(size_t)fr_table_column(&t, "drive_torque")], Trr = 0;
  for (int c = 0; c < 4; c++) {
    char nm[32];
    snprintf(nm, sizeof nm, "%s_tire_fz", fr_corner_name(c));
    double fz = t.data[(size_t)fr_table_column(&t, nm)];
    const frTireParams *tp = &m->corner[c].tire;
    Trr += tp->f_rr * fz * (tp->r0 - fz / tp->cz);
  }
  printf("  drive torque at 40 km/h before the bar %.2f N m, rolling resistance %.2f N m\n", T,
         Trr);
  fr_assert_near(T, Trr, 0.02 * Trr);
  fr_vehicle_model_free(m);
  assert_true(worst <= 1e-9);
  assert_true(worst_acc <= 1e-9);
  fr_table_free(&t);
}

static json_t *fr_points(const char *out) {
  char p[1024];
  snprintf(p, sizeof p, "%s/summary.json", out);
  json_t *j = json_load_file(p, 0, NULL);
  assert_non_null(j);
  return j;
}

static void test_step_convergence(void **state) {
  (void)state;
  const char *ov1[] = {"output.plots=false", NULL};
  const char *ov2[] = {"output.plots=false", "solver.dt=0.000125", NULL};
  fr_run(SCN("bump_bar_40kph.yaml"), ov1, OUT("dt1"));
  fr_run(SCN("bump_bar_40kph.yaml"), ov2, OUT("dt2"));
  json_t *a = fr_points(OUT("dt1")), *b = fr_points(OUT("dt2"));
  json_t *pa = json_object_get(a, "points"), *pb = json_object_get(b, "points"), *v;
  const char *name;
  double worst = 0;
  int n = 0;
  json_object_foreach(pa, name, v) {
    const char *ax[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; k++) {
      double ra = json_real_value(json_object_get(json_object_get(v, ax[k]), "rmsi_peak"));
      double rb = json_real_value(
          json_object_get(json_object_get(json_object_get(pb, name), ax[k]), "rmsi_peak"));
      if (rb < 1e-6) continue; /* lateral: zero on the symmetric bar */
      worst = fmax(worst, fabs(ra / rb - 1));
      n++;
    }
  }
  printf("  %d rmsi_peak values, largest change on halving dt = 0.25 ms: %.3f %%\n", n,
         100 * worst);
  assert_true(n >= 8);
  assert_true(worst < 0.01);
  json_decref(a), json_decref(b);
}

/* The points' a_w and VDV of the ISO 8608 road (2 s) at step dt, in memory. */
static void fr_iso_metrics(const char *dt, frRunResults **res) {
  char set[64];
  snprintf(set, sizeof set, "solver.dt=%s", dt);
  const char *ov[] = {"duration=2", "output.plots=false", set, NULL};
  frError err;
  frCase *c = NULL;
  frRun *r = NULL;
  assert_int_equal(fr_case_load(SCN("iso8608_C_60kph.yaml"), ov, &c, &err), FR_OK);
  assert_int_equal(fr_run_make(c, NULL, &r, &err), FR_OK);
  assert_int_equal(fr_run_go(r, NULL, NULL, &err), FR_OK);
  assert_int_equal(fr_run_results(r, res, &err), FR_OK);
  assert_true((*res)->has_metrics);
  fr_run_free(r);
  fr_case_free(c);
}

/* The random road at the scenario's step of 0.5 ms (the lower arms' rocking taken implicitly,
 * src/sim/sim_suspension.c) against a step of 1/16 ms: every point's a_w and VDV within
 * 0.6 % vertically and laterally and 2.5 % fore-aft; at 0.25 ms the fore-aft difference is
 * about half (the step's first order). */
static void test_step_convergence_road(void **state) {
  (void)state;
  frRunResults *ref, *half, *quarter;
  fr_iso_metrics("0.0000625", &ref);
  fr_iso_metrics("0.0005", &half);
  fr_iso_metrics("0.00025", &quarter);
  assert_int_equal(ref->npoint, half->npoint);
  double worst[3] = {0}, worst_q = 0;
  for (size_t p = 0; p < ref->npoint; p++)
    for (int k = 0; k < 3; k++) {
      const frChannelMetrics *a = &ref->point[p].axis[k], *b = &half->point[p].axis[k],
                             *q = &quarter->point[p].axis[k];
      double e = fmax(fabs(b->a_w / a->a_w - 1), fabs(b->vdv / a->vdv - 1));
      worst[k] = fmax(worst[k], e);
      if (k == 0) worst_q = fmax(worst_q, fabs(q->a_w / a->a_w - 1));
    }
  printf("  a_w and VDV at 0.5 ms against 1/16 ms: x %.2f %%, y %.2f %%, z %.2f %%; x a_w at "
         "0.25 ms %.2f %%\n",
         100 * worst[0], 100 * worst[1], 100 * worst[2], 100 * worst_q);
  assert_true(worst[0] < 0.025 && worst[1] < 0.006 && worst[2] < 0.006);
  assert_true(worst_q > 0.3 * worst[0] && worst_q < 0.7 * worst[0]);
  fr_run_results_free(ref);
  fr_run_results_free(half);
  fr_run_results_free(quarter);
}

/* Span of x where y - y[0] exceeds 10 % of its peak, and the largest isolated jump: a
 * sample-to-sample change beyond both neighbouring changes (a kink is not a jump). */
static void fr_pulse(const double *x, const double *y, size_t n, size_t stride, double *len,
                     double *peak, double *jump) {
  double f0 = y[0], first = 1e9, last = -1e9;
  *peak = 0, *jump = 0;
  for (size_t i = 0; i < n; i++)
    *peak = fmax(*peak, y[i * stride] - f0);
  for (size_t i = 0; i < n; i++) {
    if (i > 1 && i + 1 < n) {
      double d0 = fabs(y[(i - 1) * stride] - y[(i - 2) * stride]);
      double d1 = fabs(y[i * stride] - y[(i - 1) * stride]);
      double d2 = fabs(y[(i + 1) * stride] - y[i * stride]);
      *jump = fmax(*jump, d1 - fmax(d0, d2));
    }
    if (y[i * stride] - f0 > 0.1 * *peak)
      first = fmin(first, x[i * stride]), last = fmax(last, x[i * stride]);
  }
  *len = last - first;
}

/* Regression: the bump-bar values of tests/golden/bump_bar_40kph.json (stated relative
 * tolerance), each also checked by an independent calculation (fr_golden_check). */
static void fr_golden_cmp(json_t *gold, json_t *got, const char *path, double tol, int *n) {
  if (json_is_object(gold)) {
    const char *k;
    json_t *v;
    json_object_foreach(gold, k, v) {
      char sub[256];
      snprintf(sub, sizeof sub, "%s.%s", path, k);
      json_t *g2 = json_object_get(got, k);
      if (!g2) printf("  golden: %s missing\n", sub);
      assert_non_null(g2);
      fr_golden_cmp(v, g2, sub, tol, n);
    }
  } else if (json_is_number(gold)) {
    double a = json_number_value(gold), b = json_number_value(got);
    if (fabs(b - a) > tol * fabs(a)) printf("  golden: %s = %.6g, expected %.6g\n", path, b, a);
    assert_true(fabs(b - a) <= tol * fabs(a));
    (*n)++;
  }
}

/* Running RMS over a centred window of w seconds (trapezoidal rule on the samples, the
 * window cut at the ends), its peak: paper Eq. 10 written out directly. */
static double fr_direct_rmsi_peak(const frTable *t, int col, double fs, double w) {
  long n = (long)t->nrow, half = lround(0.5 * w * fs);
  double peak = 0;
  for (long i = 0; i < n; i++) {
    long lo = i - half < 0 ? 0 : i - half, hi = i + half > n - 1 ? n - 1 : i + half;
    double s = 0;
    for (long k = lo; k < hi; k++) {
      double a = t->data[(size_t)k * t->ncol + (size_t)col],
             b = t->data[(size_t)(k + 1) * t->ncol + (size_t)col];
      s += 0.5 * (a * a + b * b);
    }
    double r = hi > lo ? sqrt(s / (double)(hi - lo)) : 0;
    peak = fmax(peak, r);
  }
  return peak;
}

/* The independent checks of the golden values: every rmsi_peak against the direct running
 * RMS of its channel in channels.csv (1 %), every knuckle peak against the channel's largest
 * magnitude (exact), the wheel-load sum against the weight and the front share against the
 * lever rule on the vehicle data's centre of mass (0.1 %). */
static void fr_golden_check(json_t *gold, const frTable *t, int *n) {
  const char *pn, *ax;
  json_t *pv, *av;
  double worst = 0;
  json_object_foreach(json_object_get(gold, "points"), pn, pv) {
    json_object_foreach(pv, ax, av) {
      char ch[64];
      snprintf(ch, sizeof ch, "%s_a%s", pn, ax);
      int c = fr_table_column(t, ch);
      assert_true(c >= 0);
      double g = json_number_value(json_object_get(av, "rmsi_peak"));
      double d = fr_direct_rmsi_peak(t, c, 2000.0, 0.04);
      if (fabs(d / g - 1) > 0.01) printf("  %s: direct RMSI peak %.6g, golden %.6g\n", ch, d, g);
      assert_true(fabs(d / g - 1) <= 0.01);
      worst = fmax(worst, fabs(d / g - 1));
      (*n)++;
    }
  }
  printf("  golden rmsi_peak against the direct running RMS: largest difference %.3f %%\n",
         100 * worst);
  json_object_foreach(json_object_get(gold, "knuckles"), pn, pv) {
    json_object_foreach(pv, ax, av) {
      char ch[64];
      snprintf(ch, sizeof ch, "%s_knuckle_a%s", pn, ax + strlen("peak_a"));
      int c = fr_table_column(t, ch);
      assert_true(c >= 0);
      double pk = 0;
      for (size_t i = 0; i < t->nrow; i++)
        pk = fmax(pk, fabs(t->data[i * t->ncol + (size_t)c]));
      fr_assert_near(pk, json_number_value(av), 0.005 * pk);
      (*n)++;
    }
  }
  frVehicleModel *m = NULL;
  frError err;
  assert_int_equal(fr_vehicle_model_load(FR_SOURCE_DIR "/vehicles/sedan.yaml", NULL, &m, &err),
                   FR_OK);
  double M = m->chassis.mass, Mx = M * m->chassis.cg[0];
  for (int i = 0; i < 4; i++) {
    const frCornerModel *c = &m->corner[i];
    const frBodyModel *b[4] = {&c->lca, &c->knuckle, &c->body[FR_ROLE_TPL0], &c->wheel};
    for (int k = 0; k < 4; k++)
      M += b[k]->mass, Mx += b[k]->mass * b[k]->cg[0];
  }
  double xf = m->corner[0].hp[FR_HP_WHEEL_CENTRE][0], xr = m->corner[2].hp[FR_HP_WHEEL_CENTRE][0];
  json_t *st = json_object_get(gold, "static");
  double sum = json_number_value(json_object_get(st, "wheel_load_sum_N"));
  double share = json_number_value(json_object_get(st, "front_share"));
  printf("  golden static: wheel loads %.2f N, weight %.2f N; front share %.5f, lever rule %.5f\n",
         sum, M * FR_GRAVITY, share, (Mx / M - xr) / (xf - xr));
  fr_assert_near(sum / (M * FR_GRAVITY), 1.0, 1e-3); /* the library's one gravity */
  fr_assert_near(share, (Mx / M - xr) / (xf - xr), 1e-3);
  *n += 2;
  fr_vehicle_model_free(m);
}

/* FR_GOLDEN_UPDATE=1: the golden file's values rewritten from the run (the same keys), for a
 * meant change whose commit says why the values moved. */
static void fr_golden_update(json_t *gold, json_t *got) {
  const char *pn, *ax;
  json_t *pv, *av;
  json_object_foreach(json_object_get(gold, "points"), pn, pv) {
    json_object_foreach(pv, ax, av) {
      json_t *g = json_object_get(json_object_get(json_object_get(got, "points"), pn), ax);
      json_object_set(av, "rmsi_peak", json_object_get(g, "rmsi_peak"));
    }
  }
  json_object_foreach(json_object_get(gold, "knuckles"), pn, pv) {
    json_object_foreach(pv, ax, av) {
      json_t *g = json_object_get(json_object_get(json_object_get(got, "knuckles"), pn), ax);
      json_object_set(pv, ax, g);
    }
  }
  json_t *st = json_object_get(gold, "static"), *gs = json_object_get(got, "static");
  json_object_set(st, "front_share", json_object_get(gs, "front_share"));
  json_object_set(st, "wheel_load_sum_N", json_object_get(gs, "wheel_load_sum_N"));
  assert_int_equal(json_dump_file(gold, FR_SOURCE_DIR "/tests/golden/bump_bar_40kph.json",
                                  JSON_INDENT(2) | JSON_SORT_KEYS | JSON_REAL_PRECISION(17)),
                   0);
}

static void test_golden(void **state) {
  (void)state;
  const char *ov[] = {"output.plots=false", NULL};
  fr_run(SCN("bump_bar_40kph.yaml"), ov, OUT("golden"));
  json_t *gold = json_load_file(FR_SOURCE_DIR "/tests/golden/bump_bar_40kph.json", 0, NULL);
  assert_non_null(gold);
  json_t *got = fr_points(OUT("golden"));
  if (getenv("FR_GOLDEN_UPDATE")) fr_golden_update(gold, got);
  double tol = json_real_value(json_object_get(gold, "tolerance_relative"));
  int n = 0, ni = 0;
  fr_golden_cmp(json_object_get(gold, "points"), json_object_get(got, "points"), "points", tol, &n);
  fr_golden_cmp(json_object_get(gold, "knuckles"), json_object_get(got, "knuckles"), "knuckles",
                tol, &n);
  fr_golden_cmp(json_object_get(gold, "static"), json_object_get(got, "static"), "static", tol, &n);
  frTable t;
  fr_load(OUT("golden"), &t);
  fr_golden_check(gold, &t, &ni);
  printf("  %d golden values within %.1e relative; %d of them checked independently\n", n, tol, ni);
  assert_int_equal(n, ni);
  fr_table_free(&t);
  json_decref(gold), json_decref(got);
}

/* Peak of a spectra.csv column and its frequency. */
static double fr_spectrum_peak(const char *out, const char *col, double *f) {
  char p[1024];
  snprintf(p, sizeof p, "%s/spectra.csv", out);
  frTable t;
  frError err;
  assert_int_equal(fr_csv_load(p, &t, &err), FR_OK);
  int c = fr_table_column(&t, col);
  assert_true(c >= 0);
  double pk = 0;
  for (size_t i = 1; i < t.nrow; i++)
    if (t.data[i * t.ncol + (size_t)c] > pk)
      pk = t.data[i * t.ncol + (size_t)c], *f = t.data[i * t.ncol];
  fr_table_free(&t);
  return pk;
}

/* The knuckle spectrum of the bar (a transient) is its Fourier amplitude |X| dt: the same for
 * a 3 s and a 6 s record (the amplitude 2 |X| / n halved from 1.034 to 0.517 m/s^2). */
static void test_spectrum_record_length(void **state) {
  (void)state;
  const char *ov3[] = {"output.plots=false", NULL},
             *ov6[] = {"duration=6", "output.plots=false", NULL};
  fr_run(SCN("bump_bar_40kph.yaml"), ov3, OUT("spec3"));
  fr_run(SCN("bump_bar_40kph.yaml"), ov6, OUT("spec6"));
  double f3 = 0, f6 = 0;
  double p3 = fr_spectrum_peak(OUT("spec3"), "FL_knuckle_az", &f3);
  double p6 = fr_spectrum_peak(OUT("spec6"), "FL_knuckle_az", &f6);
  printf("  FL knuckle spectrum peak %.6g at %.4g Hz (3 s), %.6g at %.4g Hz (6 s) [m/s^2/Hz]\n", p3,
         f3, p6, f6);
  assert_true(fabs(p6 / p3 - 1) < 0.01);
}

static void test_slow_bar_pulse(void **state) {
  (void)state;
  const char *ov[] = {"output.plots=false", NULL};
  fr_run(SCN("bar_1kph.yaml"), ov, OUT("slow"));
  frTable t;
  fr_load(OUT("slow"), &t);
  int cx = fr_table_column(&t, "x"), cf = fr_table_column(&t, "FL_tire_fz");
  double f0 = t.data[(size_t)cf], len, peak, jump;
  fr_pulse(t.data + cx, t.data + cf, t.nrow, t.ncol, &len, &peak, &jump);
  frVehicleModel *m = NULL;
  frError err;
  assert_int_equal(fr_vehicle_model_load(FR_SOURCE_DIR "/vehicles/sedan.yaml", NULL, &m, &err),
                   FR_OK);
  const frTireParams *tp = &m->corner[0].tire;
  double two_a = 2 * fr_tire_half_length(tp, f0 / tp->cz);
  printf("  vehicle at 1 km/h: static %.0f N, pulse +%.0f N over %.4f m (> 10 %% of peak), "
         "largest isolated jump %.2f N\n",
         f0, peak, len, jump);
  /* in the vehicle the wheel rises with the body: the pulse carries the suspension too */
  assert_true(len > 0.01 + two_a);
  assert_true(jump < 0.01 * peak);
  /* the same tire on a test rig: wheel centre at the static loaded height, rolled at 1 km/h */
  frRoadFeatureSpec f[2];
  assert_int_equal(fr_road_feature_parse("{type: flat}", NULL, &f[0], &err), FR_OK);
  assert_int_equal(
      fr_road_feature_parse("{type: bar, x: 1.3, height: 0.01, width: 0.01}", NULL, &f[1], &err),
      FR_OK);
  frRoad *road = NULL;
  assert_int_equal(fr_road_build(f, 2, 0.75, -1, 2, &road, &err), FR_OK);
  fr_road_specs_free(f, 2);
  /* the rig rolls over the same stretch of road as the recorded vehicle */
  size_t n = 12000;
  double *rig = malloc(2 * n * sizeof *rig), v = 1.0 / 3.6, h = 2.5e-4;
  frTireState ts = {0, 0};
  for (size_t i = 0; i < n; i++) {
    frTireIn in;
    memset(&in, 0, sizeof in);
    in.wc[0] = t.data[(size_t)cx] + v * h * (double)i, in.wc[2] = tp->r0 - f0 / tp->cz;
    in.vwc[0] = v, in.spin[1] = 1, in.omega[1] = v / in.wc[2];
    tp->ops->effective_road(tp, &road->track[0], in.wc[0], &in.height, &in.slope);
    frTireOut o;
    fr_tire_force(tp, &in, h, &ts, &o);
    rig[2 * i] = in.wc[0], rig[2 * i + 1] = o.fz;
  }
  double rlen, rpeak, rjump;
  fr_pulse(rig, rig + 1, n, 2, &rlen, &rpeak, &rjump);
  printf("  rig at 1 km/h: pulse +%.0f N over %.4f m, bar 0.010 m, contact length %.4f m "
         "(pulse - bar = %.2f contact lengths), largest isolated jump %.2f N\n",
         rpeak, rlen, two_a, (rlen - 0.01) / two_a, rjump);
  assert_true(rlen > 0.01 + 1.0 * two_a && rlen < 0.01 + 1.6 * two_a);
  assert_true(rjump < 0.01 * rpeak);
  const char *names[2] = {"x[m]", "rig_fz[N]"};
  assert_int_equal(fr_csv_write(OUT("slow") "/rig.csv", names, 2, rig, n, &err), FR_OK);
  /* plots: the vehicle's front-left tire force and the rig's against position */
  frPlot p;
  memset(&p, 0, sizeof p);
  p.png = OUT("slow") "/tire_pulse_1kph.png";
  p.title = "Vertical tire force over a 10 mm x 10 mm bar at x = 1.3 m, 1 km/h";
  p.xlabel = "wheel centre x [m]";
  p.ylabel = "vertical tire force [N]";
  p.nseries = 2, p.npanels = 2;
  p.series[0] = (frPlotSeries){
      .csv = OUT("slow") "/channels.csv", .xcol = cx, .ycol = cf, .label = "sedan, front left"};
  p.series[1] = (frPlotSeries){
      .csv = OUT("slow") "/rig.csv", .xcol = 0, .ycol = 1, .label = "same tire, axle height fixed"};
  p.panel[0] = 0, p.panel[1] = 1;
  p.panel_ylabel[0] = "sedan Fz [N]", p.panel_ylabel[1] = "rig Fz [N]";
  if (fr_plot_png(&p, &err) != FR_OK) printf("  plot skipped: %s\n", err.msg);
  free(rig);
  fr_road_free(road);
  fr_vehicle_model_free(m);
  fr_table_free(&t);
}

static void test_bit_for_bit(void **state) {
  (void)state;
  const char *ov[] = {"duration=0.3", "output.plots=false", NULL};
  fr_run(SCN("impulse_40kph.yaml"), ov, OUT("b1"));
  fr_run(SCN("impulse_40kph.yaml"), ov, OUT("b2"));
  frTable a, b;
  fr_load(OUT("b1"), &a);
  fr_load(OUT("b2"), &b);
  assert_int_equal(a.nrow, b.nrow);
  assert_memory_equal(a.data, b.data, a.nrow * a.ncol * sizeof *a.data);
  fr_table_free(&a), fr_table_free(&b);
}

/* A whole file into a new buffer (*n bytes). */
static char *fr_slurp(const char *path, size_t *n) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)len + 1);
  assert_non_null(b);
  assert_int_equal(fread(b, 1, (size_t)len, f), (size_t)len);
  fclose(f);
  b[len] = '\0';
  *n = (size_t)len;
  return b;
}

/* Copy file src to dst with the one occurrence of text `from` replaced by `to` (NULL: as is). */
static void fr_copy_edit(const char *src, const char *dst, const char *from, const char *to) {
  size_t n;
  char *b = fr_slurp(src, &n), *at = from ? strstr(b, from) : NULL;
  assert_true(!from || (at && !strstr(at + 1, from)));
  FILE *f = fopen(dst, "wb");
  assert_non_null(f);
  if (at) {
    fwrite(b, 1, (size_t)(at - b), f);
    fputs(to, f);
    fputs(at + strlen(from), f);
  } else {
    fwrite(b, 1, n, f);
  }
  fclose(f);
  free(b);
}

/* 1 if the two output folders hold the same bytes in file name. */
static int fr_same_file(const char *dir_a, const char *dir_b, const char *name) {
  char pa[1024], pb[1024];
  snprintf(pa, sizeof pa, "%s/%s", dir_a, name);
  snprintf(pb, sizeof pb, "%s/%s", dir_b, name);
  size_t na, nb;
  char *a = fr_slurp(pa, &na), *b = fr_slurp(pb, &nb);
  int same = na == nb && !memcmp(a, b, na);
  free(a), free(b);
  return same;
}

/* --set vehicle.K=V overrides the vehicle file's key K, and a key of a corner file through its
 * axle (vehicle.front.spring.rate): the run differs from the default one and equals, bit for
 * bit, the run of a vehicle whose files were edited the same way. */
static void test_vehicle_set(void **state) {
  (void)state;
  frError err;
  assert_int_equal(fr_mkdir_p(OUT("edited") "/corners", &err), FR_OK);
  fr_copy_edit(FR_SOURCE_DIR "/vehicles/sedan.yaml", OUT("edited") "/sedan.yaml", "mass: 1442.1",
               "mass: 1500");
  fr_copy_edit(FR_SOURCE_DIR "/vehicles/corners/macpherson_front.yaml",
               OUT("edited") "/corners/macpherson_front.yaml", "rate: 29770", "rate: 32000");
  fr_copy_edit(FR_SOURCE_DIR "/vehicles/corners/strut_rear.yaml",
               OUT("edited") "/corners/strut_rear.yaml", NULL, NULL);
  const char *ov0[] = {"duration=0.2", "output.plots=false", NULL};
  const char *ov1[] = {"duration=0.2", "output.plots=false", "vehicle.front.spring.rate=32000",
                       "vehicle.chassis.mass=1500", NULL};
  const char *ov2[] = {"duration=0.2", "output.plots=false",
                       "vehicle=" FR_BINARY_DIR "/tests/sim_run_edited/sedan.yaml", NULL};
  fr_run(SCN("impulse_40kph.yaml"), ov0, OUT("set0"));
  fr_run(SCN("impulse_40kph.yaml"), ov1, OUT("set1"));
  fr_run(SCN("impulse_40kph.yaml"), ov2, OUT("set2"));
  assert_false(fr_same_file(OUT("set0"), OUT("set1"), "channels.csv"));
  assert_true(fr_same_file(OUT("set1"), OUT("set2"), "channels.csv"));
  /* the overridden values are recorded among the resolved inputs */
  json_t *j = fr_points(OUT("set1"));
  json_t *veh = json_object_get(json_object_get(j, "inputs"), "vehicle");
  json_t *mass = json_object_get(json_object_get(veh, "chassis"), "mass");
  json_t *rate =
      json_object_get(json_object_get(json_object_get(veh, "front_corner"), "spring"), "rate");
  assert_true(json_is_number(mass) && json_is_number(rate));
  fr_assert_near(json_number_value(mass), 1500.0, 0.0);
  fr_assert_near(json_number_value(rate), 32000.0, 0.0);
  json_decref(j);
}

/* Runs of the thread test: a short record over the obstacle, no plots. */
static const char *const fr_par_ov[] = {"duration=0.6", "output.plots=false", NULL};

typedef struct frRunJob {
  const char *scn, *out; /* scenario, output folder */
  frStatus st;           /* the run's status */
  frError err;           /* and message */
} frRunJob;

/* One run in its own thread (and world): ODE data for the thread, then the run. */
static void *fr_run_thread(void *arg) {
  frRunJob *j = arg;
  fr_error_clear(&j->err);
  if (!dAllocateODEDataForThread(dAllocateFlagBasicData)) {
    j->st = FR_ERR_ODE;
    return NULL;
  }
  j->st = fr_run_scenario(j->scn, fr_par_ov, j->out, NULL, NULL, &j->err);
  return NULL;
}

/* The same run by the command line, a process of its own. */
static void fr_cli_run(const char *scn, const char *out) {
  char cmd[4096];
  snprintf(cmd, sizeof cmd,
           "'%s' --quiet run '%s' --set duration=0.6 --set output.plots=false --out '%s'", FR_CLI,
           scn, out);
  assert_int_equal(system(cmd), 0);
}

/* Two runs in sequence in this process, and two at once in two threads (each its own world),
 * give the same channels.csv and summary.json as the command line in two processes, bit for
 * bit: no run state outside the run. */
static void test_threads_and_sequence(void **state) {
  (void)state;
  const char *scn[2] = {SCN("impulse_40kph.yaml"), SCN("bump_bar_40kph.yaml")};
  const char *proc[2] = {OUT("proc_a"), OUT("proc_b")}, *seq[2] = {OUT("seq_a"), OUT("seq_b")};
  frRunJob job[2] = {{.scn = scn[0], .out = OUT("thr_a")}, {.scn = scn[1], .out = OUT("thr_b")}};
  for (int k = 0; k < 2; k++)
    fr_cli_run(scn[k], proc[k]);
  for (int k = 0; k < 2; k++)
    fr_run(scn[k], fr_par_ov, seq[k]);
  pthread_t th[2];
  for (int k = 0; k < 2; k++)
    assert_int_equal(pthread_create(&th[k], NULL, fr_run_thread, &job[k]), 0);
  for (int k = 0; k < 2; k++)
    assert_int_equal(pthread_join(th[k], NULL), 0);
  const char *files[2] = {"channels.csv", "summary.json"};
  for (int k = 0; k < 2; k++) {
    if (job[k].st != FR_OK) printf("  thread %d: %s\n", k, job[k].err.msg);
    assert_int_equal(job[k].st, FR_OK);
    for (int f = 0; f < 2; f++) {
      int s1 = fr_same_file(proc[k], seq[k], files[f]),
          s2 = fr_same_file(proc[k], job[k].out, files[f]);
      printf("  %s %s: in sequence %s, in a thread %s the process's\n", scn[k] + strlen(SCN("")),
             files[f], s1 ? "equals" : "DIFFERS FROM", s2 ? "equals" : "DIFFERS FROM");
      assert_true(s1 && s2);
    }
  }
}

/* A run of a shared case, in its own thread: make, settle, step to the end, results. */
typedef struct frCaseJob {
  const frCase *c;
  frRunResults *res;
  frStatus st;
  frError err;
} frCaseJob;

static void *fr_case_thread(void *arg) {
  frCaseJob *j = arg;
  fr_error_clear(&j->err);
  if (!dAllocateODEDataForThread(dAllocateFlagBasicData)) {
    j->st = FR_ERR_ODE;
    return NULL;
  }
  frRun *r = NULL;
  j->st = fr_run_make(j->c, NULL, &r, &j->err);
  if (j->st == FR_OK) j->st = fr_run_go(r, NULL, NULL, &j->err);
  if (j->st == FR_OK) j->st = fr_run_results(r, &j->res, &j->err);
  fr_run_free(r);
  return NULL;
}

/* The run API in memory: one case loaded once and run three times (stepped by hand here, and
 * twice at once in two threads that share the case) gives the same record bit for bit, and
 * the files the writer makes of it equal the command line's; the results' structs hold what
 * summary.json says; steps before the settle or after the end are refused. */
static void test_case_in_memory(void **state) {
  (void)state;
  const char *scn = SCN("impulse_40kph.yaml");
  fr_cli_run(scn, OUT("mem_proc"));
  frError err;
  frCase *c = NULL;
  assert_int_equal(fr_case_load(scn, fr_par_ov, &c, &err), FR_OK);
  fr_assert_near(fr_case_duration(c), 0.6, 0.0);
  frRun *r = NULL;
  assert_int_equal(fr_run_make(c, NULL, &r, &err), FR_OK);
  assert_int_equal(fr_run_step(r, &err), FR_ERR_USAGE);
  assert_non_null(strstr(err.msg, "settle before the first step"));
  assert_int_equal(fr_run_settle(r, &err), FR_OK);
  assert_int_equal(fr_run_settle(r, &err), FR_ERR_USAGE);
  double dt = fr_case_dt(c), t0 = fr_run_time(r);
  fr_assert_near(t0, -1.0, 1e-12); /* the run-in of solver.run_in = 1 s */
  long n = 0;
  while (!fr_run_done(r)) {
    assert_int_equal(fr_run_step(r, &err), FR_OK);
    n++;
  }
  fr_assert_near(fr_run_time(r), 0.6, 1e-9);
  assert_int_equal(n, lround((0.6 - t0) / dt));
  assert_int_equal(fr_run_step(r, &err), FR_ERR_USAGE);
  assert_non_null(strstr(err.msg, "the record is complete"));
  frRunResults *res = NULL;
  assert_int_equal(fr_run_results(r, &res, &err), FR_OK);
  fr_run_free(r);
  assert_int_equal(res->status, FR_OK);
  assert_true(res->has_static && res->has_metrics && res->nrow > 1000 && res->npoint >= 2);
  assert_int_equal(fr_run_results_write(c, res, OUT("mem_hand"), &err), FR_OK);
  /* two at once, sharing the case */
  frCaseJob job[2] = {{.c = c}, {.c = c}};
  pthread_t th[2];
  for (int k = 0; k < 2; k++)
    assert_int_equal(pthread_create(&th[k], NULL, fr_case_thread, &job[k]), 0);
  for (int k = 0; k < 2; k++)
    assert_int_equal(pthread_join(th[k], NULL), 0);
  size_t nv = res->nrow * res->ncol;
  for (int k = 0; k < 2; k++) {
    assert_int_equal(job[k].st, FR_OK);
    assert_int_equal(job[k].res->nrow, res->nrow);
    assert_int_equal(job[k].res->ncol, res->ncol);
    assert_memory_equal(job[k].res->data, res->data, nv * sizeof *res->data);
    assert_memory_equal(job[k].res->point, res->point, res->npoint * sizeof *res->point);
    fr_run_results_free(job[k].res);
  }
  const char *files[3] = {"channels.csv", "summary.json", "spectra.csv"};
  for (int f = 0; f < 3; f++) {
    int same = fr_same_file(OUT("mem_proc"), OUT("mem_hand"), files[f]);
    printf("  %s from memory %s the process's\n", files[f], same ? "equals" : "DIFFERS FROM");
    assert_true(same);
  }
  /* the structs against summary.json */
  json_t *j = fr_points(OUT("mem_hand"));
  json_t *z =
      json_object_get(json_object_get(json_object_get(j, "points"), res->point[0].name), "z");
  fr_assert_near(json_number_value(json_object_get(z, "rmsi_peak")),
                 res->point[0].axis[2].rmsi_peak, 0.0);
  json_t *st = json_object_get(j, "static");
  fr_assert_near(json_number_value(json_object_get(st, "wheel_load_sum_N")),
                 res->stat.wheel_load_sum, 0.0);
  /* the settled state per corner: ncorner of FR_RUN_CORNER_MAX filled, summing to the loads' */
  assert_int_equal(res->stat.ncorner, 4);
  assert_true(res->stat.ncorner <= FR_RUN_CORNER_MAX);
  double sum = 0.0;
  for (size_t i = 0; i < res->stat.ncorner; i++)
    sum += res->stat.wheel_load[i];
  fr_assert_near(sum, res->stat.wheel_load_sum, 1e-9 * sum);
  assert_int_equal(json_object_size(json_object_get(st, "wheel_loads_N")), res->stat.ncorner);
  assert_int_equal(json_array_size(json_object_get(j, "warnings")), res->nwarn);
  json_decref(j);
  fr_run_results_free(res);
  fr_case_free(c);
}

/* The host (this test program) initialises ODE once; the library leaves it alone. */
static int fr_ode_up(void **state) {
  (void)state;
  return dInitODE2(0) && dAllocateODEDataForThread(dAllocateFlagBasicData) ? 0 : -1;
}

static int fr_ode_down(void **state) {
  (void)state;
  dCloseODE();
  return 0;
}

/* The stage timers cover the timed steps (every 7th of the record): the groups' sums per
 * step add up to the timed steps' whole step (one chain of reads from each step's start to
 * its outputs' end); the implicit share is
 * part of the force elements, a rigid run has no body stage. The figures themselves are
 * bench_vehicle's; this checks their accounting only. */
static void test_timings(void **state) {
  (void)state;
  const char *ov[] = {"duration=0.25", "output.plots=false", NULL};
  frRunTimings tm;
  memset(&tm, 0, sizeof tm);
  frError err;
  fr_error_clear(&err);
  assert_int_equal(
      fr_run_scenario_timed(SCN("bump_bar_40kph.yaml"), ov, OUT("timings"), NULL, NULL, &tm, &err),
      FR_OK);
  assert_int_equal(tm.steps, 1000);
  double whole = 1e6 * tm.wall_loop / (double)tm.steps;
  double sum = tm.us_tire + tm.us_forces + tm.us_ode + tm.us_output + tm.us_body;
  printf("  whole step %.2f us, groups %.2f us (tires %.2f, forces %.2f of which implicit %.2f, "
         "ODE %.2f, outputs %.2f)\n",
         whole, sum, tm.us_tire, tm.us_forces, tm.us_implicit, tm.us_ode, tm.us_output);
  assert_true(tm.us_tire > 0.0 && tm.us_implicit > 0.0 && tm.us_output > 0.0);
  assert_true(tm.us_forces > tm.us_implicit && tm.us_ode > 0.0);
  assert_true(tm.us_body == 0.0);
  assert_true(fabs(sum - tm.us_timed) <= 1e-9 * tm.us_timed);
  assert_true(tm.us_timed > 0.0); /* its size against the whole step is timing: bench_vehicle's */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_symmetric_bar),
      cmocka_unit_test(test_step_convergence),
      cmocka_unit_test(test_step_convergence_road),
      cmocka_unit_test(test_golden),
      cmocka_unit_test(test_spectrum_record_length),
      cmocka_unit_test(test_slow_bar_pulse),
      cmocka_unit_test(test_bit_for_bit),
      cmocka_unit_test(test_vehicle_set),
      cmocka_unit_test(test_threads_and_sequence),
      cmocka_unit_test(test_case_in_memory),
      cmocka_unit_test(test_timings),
  };
  return cmocka_run_group_tests(tests, fr_ode_up, fr_ode_down);
}
