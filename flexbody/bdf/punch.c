/* NASTRAN SOL 103 punch output: eigenvalues ($EIGENVALUE = ... MODE = ...) and
 * DISPLACEMENT(PUNCH) eigenvectors (grid line T1 T2 T3, "-CONT-" line R1 R2 R3), read into a
 * modal model with line-numbered errors, and written from one (for the round trip). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexbody/modal.h"
#include "modes_internal.h"

/* One 80-column punch line with its sequence number in columns 73-80. */
static void fb_pch_line(FILE *fp, long *seq, const char *text) {
  fprintf(fp, "%-72.72s%8ld\n", text, ++*seq);
}

/* Three 18-column E fields, each with a leading blank: a negative value with a 3-digit
 * exponent (-1.0408555558E-115) fills all 18 columns at 10 decimals and would join the field
 * before it, so it is written with 9. */
static void fb_pch_values3(char *out, size_t size, const double *v) {
  size_t n = 0;
  for (int i = 0; i < 3 && n < size; i++) {
    char f[40];
    snprintf(f, sizeof f, "%18.10E", v[i]);
    if (f[0] != ' ') snprintf(f, sizeof f, "%18.9E", v[i]);
    n += (size_t)snprintf(out + n, size - n, "%s", f);
  }
}

fbStatus fb_punch_write(const char *path, const fbModal *m, fbError *err) {
  return fb_punch_write_model(path, m, NULL, err);
}

