/* bench_sparse: the sparse eigen solver at production size. Generates a free-free cylinder
 * (radius 1 m, cells about square) as a 3-D beam lattice (CBAR rings, stringers and diagonals;
 * --element cquad4 writes the same mesh in CQUAD4/PSHELL shells once the deck reader has them),
 * then times FE assembly, one MUMPS factorisation and the 30-mode SLEPc solve over several
 * runs: medians, peak memory (getrusage), and with --scipy the same K and M solved by
 * tools/bench/bench_modes_scipy.py (scipy.sparse.linalg.eigsh, shift-invert): its frequencies and
 * the time ratio. usage: bench_sparse [--dof N] [--runs R] [--modes M] [--element cbar|cquad4]
 * [--scipy] (FR_PYTHON: the python3 with scipy, default python3) */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "bench.h"
#include "flexbody/bdf.h"
#include "flexbody/fb_math.h"
#include "flexbody/fe.h"
#include "flexbody/modes.h"
#include "modes_internal.h"

typedef struct fbText {
  char *s;
  size_t n, cap;
} fbText;

static void fb_put(fbText *t, const char *fmt, ...) {
  va_list ap;
  for (;;) {
    va_start(ap, fmt);
    int k = vsnprintf(t->s + t->n, t->cap - t->n, fmt, ap);
    va_end(ap);
    if (k >= 0 && (size_t)k < t->cap - t->n) {
      t->n += (size_t)k;
      return;
    }
    t->cap = 2 * t->cap + 4096;
    char *s = realloc(t->s, t->cap);
    if (!s) abort();
    t->s = s;
  }
}

/* Grid id of ring k, position j (0-based; j wraps round). */
static int fb_cyl_id(int nth, int k, int j) { return 1 + k * nth + (j % nth); }

/* The cylinder deck: nz rings of nth grids about the z axis; CBAR rings, stringers and one
 * diagonal per cell (steel tubes), or one CQUAD4 per cell (steel, 2 mm). */
static char *fb_cylinder_deck(int nth, int nz, int quad) {
  fbText t = {0};
  const double R = 1.0, h = 2.0 * FB_PI * R / nth;
  fb_put(&t, "MAT1,1,2.1E11,,0.3,7850.\n");
  fb_put(&t, quad ? "PSHELL,1,1,0.002,1,,1\n" : "PBARL,1,1,,TUBE\n,0.008,0.006\n");
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < nth; j++) {
      double a = 2.0 * FB_PI * j / nth;
      fb_put(&t, "GRID,%d,,%.9f,%.9f,%.9f\n", fb_cyl_id(nth, k, j), R * cos(a), R * sin(a), h * k);
    }
  int e = 1;
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < nth; j++) {
      int g = fb_cyl_id(nth, k, j), gj = fb_cyl_id(nth, k, j + 1);
      double a = 2.0 * FB_PI * j / nth, c = cos(a), s = sin(a);
      if (quad) {
        if (k + 1 < nz)
          fb_put(&t, "CQUAD4,%d,1,%d,%d,%d,%d\n", e++, g, gj, fb_cyl_id(nth, k + 1, j + 1),
                 fb_cyl_id(nth, k + 1, j));
        continue;
      }
      fb_put(&t, "CBAR,%d,1,%d,%d,0.,0.,1.\n", e++, g, gj);
      if (k + 1 == nz) continue;
      fb_put(&t, "CBAR,%d,1,%d,%d,%.6f,%.6f,0.\n", e++, g, fb_cyl_id(nth, k + 1, j), c, s);
      fb_put(&t, "CBAR,%d,1,%d,%d,%.6f,%.6f,0.\n", e++, g, fb_cyl_id(nth, k + 1, j + 1), c, s);
    }
  return t.s;
}

