/* The K&C files: kc.csv (one row per increment and wheel), summary.json (the options, the
 * tolerance reached, the rig report per axle) and the rig report's plots of the parallel
 * travel (camber, toe, caster, kingpin inclination, wheel rate and roll centre against
 * travel, left and right, one PNG per axle). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "flexride/output.h"
#include "kc_internal.h"

static const char *const fr_kc_cols[] = {
    "test",          "wheel",     "travel[mm]",       "camber[deg]",     "toe[deg]",
    "caster[deg]",   "kpi[deg]",  "trail[mm]",        "scrub[mm]",       "wc_dx[mm]",
    "wc_dy[mm]",     "wc_dz[mm]", "strut_length[mm]", "motion_ratio[-]", "wheel_rate[N/mm]",
    "wheel_load[N]", "rch[mm]",   "rack[mm]",         "force[N]",        "torque[N m]"};
#define FR_KC_NCOL (sizeof fr_kc_cols / sizeof fr_kc_cols[0])

static void fr_kc_row_values(const frKcRow *r, double v[FR_KC_NCOL - 2]) {
  double x[] = {r->travel_mm,
                r->camber_deg,
                r->toe_deg,
                r->caster_deg,
                r->kpi_deg,
                r->trail_mm,
                r->scrub_mm,
                r->wc_d_mm[0],
                r->wc_d_mm[1],
                r->wc_d_mm[2],
                r->strut_length_mm,
                r->motion_ratio,
                r->wheel_rate_N_per_mm,
                r->wheel_load_N,
                r->rch_mm,
                r->rack_mm,
                r->test == FR_KC_ALIGNING ? 0.0 : r->force,
                r->test == FR_KC_ALIGNING ? r->force : 0.0};
  memcpy(v, x, sizeof x);
}

static frStatus fr_kc_csv(const frKcResult *res, const char *path, frError *err) {
  frOutFile f;
  frStatus st = fr_outfile_open(&f, path, err);
  if (st != FR_OK) return st;
  for (size_t c = 0; c < FR_KC_NCOL; c++)
    fprintf(f.fp, "%s%s", c ? "," : "", fr_kc_cols[c]);
  fputc('\n', f.fp);
  char num[FR_FMT_G17_MAX];
  for (size_t j = 0; j < res->nrow; j++) {
    const frKcRow *r = &res->row[j];
    double v[FR_KC_NCOL - 2];
    fr_kc_row_values(r, v);
    fprintf(f.fp, "%s,%s", fr_kc_test_name(r->test), fr_corner_name(r->corner));
    for (size_t c = 0; c < FR_KC_NCOL - 2; c++) {
      fr_fmt_g17(v[c], num);
      fprintf(f.fp, ",%s", num);
    }
    fputc('\n', f.fp);
  }
  return fr_outfile_commit(&f, err);
}

static json_t *fr_jr(double x) { return isfinite(x) ? json_real(x) : json_null(); }

static json_t *fr_kc_axle_json(const frKcAxle *a) {
  json_t *j = json_object();
  struct {
    const char *k;
    double v;
  } f[] = {{"bump_steer_deg_per_m", a->bump_steer_deg_per_m},
           {"bump_camber_deg_per_m", a->bump_camber_deg_per_m},
           {"caster_change_deg_per_m", a->caster_change_deg_per_m},
           {"caster_range_deg", a->caster_range_deg},
           {"camber_range_deg", a->camber_range_deg},
           {"wheel_rate_N_per_mm", a->wheel_rate_N_per_mm},
           {"ride_rate_N_per_mm", a->ride_rate_N_per_mm},
           {"spring_wheel_rate_N_per_mm", a->spring_wheel_rate_N_per_mm},
           {"bushing_wheel_rate_N_per_mm", a->wheel_rate_N_per_mm - a->spring_wheel_rate_N_per_mm},
           {"rch_mm", a->rch_mm},
           {"rch_migration_mm_per_mm", a->rch_migration_mm_per_mm},
           {"roll_stiffness_Nm_per_deg", a->roll_stiffness_Nm_per_deg},
           {"roll_stiffness_no_arb_Nm_per_deg", a->roll_stiffness_no_arb_Nm_per_deg},
           {"anti_dive_pct", a->anti_dive_pct},
           {"anti_lift_pct", a->anti_lift_pct},
           {"anti_squat_pct", a->anti_squat_pct},
           {"lateral_toe_deg_per_kN", a->lat_toe_deg_per_kN},
           {"lateral_camber_deg_per_kN", a->lat_camber_deg_per_kN},
           {"lateral_wc_dy_mm_per_kN", a->lat_wc_dy_mm_per_kN},
           {"braking_toe_deg_per_kN", a->brake_toe_deg_per_kN},
           {"braking_caster_deg_per_kN", a->brake_caster_deg_per_kN},
           {"braking_wc_dx_mm_per_kN", a->brake_wc_dx_mm_per_kN},
           {"traction_toe_deg_per_kN", a->trac_toe_deg_per_kN},
           {"traction_wc_dx_mm_per_kN", a->trac_wc_dx_mm_per_kN},
           {"aligning_toe_deg_per_100Nm", a->align_toe_deg_per_100Nm},
           {"steer_toe_deg_per_mm_rack", a->steer_toe_deg_per_mm}};
  for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
    json_object_set_new(j, f[i].k, fr_jr(f[i].v));
  return j;
}

static frStatus fr_kc_summary(const frKcResult *res, const frError *failure, const char *path,
                              frError *err) {
  const frKcOptions *o = &res->opt;
  json_t *j = json_object(), *opt = json_object(), *tests = json_array(), *ax = json_object();
  json_object_set_new(j, "flexride", json_string(fr_version()));
  json_object_set_new(j, "vehicle", json_string(res->vehicle));
  json_object_set_new(j, "status", json_string(failure ? "failed" : "ok"));
  if (failure) json_object_set_new(j, "error", json_string(failure->msg));
  for (int t = 0; t < FR_KC_TEST_COUNT; t++)
    if (o->tests >> t & 1u) json_array_append_new(tests, json_string(fr_kc_test_name(t)));
  json_object_set_new(opt, "tests", tests);
  json_object_set_new(
      opt, "travel_mm",
      json_pack("[f,f,f]", 1e3 * o->travel[0], 1e3 * o->travel[1], 1e3 * o->travel[2]));
  json_object_set_new(opt, "rack_mm",
                      json_pack("[f,f,f]", 1e3 * o->rack[0], 1e3 * o->rack[1], 1e3 * o->rack[2]));
  json_object_set_new(opt, "force_N", json_real(o->force));
  json_object_set_new(opt, "torque_Nm", json_real(o->torque));
  json_object_set_new(opt, "load_steps", json_integer(o->load_steps));
  json_object_set_new(opt, "rigid_joints", json_boolean(o->rigid_joints));
  json_object_set_new(opt, "brake_front", json_real(o->brake_front));
  json_object_set_new(j, "options", opt);
  json_object_set_new(j, "tolerance",
                      json_pack("{s:f,s:f,s:f,s:f,s:f,s:f,s:i}", "force_N", FR_STATIC_FTOL,
                                "moment_Nm", FR_STATIC_MTOL, "joint", FR_STATIC_GTOL,
                                "force_reached_N", res->f_res, "moment_reached_Nm", res->m_res,
                                "joint_reached", res->g_res, "iterations", res->iterations));
  static const char *const axn[2] = {"front", "rear"};
  for (int a = 0; a < 2; a++)
    if (res->axle[a].on) json_object_set_new(ax, axn[a], fr_kc_axle_json(&res->axle[a]));
  json_object_set_new(j, "axles", ax);
  json_object_set_new(j, "rows", json_integer((json_int_t)res->nrow));
  frStatus st = fr_json_write(path, j, err);
  json_decref(j);
  return st;
}

/* The parallel travel of axle a as plot columns: travel, then per quantity left and right. */
static frStatus fr_kc_plot(const frKcResult *res, int a, const char *dir, frError *err) {
  size_t n = 0;
  for (size_t j = 0; j < res->nrow; j++)
    n += res->row[j].test == FR_KC_PARALLEL && res->row[j].corner == 2 * a;
  if (n < 2) return FR_OK;
  char csv[4200], png[4200], name[64];
  snprintf(name, sizeof name, ".kc_plot_%s.csv", a ? "rear" : "front");
  frStatus st = fr_path_join(csv, sizeof csv, dir, name, err);
  snprintf(name, sizeof name, "kc_%s.png", a ? "rear" : "front");
  if (st == FR_OK) st = fr_path_join(png, sizeof png, dir, name, err);
  if (st != FR_OK) return st;
  frOutFile f;
  if ((st = fr_outfile_open(&f, csv, err))) return st;
  static const char *const q[6] = {"camber", "toe", "caster", "kpi", "wheel_rate", "rch"};
  int mirror = 1; /* left and right alike (1e-6): the right curve covers the left */
  fprintf(f.fp, "travel_mm");
  for (int k = 0; k < 6; k++)
    fprintf(f.fp, ",%s_left,%s_right", q[k], q[k]);
  fputc('\n', f.fp);
  for (size_t j = 0; j + 1 < res->nrow; j++) {
    const frKcRow *l = &res->row[j], *r = &res->row[j + 1];
    if (l->test != FR_KC_PARALLEL || l->corner != 2 * a || r->corner != 2 * a + 1) continue;
    double vl[6] = {l->camber_deg,          l->toe_deg, l->caster_deg, l->kpi_deg,
                    l->wheel_rate_N_per_mm, l->rch_mm};
    double vr[6] = {r->camber_deg,          r->toe_deg, r->caster_deg, r->kpi_deg,
                    r->wheel_rate_N_per_mm, r->rch_mm};
    fprintf(f.fp, "%.17g", l->travel_mm);
    for (int k = 0; k < 6; k++) {
      fprintf(f.fp, ",%.17g,%.17g", vl[k], vr[k]);
      if (!(fabs(vl[k] - vr[k]) <= 1e-6 * (1.0 + fabs(vl[k])))) mirror = 0;
    }
    fputc('\n', f.fp);
  }
  if ((st = fr_outfile_commit(&f, err))) return st;
  static const char *const yl[6] = {"camber [deg]", "toe, in + [deg]",   "caster [deg]",
                                    "KPI [deg]",    "wheel rate [N/mm]", "roll centre [mm]"};
  char title[128];
  snprintf(title, sizeof title, "K&C %s axle, parallel wheel travel", a ? "rear" : "front");
  frPlot p = {0};
  p.png = png, p.title = title, p.xlabel = "wheel travel, bump + [mm]", p.ylabel = "";
  p.width_px = 1200, p.height_px = 1400;
  p.xmin = 1e3 * res->opt.travel[0], p.xmax = 1e3 * res->opt.travel[1];
  p.npanels = 6;
  p.nseries = 12;
  for (int k = 0; k < 6; k++) {
    p.panel_ylabel[k] = yl[k];
    p.panel_xlabel[k] = k < 5 ? "" : p.xlabel; /* the travel axis named once, at the bottom */
    for (int s = 0; s < 2; s++) {
      int i = 2 * k + s;
      const char *label = s == 0 ? "left" : (mirror ? "right (= left)" : "right");
      p.series[i] = (frPlotSeries){csv, 0, 1 + i, label, 0, 0};
      p.panel[i] = k;
    }
  }
  st = fr_plot_png(&p, err);
  unlink(csv);
  return st;
}

frStatus fr_kc_write(const frKcResult *res, const char *dir, int plots, frError *err) {
  char path[4200];
  frStatus st = fr_mkdir_p(dir, err);
  if (st == FR_OK) st = fr_path_join(path, sizeof path, dir, "kc.csv", err);
  if (st == FR_OK) st = fr_kc_csv(res, path, err);
  if (st == FR_OK) st = fr_path_join(path, sizeof path, dir, "summary.json", err);
  if (st == FR_OK) st = fr_kc_summary(res, res->failed ? &res->failure : NULL, path, err);
  for (int a = 0; a < 2 && st == FR_OK && plots; a++)
    if (res->axle[a].on) {
      frError pe;
      if (fr_kc_plot(res, a, dir, &pe) != FR_OK) fr_log(FR_LOG_WARNING, "kc plot: %s", pe.msg);
    }
  return st;
}
