/* The linear model's files: modes.csv (the damped modes and their names), modes.json (the
 * modes with their kinetic energy shares per body and the chassis's split, the model's
 * coordinates, steps and what it leaves out) and frf.csv (road height under each tire to the
 * measurement points' accelerations and the tire loads, magnitude and phase, log-spaced). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/output.h"
#include "linear_internal.h"
/* last: complex.h's I would clash with ODE's dMass field */
#include <complex.h>
#undef I

static frStatus fr_linear_modes_csv(const frLinear *l, const char *dir, frError *err) {
  char path[4096];
  frOutFile f;
  frStatus st = fr_path_join(path, sizeof path, dir, "modes.csv", err);
  if (st == FR_OK) st = fr_outfile_open(&f, path, err);
  if (st != FR_OK) return st;
  fprintf(f.fp, "mode,freq[Hz],damping[-],description\n");
  for (size_t j = 0; j < l->nmode; j++)
    fprintf(f.fp, "%zu,%.6g,%.6g,%s\n", j + 1, l->mode[j].freq_hz, l->mode[j].zeta, l->name[j]);
  return fr_outfile_commit(&f, err);
}

static json_t *fr_linear_mode_json(const frLinear *l, size_t j) {
  static const char *const part[6] = {"fore-aft", "lateral", "vertical", "roll", "pitch", "yaw"};
  json_t *m = json_object(), *e = json_object(), *c = json_object();
  json_object_set_new(m, "mode", json_integer((json_int_t)j + 1));
  json_object_set_new(m, "freq_hz", json_real(l->mode[j].freq_hz));
  json_object_set_new(m, "damped_freq_hz", json_real(l->mode[j].damped_hz));
  json_object_set_new(m, "damping", json_real(l->mode[j].zeta));
  json_object_set_new(m, "description", json_string(l->name[j]));
  for (size_t b = 0; b < l->nb; b++)
    json_object_set_new(e, l->body_name[b], json_real(l->share[j][b]));
  for (int p = 0; p < 6; p++)
    json_object_set_new(c, part[p], json_real(l->chassis[j][p]));
  json_object_set_new(m, "energy_share", e);
  json_object_set_new(m, "chassis_share", c);
  return m;
}

static json_t *fr_linear_model_json(const frLinear *l) {
  json_t *o = json_object();
  json_object_set_new(o, "coordinates", json_integer((json_int_t)l->n));
  json_object_set_new(o, "free_bodies", json_integer((json_int_t)l->nb));
  json_object_set_new(o, "speed_m_per_s", json_real(l->speed));
  json_object_set_new(o, "equilibrium_force_residual_N", json_real(l->f_res));
  json_object_set_new(o, "equilibrium_moment_residual_N_m", json_real(l->m_res));
  json_object_set_new(o, "stiffness_step_change", json_real(l->k_diff));
  json_object_set_new(o, "damping_step_change", json_real(l->c_diff));
  json_object_set_new(o, "step_pose", json_real(l->h_pose));
  json_object_set_new(o, "step_velocity", json_real(l->h_vel));
  json_object_set_new(o, "force_evaluations", json_integer((json_int_t)l->nevals));
  json_object_set_new(o, "rigid_body_modes", json_integer((json_int_t)l->nrigid));
  json_object_set_new(o, "real_eigenvalues", json_integer((json_int_t)l->nreal));
  json_object_set_new(o, "flexible_body", json_boolean(l->flexible));
  json_object_set_new(
      o, "method",
      json_string("minimal coordinates: an orthonormal basis of the null space of the joints' "
                  "Jacobian at the static equilibrium (SVD), the chassis free fore and aft; M "
                  "from the bodies' mass matrices; K and C by central differences of the force "
                  "evaluation (joint reactions at the static multipliers included), steps h and "
                  "h/2 combined by Richardson; the road input from the tire element's own "
                  "derivatives; freq_hz the undamped natural frequency |lambda|/2pi"));
  json_object_set_new(o, "states", json_integer((json_int_t)l->ns));
  json_object_set_new(
      o, "tires",
      json_string(l->opt.tire_states
                      ? "rolling at speed_m_per_s: the longitudinal and lateral carcass "
                        "deflections (first-order relaxation) and the wheels' spin as states"
                      : "as at rest (the static solver's): free to roll, the lateral carcass "
                        "spring on the contact's material point; no states"));
  json_object_set_new(
      o, "left_out",
      json_string("a flexible body's elastic coordinates (the body rigid at its static "
                  "deflection); the speed controller (the drive torque held); the rolling "
                  "resistance's change with the load; the enveloping contact's filtering of "
                  "short road wavelengths (the road height enters at each tire as a point "
                  "input); the dampers' asymmetry (the mean of the bump and rebound slopes at "
                  "zero velocity)"));
  return o;
}

static frStatus fr_linear_modes_json(const frLinear *l, const char *dir, frError *err) {
  char path[4096];
  frStatus st = fr_path_join(path, sizeof path, dir, "modes.json", err);
  if (st != FR_OK) return st;
  json_t *root = json_object(), *modes = json_array();
  for (size_t j = 0; j < l->nmode; j++)
    json_array_append_new(modes, fr_linear_mode_json(l, j));
  json_object_set_new(root, "modes", modes);
  json_object_set_new(root, "model", fr_linear_model_json(l));
  st = fr_json_write(path, root, err);
  json_decref(root);
  return st;
}