/* CPU time of this process, user and system [s]. */
static double fb_cpu(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
         (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

static double fb_peak_gb(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)ru.ru_maxrss / (1024.0 * 1024.0); /* ru_maxrss in kB on Linux */
}

/* scipy on the exported matrices: its time [s] and frequencies; 0 if it did not run. */
static int fb_scipy(const fbFeModel *fe, size_t nwant, double *time_s, double *f, size_t nf) {
  char dir[] = "/tmp/bench_sparse_XXXXXX", kp[64], mp[64], cmd[512], line[65536];
  if (!mkdtemp(dir)) return 0;
  snprintf(kp, sizeof kp, "%s/K.mtx", dir);
  snprintf(mp, sizeof mp, "%s/M.mtx", dir);
  fbError err;
  int ok = 0;
  if (fb_fe_write_mtx(fe, kp, mp, &err) == FB_OK) {
    const char *py = getenv("FR_PYTHON"); /* a python3 with scipy (default: python3) */
    snprintf(cmd, sizeof cmd, "%s %s/tools/bench/bench_modes_scipy.py %s --modes %zu --shift-hz 10",
             py && py[0] ? py : "python3", FR_SOURCE_DIR, dir, nwant);
    FILE *p = popen(cmd, "r");
    size_t k = 0;
    while (p && fgets(line, sizeof line, p)) {
      fputs(line, stdout);
      if (!strncmp(line, "time_s ", 7)) ok = sscanf(line + 7, "%lf", time_s) == 1;
      if (!strncmp(line, "freq_hz", 7))
        for (char *c = strtok(line + 7, " \n"); c && k < nf; c = strtok(NULL, " \n"))
          f[k++] = atof(c);
    }
    if (p && pclose(p) != 0) ok = 0;
    ok = ok && k == nf;
  }
  remove(kp), remove(mp), rmdir(dir);
  return ok;
}

typedef struct fbBenchArgs {
  long dof;
  int runs, quad, scipy;
  size_t modes;
} fbBenchArgs;

static int fb_bench_args(int argc, char **argv, fbBenchArgs *a) {
  *a = (fbBenchArgs){300000, 3, 0, 0, 30};
  for (int i = 1; i < argc; i++) {
    const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(o, "--scipy")) {
      a->scipy = 1;
    } else if (v && !strcmp(o, "--dof")) {
      a->dof = atol(v), i++;
    } else if (v && !strcmp(o, "--runs")) {
      a->runs = atoi(v), i++;
    } else if (v && !strcmp(o, "--modes")) {
      a->modes = (size_t)atol(v), i++;
    } else if (v && !strcmp(o, "--element") && (!strcmp(v, "cbar") || !strcmp(v, "cquad4"))) {
      a->quad = !strcmp(v, "cquad4"), i++;
    } else {
      fprintf(stderr, "usage: bench_sparse [--dof N] [--runs R] [--modes M] "
                      "[--element cbar|cquad4] [--scipy]\n");
      return 2;
    }
  }
  if (a->dof < 600 || a->runs < 1 || a->runs > 50 || a->modes < 1 || a->modes > 500) {
    fprintf(stderr, "bench_sparse: expected --dof >= 600, --runs 1..50, --modes 1..500\n");
    return 2;
  }
  return -1;
}

