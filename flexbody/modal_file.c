/* The .fbm modal file: a line-oriented text format (see the README's "Modal file (.fbm)"),
 * written atomically (temporary name, then rename) with %.17g so values round-trip, and read
 * back with line-numbered errors for bad or truncated files. */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/modal.h"

#define FB_FBM_VERSION 1

static void fb_fbm_body(FILE *fp, const fbModal *m) {
  size_t nt = m->nrigid + m->nmode;
  fprintf(fp, "FBM %d\n", FB_FBM_VERSION);
  fprintf(fp, "# flexride modal model: mass-normalised shapes, T1 T2 T3 [m/sqrt(kg)] "
              "R1 R2 R3 [rad/sqrt(kg m^2)]\n");
  fprintf(fp, "method %s\n", m->method[0] ? m->method : "unknown");
  fprintf(fp, "source_checksum %016" PRIx64 "\n", m->checksum);
  fprintf(fp, "nrigid %zu\nnmode %zu\nnnode %zu\n", m->nrigid, m->nmode, m->nnode);
  fprintf(fp, "mass %.17g\n", m->mass.mass);
  fprintf(fp, "cg %.17g %.17g %.17g\n", m->mass.cg[0], m->mass.cg[1], m->mass.cg[2]);
  fprintf(fp, "inertia");
  for (int p = 0; p < 3; p++)
    for (int q = 0; q < 3; q++)
      fprintf(fp, " %.17g", m->mass.I_cg[p][q]);
  fprintf(fp, "\northo_mass %.17g\northo_stiff %.17g\nrigid_coupling %.17g\n", m->ortho_mass,
          m->ortho_stiff, m->rigid_coupling);
  fprintf(fp, "modes\n");
  for (size_t j = 0; j < nt; j++)
    fprintf(fp, "%zu %.17g %.17g\n", j + 1, m->freq_hz[j], m->zeta[j]);
  fprintf(fp, "nodes\n");
  for (size_t k = 0; k < m->nnode; k++)
    fprintf(fp, "%d %.17g %.17g %.17g\n", m->node_id[k], m->xyz[3 * k], m->xyz[3 * k + 1],
            m->xyz[3 * k + 2]);
  fprintf(fp, "shapes\n");
  for (size_t j = 0; j < nt; j++)
    for (size_t k = 0; k < m->nnode; k++) {
      const double *p = &m->phi[(j * m->nnode + k) * 6];
      fprintf(fp, "%zu %d %.17g %.17g %.17g %.17g %.17g %.17g\n", j + 1, m->node_id[k], p[0], p[1],
              p[2], p[3], p[4], p[5]);
    }
  fprintf(fp, "end\n");
}

fbStatus fb_modal_file_write(const char *path, const fbModal *m, fbError *err) {
  char tmp[4096];
  if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp)
    return fb_error_set(err, FB_ERR_IO, "%s: path too long", path);
  FILE *fp = fopen(tmp, "w");
  if (!fp) return fb_error_set(err, FB_ERR_IO, "%s: cannot write: %s", tmp, strerror(errno));
  fb_fbm_body(fp, m);
  int bad = ferror(fp);
  if (fclose(fp) != 0 || bad) {
    remove(tmp);
    return fb_error_set(err, FB_ERR_IO, "%s: write failed", path);
  }
  if (rename(tmp, path) != 0) {
    remove(tmp);
    return fb_error_set(err, FB_ERR_IO, "%s: cannot rename: %s", path, strerror(errno));
  }
  return FB_OK;
}

/* ---- reader ---- */

typedef struct fbFbmReader {
  FILE *fp;
  const char *path;
  int line;
  char buf[1024];
} fbFbmReader;

static int fb_fbm_next(fbFbmReader *r) {
  while (fgets(r->buf, sizeof r->buf, r->fp)) {
    r->line++;
    if (r->buf[0] == '#' || r->buf[0] == '\n') continue;
    return 1;
  }
  r->line++;
  r->buf[0] = '\0';
  return 0;
}

static fbStatus fb_fbm_fail(fbFbmReader *r, const char *expected, fbError *err) {
  size_t n = strcspn(r->buf, "\r\n");
  return fb_error_set(err, FB_ERR_INPUT, "%s:%d: expected %s, found %s%.*s%s", r->path, r->line,
                      expected, r->buf[0] ? "'" : "", (int)(n > 60 ? 60 : n), r->buf,
                      r->buf[0] ? "'" : "the end of the file");
}

/* "key v1 v2 ... vn" with n doubles. */
static fbStatus fb_fbm_key(fbFbmReader *r, const char *key, int n, double *v, fbError *err) {
  char what[96];
  snprintf(what, sizeof what, "'%s' and %d number%s", key, n, n > 1 ? "s" : "");
  if (!fb_fbm_next(r)) return fb_fbm_fail(r, what, err);
  size_t kl = strlen(key);
  if (strncmp(r->buf, key, kl) || (r->buf[kl] != ' ' && r->buf[kl] != '\t'))
    return fb_fbm_fail(r, what, err);
  char *p = r->buf + kl, *e;
  for (int i = 0; i < n; i++) {
    errno = 0;
    v[i] = strtod(p, &e);
    if (e == p || errno == ERANGE) return fb_fbm_fail(r, what, err);
    p = e;
  }
  while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
    p++;
  if (*p) return fb_fbm_fail(r, what, err);
  return FB_OK;
}