/* The outputs at w for the receptances X (n x nin): the points' accelerations (3 npoint) then
 * the tire loads (nin), each x nin, into Y. */
void fr_linear_outputs(const frLinear *l, double w, const double complex *X, double complex *Y) {
  size_t n = l->n, nin = (size_t)l->nin, na = 3 * l->npoint;
  for (size_t r = 0; r < na; r++)
    for (size_t c = 0; c < nin; c++) {
      double complex a = 0.0;
      for (size_t q = 0; q < n; q++)
        a += l->P[r * n + q] * X[q * nin + c];
      Y[r * nin + c] = -w * w * a; /* velocity map times (i w)^2 */
    }
  for (size_t r = 0; r < nin; r++)
    for (size_t c = 0; c < nin; c++) {
      double complex f = l->Fu[r * nin + c] + _Complex_I * w * l->Fud[r * nin + c];
      for (size_t q = 0; q < n; q++)
        f += (l->Fq[r * n + q] + _Complex_I * w * l->Fv[r * n + q]) * X[q * nin + c];
      Y[(na + r) * nin + c] = f;
    }
}

/* One output row: the response y of output r to input `in`. */
static void fr_linear_frf_row(const frLinear *l, FILE *fp, double fhz, const char *in, size_t r,
                              double complex y) {
  static const char *const ax[3] = {"ax", "ay", "az"};
  size_t na = 3 * l->npoint;
  double ph = carg(y) * 180.0 / M_PI;
  if (r < na)
    fprintf(fp, "%.6g,%s,%s_%s,m/s^2/m,%.8g,%.6g\n", fhz, in, l->point_name[r / 3], ax[r % 3],
            cabs(y), ph);
  else
    fprintf(fp, "%.6g,%s,tire_fz_%s,N/m,%.8g,%.6g\n", fhz, in, fr_corner_name(l->in_corner[r - na]),
            cabs(y), ph);
}

/* The rows at fhz: from each tire's road height, and rolling, from each track's profile (its
 * rear wheel the front one's input delayed by wheelbase / V). */
static void fr_linear_frf_rows(const frLinear *l, FILE *fp, double fhz, const double complex *Y) {
  static const char *const track[2] = {"track_left", "track_right"};
  size_t nin = (size_t)l->nin, ny = 3 * l->npoint + nin;
  for (size_t c = 0; c < nin; c++) {
    char in[32];
    snprintf(in, sizeof in, "road_%s", fr_corner_name(l->in_corner[c]));
    for (size_t r = 0; r < ny; r++)
      fr_linear_frf_row(l, fp, fhz, in, r, Y[r * nin + c]);
  }
  if (!(l->speed > 0.0)) return;
  double w = 2 * M_PI * fhz, tau = l->wheelbase / l->speed;
  for (int t = 0; t < 2; t++)
    for (size_t r = 0; r < ny; r++) {
      double complex y = 0.0;
      for (size_t c = 0; c < nin; c++)
        if (l->in_corner[c] % 2 == t)
          y += Y[r * nin + c] * cexp(-_Complex_I * w * (l->in_corner[c] >= 2 ? tau : 0.0));
      fr_linear_frf_row(l, fp, fhz, track[t], r, y);
    }
}

static frStatus fr_linear_frf_csv(const frLinear *l, const char *dir, frError *err) {
  char path[4096];
  frOutFile f;
  size_t n = l->n, nin = (size_t)l->nin, ny = 3 * l->npoint + nin;
  double complex *X = malloc(n * nin * sizeof *X), *Y = malloc(ny * nin * sizeof *Y);
  double complex *Z = malloc(l->ns * nin * sizeof *Z);
  frStatus st = X && Y && Z ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  if (st == FR_OK) st = fr_path_join(path, sizeof path, dir, "frf.csv", err);
  if (st == FR_OK) st = fr_outfile_open(&f, path, err);
  if (st != FR_OK) {
    free(X), free(Y), free(Z);
    return st;
  }
  fprintf(f.fp, "freq[Hz],input,output,unit,magnitude,phase[deg]\n");
  const frLinearOptions *o = &l->opt;
  for (size_t k = 0; st == FR_OK && k < o->nfreq; k++) {
    double t = o->nfreq > 1 ? (double)k / (double)(o->nfreq - 1) : 0.0;
    double fhz = o->f_lo * pow(o->f_hi / o->f_lo, t), w = 2 * M_PI * fhz;
    st = fr_linear_receptance(l, w, (double *)X, (double *)Z, err);
    if (st != FR_OK) break;
    fr_linear_outputs(l, w, X, Y);
    fr_linear_frf_rows(l, f.fp, fhz, Y);
  }
  free(X), free(Y), free(Z);
  if (st != FR_OK) {
    fr_outfile_abort(&f);
    return st;
  }
  return fr_outfile_commit(&f, err);
}

frStatus fr_linear_write(const frLinear *l, const char *dir, frError *err) {
  frStatus st = fr_linear_modes_csv(l, dir, err);
  if (st == FR_OK) st = fr_linear_modes_json(l, dir, err);
  if (st == FR_OK) st = fr_linear_frf_csv(l, dir, err);
  if (st == FR_OK) st = fr_linear_psd_write(l, dir, err);
  return st;
}