fbStatus fb_punch_write_model(const char *path, const fbModal *m, const fbFeModel *fe,
                              fbError *err) {
  FILE *fp = fopen(path, "w");
  if (!fp) return fb_error_set(err, FB_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
  long seq = 0;
  char b[128];
  for (size_t j = 0; j < m->nrigid + m->nmode; j++) {
    double lam = pow(FB_TWO_PI * m->freq_hz[j], 2);
    fb_pch_line(fp, &seq, "$TITLE   = flexride modal model");
    fb_pch_line(fp, &seq, "$SUBTITLE= normal modes");
    fb_pch_line(fp, &seq, "$LABEL   =");
    fb_pch_line(fp, &seq, "$EIGENVECTOR");
    fb_pch_line(fp, &seq, "$REAL OUTPUT");
    fb_pch_line(fp, &seq, "$SUBCASE ID =           1");
    snprintf(b, sizeof b, "$EIGENVALUE = %17.10E  MODE = %5zu", lam, j + 1);
    fb_pch_line(fp, &seq, b);
    for (size_t k = 0; k < m->nnode; k++) {
      double p[6];
      memcpy(p, &m->phi[(j * m->nnode + k) * 6], sizeof p);
      long g = fe ? fb_fe_grid_index(fe, m->node_id[k]) : -1;
      if (g >= 0) fb_fe_grid_frame(fe, (size_t)g, 1, p);
      char v[64];
      fb_pch_values3(v, sizeof v, p);
      snprintf(b, sizeof b, "%10d       G%s", m->node_id[k], v);
      fb_pch_line(fp, &seq, b);
      fb_pch_values3(v, sizeof v, p + 3);
      snprintf(b, sizeof b, "-CONT-            %s", v);
      fb_pch_line(fp, &seq, b);
    }
  }
  int bad = ferror(fp), e = errno;
  if (fclose(fp) != 0 && !bad) bad = 1, e = errno;
  if (bad) return fb_error_set(err, FB_ERR_IO, "%s: write failed: %s", path, strerror(e));
  return FB_OK;
}

/* Parsed content before the modal model is built. */
typedef struct fbPch {
  size_t nmode, cap_mode, nnode, cap_node;
  double *lambda; /* eigenvalues (nmode) */
  int *ids;       /* grid ids of the first mode (nnode) */
  double *phi;    /* shapes (nmode x nnode x 6), grown per mode */
  size_t cap_phi;
  double lam_tol; /* eigenvalue of the rigid-mode limit [rad^2/s^2]: -lam_tol is round-off */
} fbPch;

/* Largest magnitude of a shape value: beyond it the value is a typo, not a shape. */
#define FB_PCH_MAX_SHAPE 1e12

static int fb_pch_grow(void **p, size_t *cap, size_t need, size_t sz) {
  if (need <= *cap) return 1;
  size_t nc = *cap ? *cap : 64;
  while (nc < need)
    nc *= 2;
  void *q = realloc(*p, nc * sz);
  if (!q) return 0;
  *p = q;
  *cap = nc;
  return 1;
}

/* "file:line:col: key: expected WHAT, found 'TEXT'" (the rest of the line from col). */
static fbStatus fb_pch_bad(const char *path, int line, size_t col, const char *key,
                           const char *what, const char *s, fbError *err) {
  const char *t = s + col - 1;
  size_t n = strcspn(t, " \t\r\n");
  if (col == 1 || n == 0) n = strcspn(t, "\r\n");
  if (n == 0)
    return fb_error_set(err, FB_ERR_INPUT, "%s:%d:%zu: %s: expected %s, found the end of the line",
                        path, line, col, key, what);
  return fb_error_set(err, FB_ERR_INPUT, "%s:%d:%zu: %s: expected %s, found '%.*s'", path, line,
                      col, key, what, (int)(n > 72 ? 72 : n), t);
}

/* A grid line "ID G T1 T2 T3" (cont 0) or "-CONT- R1 R2 R3" (cont 1), each optionally
 * followed by the sequence number of columns 73-80; a located error otherwise. */
static fbStatus fb_pch_values(const char *s, const char *path, int line, int cont, int *id,
                              double v[3], fbError *err) {
  static const char *names[2][3] = {{"T1", "T2", "T3"}, {"R1", "R2", "R3"}};
  char key[48], what[48];
  size_t pos = 0, at, n = fb_text_token(s, &pos, &at);
  if (cont) {
    snprintf(key, sizeof key, "grid %d", *id);
    if (n != 6 || strncmp(s + at, "-CONT-", 6))
      return fb_pch_bad(path, line, at + 1, key, "'-CONT- R1 R2 R3'", s, err);
  } else {
    char *e;
    errno = 0;
    long g = strtol(s + at, &e, 10);
    if (n == 0 || e != s + at + n || errno || g < 1 || g > 999999999)
      return fb_pch_bad(path, line, at + 1, "grid line", "a grid id ('ID G T1 T2 T3')", s, err);
    *id = (int)g;
    snprintf(key, sizeof key, "grid %d", *id);
    n = fb_text_token(s, &pos, &at);
    if (n != 1 || s[at] != 'G')
      return fb_pch_bad(path, line, at + 1, key, "'G' (a grid point)", s, err);
  }
  for (int c = 0; c < 3; c++) {
    n = fb_text_token(s, &pos, &at);
    char *e;
    errno = 0;
    v[c] = n ? strtod(s + at, &e) : 0.0;
    int bad = n == 0 || e != s + at + n || errno == ERANGE || !isfinite(v[c]);
    if (bad || !(fabs(v[c]) <= FB_PCH_MAX_SHAPE)) {
      snprintf(what, sizeof what, bad ? "a real number (%s)" : "a shape value (%s) within +-%.0e",
               names[cont][c], FB_PCH_MAX_SHAPE);
      return fb_pch_bad(path, line, at + 1, key, what, s, err);
    }
  }
  n = fb_text_token(s, &pos, &at);
  size_t digits = strspn(s + at, "0123456789");
  if (n && (digits != n || fb_text_token(s, &pos, &at) != 0))
    return fb_pch_bad(path, line, at + 1, key, "the end of the line or a sequence number", s, err);
  return FB_OK;
}

/* An eigenvalue: above -lam_tol (a rigid mode's round-off), in ascending order. */
static fbStatus fb_pch_eigenvalue(const fbPch *p, const char *s, const char *path, int line,
                                  const char *key, double lam, fbError *err) {
  size_t col = (size_t)(strchr(s, '=') - s) + 2;
  col += strspn(s + col - 1, " \t");
  char what[128];
  if (lam < -p->lam_tol) {
    snprintf(what, sizeof what,
             "an eigenvalue >= %.4g (a rigid-body mode's round-off: |f| below %.3g Hz)",
             -p->lam_tol, sqrt(p->lam_tol) / FB_TWO_PI);
    return fb_pch_bad(path, line, col, key, what, s, err);
  }
  double prev = p->nmode ? p->lambda[p->nmode - 1] : -INFINITY;
  if (prev >= p->lam_tol && lam < prev * (1.0 - 1e-9)) {
    snprintf(what, sizeof what, "eigenvalues in ascending order (mode %zu: %.10E)", p->nmode, prev);
    return fb_pch_bad(path, line, col, key, what, s, err);
  }
  return FB_OK;
}

static fbStatus fb_pch_parse(FILE *fp, const char *path, fbPch *p, fbError *err) {
  char s[512];
  int line = 0, expect_cont = 0, id = 0;
  size_t k = 0; /* grid index within the current mode */
  char key[48];
  while (fgets(s, sizeof s, fp)) {
    line++;
    if (!strchr(s, '\n') && !feof(fp))
      return fb_error_set(err, FB_ERR_INPUT,
                          "%s:%d:1: punch: expected a line of at most %zu characters, found a "
                          "longer one",
                          path, line, sizeof s - 2);
    double v[3], lam;
    int mode;
    fbStatus st_lam;
    if (s[0] == '$') {
      snprintf(key, sizeof key, "grid %d", id);
      if (expect_cont) return fb_pch_bad(path, line, 1, key, "a -CONT- line", s, err);
      if (strncmp(s, "$EIGENVALUE", 11)) continue;
      snprintf(key, sizeof key, "mode %zu", p->nmode + 1);
      if (sscanf(s, "$EIGENVALUE = %lf MODE = %d", &lam, &mode) != 2 || mode != (int)p->nmode + 1 ||
          !isfinite(lam))
        return fb_pch_bad(path, line, 1, key, "'$EIGENVALUE = value MODE = next mode number'", s,
                          err);
      st_lam = fb_pch_eigenvalue(p, s, path, line, key, lam, err);
      if (st_lam != FB_OK) return st_lam;
      if (p->nmode > 0 && k != p->nnode)
        return fb_error_set(err, FB_ERR_INPUT,
                            "%s:%d:1: mode %zu: expected %zu grids as in mode 1, found %zu", path,
                            line, p->nmode, p->nnode, k);
      if (!fb_pch_grow((void **)&p->lambda, &p->cap_mode, p->nmode + 1, sizeof *p->lambda))
        return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
      p->lambda[p->nmode++] = lam;
      k = 0;
      continue;
    }
    if (p->nmode == 0)
      return fb_pch_bad(path, line, 1, "punch", "a $EIGENVALUE line before the shapes", s, err);
    fbStatus st = fb_pch_values(s, path, line, expect_cont, &id, v, err);
    if (st != FB_OK) return st;
    if (!expect_cont) {
      if (p->nmode == 1) {
        if (!fb_pch_grow((void **)&p->ids, &p->cap_node, p->nnode + 1, sizeof *p->ids))
          return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
        p->ids[p->nnode++] = id;
      } else if (k >= p->nnode || p->ids[k] != id) {
        snprintf(key, sizeof key, "mode %zu", p->nmode);
        return fb_pch_bad(path, line, 1, key, "the grids of mode 1 in the same order", s, err);
      }
    }
    size_t at = ((p->nmode - 1) * p->nnode + k) * 6 + (expect_cont ? 3 : 0);
    if (p->nmode == 1) at = k * 6 + (expect_cont ? 3 : 0); /* nnode still growing */
    if (!fb_pch_grow((void **)&p->phi, &p->cap_phi, at + 3, sizeof *p->phi))
      return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
    memcpy(&p->phi[at], v, sizeof v);
    if (expect_cont) k++;
    expect_cont = !expect_cont;
  }
  if (expect_cont)
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:1: grid %d: expected a -CONT- line, found the end of the file", path,
                        line + 1, id);
  if (p->nmode == 0)
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:1: punch: expected a $EIGENVALUE line, found the end of the file",
                        path, line + 1);
  if (p->nnode == 0)
    return fb_error_set(
        err, FB_ERR_INPUT,
        "%s:%d:1: mode 1: expected eigenvector grid lines, found the end of the file", path,
        line + 1);
  if (k != p->nnode)
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:1: mode %zu: expected %zu grids as in mode 1, found the end of the "
                        "file after %zu",
                        path, line + 1, p->nmode, p->nnode, k);
  return FB_OK;
}