int main(int argc, char **argv) {
  fbBenchArgs a;
  int rc = fb_bench_args(argc, argv, &a);
  if (rc >= 0) return rc;
  /* nth x nz grids of 6 DOFs, cells about square: nz = nth * L / (2 pi R), L about 4 R */
  int nth = (int)lround(sqrt((double)a.dof / 6.0 * FB_PI / 2.0)), nz = (int)(a.dof / 6 / nth);
  char *text = fb_cylinder_deck(nth, nz, a.quad);
  fbError err;
  fbBdfDeck *d = NULL;
  double t0 = fr_now();
  if (fb_bdf_read_string(text, "cylinder.bdf", NULL, &d, &err) != FB_OK) goto fail;
  double t_parse = fr_now() - t0, t[3][50], c[3][50], tot[50], ent = 0, f7 = 0, fl = 0;
  int ord = 0;
  size_t ndof = 0, nnz = 0;
  for (int r = 0; r < a.runs; r++) {
    fbFeModel *fe = NULL;
    fbModal *m = NULL;
    double t1 = fr_now(), c1 = fb_cpu();
    if (fb_fe_build(d, NULL, &fe, &err) != FB_OK) goto fail;
    double t2 = fr_now(), c2 = fb_cpu();
    if (fb_eig_sparse_factor(fe, pow(FB_TWO_PI * 10.0, 2), &t[1][r], &ent, &ord, &err) != FB_OK)
      goto fail;
    c[1][r] = fb_cpu() - c2;
    fbModesOptions o = fb_modes_options_default();
    o.nmodes = a.modes;
    o.solver = FB_SOLVER_SPARSE;
    o.node_ids = &d->grids[0].id; /* shapes at one node: the modal file of a large body */
    o.nnode = 1;
    double t3 = fr_now(), c3 = fb_cpu();
    if (fb_modes_solve(fe, &o, &m, &err) != FB_OK) goto fail;
    t[0][r] = t2 - t1, t[2][r] = fr_now() - t3, tot[r] = t[0][r] + t[2][r];
    c[0][r] = c2 - c1, c[2][r] = fb_cpu() - c3;
    ndof = fe->n, nnz = fe->S.nnz, f7 = m->freq_hz[6], fl = m->freq_hz[m->nrigid + m->nmode - 1];
    if (r + 1 == a.runs && a.scipy) {
      double ts = 0, *fs = calloc(a.modes + 6, sizeof *fs), worst = 0;
      if (fs && fb_scipy(fe, a.modes + 6, &ts, fs, a.modes + 6)) {
        for (size_t j = 6; j < a.modes + 6; j++)
          worst = fmax(worst, fabs(fs[j] - m->freq_hz[j]) / m->freq_hz[j]);
        printf("scipy eigsh: %.3f s; frequencies agree to %.2e relative; flexride/scipy time "
               "ratio %.3f\n",
               ts, worst, fr_median(t[2], a.runs) / ts);
      } else {
        printf("scipy eigsh: did not run (python3 with scipy needed)\n");
      }
      free(fs);
    }
    fb_modal_free(m);
    fb_fe_free(fe);
  }
  printf("bench_sparse: free-free %s cylinder %d x %d grids, %zu DOF, %zu nonzeros in K; %zu "
         "elastic modes %.3f..%.3f Hz; %d runs (parse %.2f s)\n",
         a.quad ? "CQUAD4" : "beam-lattice", nth, nz, ndof, nnz, a.modes, f7, fl, a.runs, t_parse);
  if (ord >= 0)
    printf("  factor: MUMPS, %.3g entries, ordering INFOG(7) = %d\n", ent, ord);
  else
    printf("  factor: CHOLMOD (supernodal, METIS ordering)\n");
  static const char *const names[3] = {"FE assembly (sparse)", "factor of K + s M",
                                       "eigen solve (factor + Krylov-Schur)"};
  for (int k = 0; k < 3; k++) {
    double med = fr_median(t[k], a.runs);
    printf("  %-38s median %8.3f s  (min %.3f, max %.3f; CPU median %.3f s)\n", names[k], med,
           t[k][0], t[k][a.runs - 1], fr_median(c[k], a.runs));
  }
  printf("  %-38s median %8.3f s  (the modes from the deck: assembly + eigen solve)\n", "total",
         fr_median(tot, a.runs));
  printf("  peak memory (getrusage): %.2f GB; Krylov-Schur tolerance 1e-12, residual check "
         "%.0e\n",
         fb_peak_gb(), FB_SPARSE_RESIDUAL);
  fb_bdf_free(d);
  free(text);
  return 0;
fail:
  fprintf(stderr, "bench_sparse: %s\n", err.msg);
  return 1;
}