static fbStatus fb_fbm_word(fbFbmReader *r, const char *w, fbError *err) {
  char what[64];
  snprintf(what, sizeof what, "'%s'", w);
  if (!fb_fbm_next(r) || strncmp(r->buf, w, strlen(w)) || r->buf[strlen(w)] != '\n')
    return fb_fbm_fail(r, what, err);
  return FB_OK;
}

static fbStatus fb_fbm_header(fbFbmReader *r, fbModal *h, fbError *err) {
  int ver = 0;
  if (!fb_fbm_next(r) || sscanf(r->buf, "FBM %d", &ver) != 1)
    return fb_fbm_fail(r, "'FBM 1' (a flexride modal file)", err);
  if (ver != FB_FBM_VERSION) return fb_fbm_fail(r, "version 1", err);
  char meth[16];
  if (!fb_fbm_next(r) || sscanf(r->buf, "method %15s", meth) != 1)
    return fb_fbm_fail(r, "'method NAME'", err);
  snprintf(h->method, sizeof h->method, "%s", meth);
  if (!fb_fbm_next(r) || sscanf(r->buf, "source_checksum %" SCNx64, &h->checksum) != 1)
    return fb_fbm_fail(r, "'source_checksum HEX'", err);
  double v[9];
  const char *keys[3] = {"nrigid", "nmode", "nnode"};
  size_t *dst[3] = {&h->nrigid, &h->nmode, &h->nnode};
  for (int k = 0; k < 3; k++) {
    fbStatus st = fb_fbm_key(r, keys[k], 1, v, err);
    if (st) return st;
    if (!(v[0] >= 0 && v[0] <= 1e7) || v[0] != (double)(size_t)v[0])
      return fb_fbm_fail(r, "a count 0..1e7", err);
    *dst[k] = (size_t)v[0];
  }
  return FB_OK;
}

/* Mass properties, quality figures, frequencies, nodes and shapes into m. */
static fbStatus fb_fbm_data(fbFbmReader *r, fbModal *m, fbError *err) {
  double v[9];
  fbStatus st = fb_fbm_key(r, "mass", 1, &m->mass.mass, err);
  if (!st) st = fb_fbm_key(r, "cg", 3, m->mass.cg, err);
  if (!st) st = fb_fbm_key(r, "inertia", 9, v, err);
  for (int p = 0; !st && p < 9; p++)
    m->mass.I_cg[p / 3][p % 3] = v[p];
  if (!st) st = fb_fbm_key(r, "ortho_mass", 1, &m->ortho_mass, err);
  if (!st) st = fb_fbm_key(r, "ortho_stiff", 1, &m->ortho_stiff, err);
  if (!st) st = fb_fbm_key(r, "rigid_coupling", 1, &m->rigid_coupling, err);
  if (!st) st = fb_fbm_word(r, "modes", err);
  size_t nt = m->nrigid + m->nmode;
  for (size_t j = 0; !st && j < nt; j++) {
    size_t idx;
    int n = 0;
    if (!fb_fbm_next(r) ||
        sscanf(r->buf, "%zu %lf %lf %n", &idx, &m->freq_hz[j], &m->zeta[j], &n) != 3 ||
        idx != j + 1 || r->buf[n] || !(m->freq_hz[j] >= 0) || !(m->zeta[j] >= 0))
      st = fb_fbm_fail(r, "'mode freq_hz zeta' for the next mode", err);
  }
  if (!st) st = fb_fbm_word(r, "nodes", err);
  for (size_t k = 0; !st && k < m->nnode; k++) {
    int n = 0;
    double *x = &m->xyz[3 * k];
    if (!fb_fbm_next(r) ||
        sscanf(r->buf, "%d %lf %lf %lf %n", &m->node_id[k], &x[0], &x[1], &x[2], &n) != 4 ||
        r->buf[n])
      st = fb_fbm_fail(r, "'node_id x y z'", err);
  }
  if (!st) st = fb_fbm_word(r, "shapes", err);
  for (size_t j = 0; !st && j < nt; j++)
    for (size_t k = 0; !st && k < m->nnode; k++) {
      size_t mj;
      int id, n = 0;
      double *p = &m->phi[(j * m->nnode + k) * 6];
      if (!fb_fbm_next(r) ||
          sscanf(r->buf, "%zu %d %lf %lf %lf %lf %lf %lf %n", &mj, &id, &p[0], &p[1], &p[2], &p[3],
                 &p[4], &p[5], &n) != 8 ||
          mj != j + 1 || id != m->node_id[k] || r->buf[n])
        st = fb_fbm_fail(r, "'mode node T1 T2 T3 R1 R2 R3' in mode and node order", err);
    }
  if (!st) st = fb_fbm_word(r, "end", err);
  return st;
}

fbStatus fb_modal_file_read(const char *path, fbModal **out, fbError *err) {
  FB_ASSERT(path && out);
  *out = NULL;
  fbFbmReader r = {NULL, path, 0, ""};
  r.fp = fopen(path, "r");
  if (!r.fp) return fb_error_set(err, FB_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  fbModal h;
  memset(&h, 0, sizeof h);
  fbStatus st = fb_fbm_header(&r, &h, err);
  fbModal *m = NULL;
  if (!st && !(m = fb_modal_alloc(h.nrigid, h.nmode, h.nnode, err))) st = err->status;
  if (!st) {
    m->checksum = h.checksum;
    memcpy(m->method, h.method, sizeof m->method);
    st = fb_fbm_data(&r, m, err);
  }
  fclose(r.fp);
  if (st) {
    fb_modal_free(m);
    return st;
  }
  *out = m;
  return FB_OK;
}