fbStatus fb_punch_load(const char *path, double rigid_tol_hz, fbModal **out, fbError *err) {
  *out = NULL;
  size_t len = 0;
  char *text = fb_file_load(path, FB_READ_MAX_MODAL, "a punch file", &len, err);
  if (!text) return err->status;
  FILE *fp = fmemopen(text, len, "r");
  if (!fp) {
    free(text);
    return fb_error_set(err, FB_ERR_NOMEM, "%s: out of memory", path);
  }
  fbPch p;
  memset(&p, 0, sizeof p);
  p.lam_tol = pow(FB_TWO_PI * rigid_tol_hz, 2);
  fbStatus st = fb_pch_parse(fp, path, &p, err);
  fclose(fp);
  free(text);
  size_t nr = 0;
  double tol = pow(FB_TWO_PI * rigid_tol_hz, 2);
  while (st == FB_OK && nr < p.nmode && p.lambda[nr] < tol)
    nr++;
  fbModal *m = st == FB_OK ? fb_modal_alloc(nr, p.nmode - nr, p.nnode, err) : NULL;
  if (st == FB_OK && !m) st = err->status;
  if (st == FB_OK) {
    snprintf(m->method, sizeof m->method, "punch");
    for (size_t j = 0; j < p.nmode; j++) {
      double f = j < nr ? 0.0 : sqrt(fmax(p.lambda[j], 0.0)) / FB_TWO_PI;
      m->freq_hz[j] = f;
      m->zeta[j] = j < nr ? 0.0 : fb_modal_default_zeta(f);
    }
    memcpy(m->node_id, p.ids, p.nnode * sizeof *p.ids);
    memcpy(m->phi, p.phi, p.nmode * p.nnode * 6 * sizeof *p.phi);
    m->ortho_mass = m->ortho_stiff = m->rigid_coupling = NAN; /* unknown without the model */
  }
  free(p.lambda), free(p.ids), free(p.phi);
  if (st != FB_OK) return st;
  *out = m;
  return FB_OK;
}

fbStatus fb_modal_attach_model(fbModal *m, const fbFeModel *fe, int normalise, fbError *err) {
  long *gi = malloc((m->nnode + 1) * sizeof *gi);
  long *at = malloc((fe->ngrid + 1) * sizeof *at);
  double *x = malloc((fe->n + 1) * sizeof *x), *Mx = malloc((fe->n + 1) * sizeof *Mx);
  fbStatus st = (gi && at && x && Mx) ? FB_OK : fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  for (size_t g = 0; st == FB_OK && g < fe->ngrid; g++)
    at[g] = -1;
  for (size_t k = 0; st == FB_OK && k < m->nnode; k++) {
    gi[k] = fb_fe_grid_index(fe, m->node_id[k]);
    if (gi[k] < 0)
      st = fb_error_set(err, FB_ERR_INPUT, "modal node %d is not a grid of the model",
                        m->node_id[k]);
    else {
      memcpy(&m->xyz[3 * k], &fe->xyz[3 * (size_t)gi[k]], 3 * sizeof(double));
      at[gi[k]] = (long)k;
    }
  }
  if (st == FB_OK) m->mass = fe->mass, m->checksum = fe->checksum;
  for (size_t i = 0; st == FB_OK && normalise && i < fe->n; i++)
    if (at[fe->dof_grid[i]] < 0)
      st = fb_error_set(err, FB_ERR_INPUT, "mass normalisation needs the shape at grid %d",
                        fe->grid_id[fe->dof_grid[i]]);
  /* generalized mass phi^T M phi over the independent DOFs, shapes scaled to 1 */
  for (size_t j = 0; st == FB_OK && normalise && j < m->nrigid + m->nmode; j++) {
    for (size_t i = 0; i < fe->n; i++)
      x[i] = fb_modal_phi(m, j, (size_t)at[fe->dof_grid[i]], fe->dof_comp[i] - 1);
    double gm = 0;
    if (!fe->M) fb_fe_spmv(fe, 1, x, Mx);
    for (size_t i = 0; i < fe->n; i++) {
      if (fe->M) {
        Mx[i] = 0;
        for (size_t q = 0; q < fe->n; q++)
          Mx[i] += fe->M[i * fe->n + q] * x[q];
      }
      gm += x[i] * Mx[i];
    }
    if (!(gm > 0)) {
      st = fb_error_set(err, FB_ERR_NUMERIC, "mode %zu has no generalized mass", j + 1);
      break;
    }
    double s = 1.0 / sqrt(gm);
    for (size_t q = 0; q < 6 * m->nnode; q++)
      m->phi[j * m->nnode * 6 + q] *= s;
  }
  /* with every grid's shape the orthogonality residuals follow as for solved modes */
  size_t nt = m->nrigid + m->nmode;
  double *X = st == FB_OK && normalise ? malloc((fe->n * nt + 1) * sizeof *X) : NULL;
  double *lam = X ? malloc((nt + 1) * sizeof *lam) : NULL;
  if (st == FB_OK && normalise && !lam) st = fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  if (st == FB_OK && normalise) {
    for (size_t j = 0; j < nt; j++) {
      lam[j] = pow(FB_TWO_PI * m->freq_hz[j], 2);
      for (size_t i = 0; i < fe->n; i++)
        X[i * nt + j] = fb_modal_phi(m, j, (size_t)at[fe->dof_grid[i]], fe->dof_comp[i] - 1);
    }
    fb_modes_ortho(fe, X, nt, lam, m, err);
  }
  /* punched shapes are in each grid's CD frame (NASTRAN's global output frame): to basic */
  for (size_t j = 0; st == FB_OK && j < nt; j++)
    for (size_t k = 0; k < m->nnode; k++)
      fb_fe_grid_frame(fe, (size_t)gi[k], 0, &m->phi[(j * m->nnode + k) * 6]);
  free(X), free(lam);
  free(gi), free(at), free(x), free(Mx);
  return st;
}
