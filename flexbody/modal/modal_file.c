/* The .fbm modal file: a line-oriented text format (see the README's "Modal file (.fbm)"),
 * written atomically (temporary name, then rename) with %.17g so values round-trip, and read
 * back with line-numbered errors for bad or truncated files. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/modal.h"
#include "modes_internal.h"

#define FB_FBM_VERSION 1      /* a file without descriptions (readers of version 1 take it) */
#define FB_FBM_VERSION_DESC 2 /* with the optional descriptions section */

static void fb_fbm_body(FILE *fp, const fbModal *m) {
  size_t nt = m->nrigid + m->nmode;
  int described = 0;
  for (size_t j = 0; j < nt; j++)
    described |= m->desc[j][0] != '\0';
  fprintf(fp, "FBM %d\n", described ? FB_FBM_VERSION_DESC : FB_FBM_VERSION);
  fprintf(fp, "# flexride modal model: mass-normalised shapes, T1 T2 T3 [m/sqrt(kg)] "
              "R1 R2 R3 [rad/sqrt(kg m^2)]\n");
  fprintf(fp, "method %s\n", m->method[0] ? m->method : "unknown");
  fprintf(fp, "source_checksum %016" PRIx64 "\n", m->checksum);
  fprintf(fp, "nrigid %zu\nnmode %zu\n", m->nrigid, m->nmode);
  if (m->nresidual) fprintf(fp, "nresidual %zu\n", m->nresidual);
  fprintf(fp, "nnode %zu\n", m->nnode);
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
  if (described) fprintf(fp, "descriptions\n");
  for (size_t j = 0; described && j < nt; j++)
    fprintf(fp, "%zu %s\n", j + 1, m->desc[j]);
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
  int bad = ferror(fp), e = errno;
  if (fclose(fp) != 0 && !bad) bad = 1, e = errno;
  if (bad) {
    remove(tmp);
    return fb_error_set(err, FB_ERR_IO, "%s: write failed: %s", path, strerror(e));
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
  int version; /* the file's FBM version */
  char buf[1024];
} fbFbmReader;

static int fb_fbm_next(fbFbmReader *r) {
  while (fgets(r->buf, sizeof r->buf, r->fp)) {
    r->line++;
    if (!strchr(r->buf, '\n') && !feof(r->fp)) { /* too long: the rest of it is skipped */
      int c, comment = r->buf[0] == '#';
      while ((c = fgetc(r->fp)) != EOF && c != '\n') {
      }
      if (comment) continue;
      snprintf(r->buf, sizeof r->buf, "a line longer than %zu characters\n", sizeof r->buf - 2);
    }
    if (r->buf[0] == '#' || r->buf[0] == '\n') continue;
    return 1;
  }
  r->line++;
  r->buf[0] = '\0';
  return 0;
}

/* "file:line:col: key: expected WHAT, found ..." at column col of the current line (the
 * token there; col 0: the whole line, as column 1; or the end of the line or file). */
static fbStatus fb_fbm_fail(const fbFbmReader *r, size_t col, const char *key, const char *what,
                            fbError *err) {
  const char *t = r->buf + (col ? col - 1 : 0);
  size_t n = col == 0 ? strcspn(t, "\r\n") : strcspn(t, " \t\r\n");
  if (col == 0) col = 1;
  if (n == 0)
    return fb_error_set(err, FB_ERR_INPUT, "%s:%d:%zu: %s: expected %s, found the end of the %s",
                        r->path, r->line, col, key, what, r->buf[0] ? "line" : "file");
  return fb_error_set(err, FB_ERR_INPUT, "%s:%d:%zu: %s: expected %s, found '%.*s'", r->path,
                      r->line, col, key, what, (int)(n > 60 ? 60 : n), t);
}

/* n numbers from *pos, then the end of the line: 0, or the column of the first bad field (its
 * index in *bad). NaN is allowed only where nan_ok. */
static size_t fb_fbm_numbers(const char *s, size_t pos, int n, double *v, int nan_ok, int *bad) {
  size_t at;
  for (int i = 0; i < n; i++) {
    size_t len = fb_text_token(s, &pos, &at);
    char *e;
    errno = 0;
    v[i] = len ? strtod(s + at, &e) : 0.0;
    if (!len || e != s + at + len || errno == ERANGE || !(nan_ok || isfinite(v[i]))) {
      *bad = i;
      return at + 1;
    }
  }
  *bad = n;
  return fb_text_token(s, &pos, &at) ? at + 1 : 0;
}

/* Whether the current line starts with key and a blank. */
static int fb_fbm_is(const fbFbmReader *r, const char *key) {
  size_t kl = strlen(key);
  return !strncmp(r->buf, key, kl) && (r->buf[kl] == ' ' || r->buf[kl] == '\t');
}

/* "key v1 v2 ... vn" with n numbers on the current line (next: on the next line). */
static fbStatus fb_fbm_key_at(fbFbmReader *r, int next, const char *key, int n, int nan_ok,
                              double *v, fbError *err) {
  char what[96];
  snprintf(what, sizeof what, "'%s' and %d number%s", key, n, n > 1 ? "s" : "");
  size_t kl = strlen(key);
  if ((next && !fb_fbm_next(r)) || !fb_fbm_is(r, key)) return fb_fbm_fail(r, 0, key, what, err);
  int bad;
  size_t col = fb_fbm_numbers(r->buf, kl, n, v, nan_ok, &bad);
  if (col) return fb_fbm_fail(r, col, key, bad < n ? "a number" : "the end of the line", err);
  return FB_OK;
}

static fbStatus fb_fbm_key(fbFbmReader *r, const char *key, int n, int nan_ok, double *v,
                           fbError *err) {
  return fb_fbm_key_at(r, 1, key, n, nan_ok, v, err);
}

/* Whether the current line is the word w alone. */
static int fb_fbm_is_word(const fbFbmReader *r, const char *w) {
  size_t n = strlen(w);
  return !strncmp(r->buf, w, n) && strspn(r->buf + n, " \t\r\n") == strlen(r->buf + n);
}

static fbStatus fb_fbm_word_at(fbFbmReader *r, int next, const char *w, fbError *err) {
  char what[64];
  snprintf(what, sizeof what, "'%s'", w);
  if ((next && !fb_fbm_next(r)) || !fb_fbm_is_word(r, w)) return fb_fbm_fail(r, 0, w, what, err);
  return FB_OK;
}

static fbStatus fb_fbm_word(fbFbmReader *r, const char *w, fbError *err) {
  return fb_fbm_word_at(r, 1, w, err);
}

/* The optional section "descriptions" (version 2): per mode "j TEXT" (printable, 1 to
 * FB_MODAL_DESC_MAX - 1 characters), then the word "nodes". */
static fbStatus fb_fbm_descriptions(fbFbmReader *r, fbModal *m, fbError *err) {
  if (!fb_fbm_next(r) || r->version < FB_FBM_VERSION_DESC || !fb_fbm_is_word(r, "descriptions"))
    return fb_fbm_word_at(r, 0, "nodes", err);
  for (size_t j = 0; j < m->nrigid + m->nmode; j++) {
    char key[64], what[96];
    snprintf(key, sizeof key, "description of mode %zu", j + 1);
    snprintf(what, sizeof what, "'%zu TEXT' (1 to %d printable characters)", j + 1,
             FB_MODAL_DESC_MAX - 1);
    if (!fb_fbm_next(r)) return fb_fbm_fail(r, 0, key, what, err);
    size_t pos = 0, at, len = fb_text_token(r->buf, &pos, &at);
    char *e;
    errno = 0;
    unsigned long long idx = len ? strtoull(r->buf + at, &e, 10) : 0;
    if (!len || e != r->buf + at + len || errno || idx != j + 1 || r->buf[at] == '-')
      return fb_fbm_fail(r, at + 1, key, what, err);
    const char *t = r->buf + pos + strspn(r->buf + pos, " \t");
    size_t n = strcspn(t, "\r\n");
    while (n > 0 && (t[n - 1] == ' ' || t[n - 1] == '\t'))
      n--;
    int ok = n > 0 && n < FB_MODAL_DESC_MAX;
    for (size_t c = 0; ok && c < n; c++)
      ok = t[c] >= 0x20 && t[c] < 0x7f;
    if (!ok) return fb_fbm_fail(r, (size_t)(t - r->buf) + 1, key, what, err);
    memcpy(m->desc[j], t, n);
    m->desc[j][n] = '\0';
  }
  return fb_fbm_word(r, "nodes", err);
}

/* A count 0..1e7 after its key (next: on the next line, else on the current one). */
static fbStatus fb_fbm_count_at(fbFbmReader *r, int next, const char *key, size_t *n,
                                fbError *err) {
  double v;
  fbStatus st = fb_fbm_key_at(r, next, key, 1, 0, &v, err);
  if (st) return st;
  if (!(v >= 0 && v <= 1e7) || v != (double)(size_t)v)
    return fb_fbm_fail(r, strlen(key) + 2, key, "a count 0..1e7", err);
  *n = (size_t)v;
  return FB_OK;
}

static fbStatus fb_fbm_count(fbFbmReader *r, const char *key, size_t *n, fbError *err) {
  return fb_fbm_count_at(r, 1, key, n, err);
}

static fbStatus fb_fbm_header(fbFbmReader *r, fbModal *h, fbError *err) {
  double ver;
  if (!fb_fbm_next(r) || strncmp(r->buf, "FBM ", 4))
    return fb_fbm_fail(r, 0, "FBM", "'FBM 1' (a flexride modal file)", err);
  int bad;
  size_t col = fb_fbm_numbers(r->buf, 3, 1, &ver, 0, &bad);
  if (col || (ver != FB_FBM_VERSION && ver != FB_FBM_VERSION_DESC))
    return fb_fbm_fail(r, col ? col : 5, "FBM", "version 1 or 2", err);
  r->version = (int)ver;
  char meth[16];
  size_t pos = 0, at, len;
  if (!fb_fbm_next(r) || strncmp(r->buf, "method ", 7) ||
      (pos = 6, len = fb_text_token(r->buf, &pos, &at)) == 0 || len >= sizeof meth)
    return fb_fbm_fail(r, 0, "method", "'method NAME'", err);
  snprintf(meth, sizeof meth, "%.*s", (int)len, r->buf + at);
  if (fb_text_token(r->buf, &pos, &at))
    return fb_fbm_fail(r, at + 1, "method", "the end of the line", err);
  snprintf(h->method, sizeof h->method, "%s", meth);
  if (!fb_fbm_next(r) || strncmp(r->buf, "source_checksum ", 16))
    return fb_fbm_fail(r, 0, "source_checksum", "'source_checksum HEX'", err);
  pos = 15;
  len = fb_text_token(r->buf, &pos, &at);
  char *e;
  errno = 0;
  h->checksum = len ? (uint64_t)strtoull(r->buf + at, &e, 16) : 0;
  if (!len || len > 16 || e != r->buf + at + len || errno || r->buf[at] == '-' || r->buf[at] == '+')
    return fb_fbm_fail(r, at + 1, "source_checksum", "16 hex digits", err);
  fbStatus st = fb_fbm_count(r, "nrigid", &h->nrigid, err);
  if (!st && h->nrigid > 6)
    st = fb_fbm_fail(r, 8, "nrigid", "a count 0..6 (rigid-body modes)", err);
  if (!st) st = fb_fbm_count(r, "nmode", &h->nmode, err);
  /* optional: the last nresidual of the elastic modes are residual modes */
  if (!st && !fb_fbm_next(r)) st = fb_fbm_fail(r, 0, "nnode", "'nnode' and 1 number", err);
  if (!st && fb_fbm_is(r, "nresidual")) {
    st = fb_fbm_count_at(r, 0, "nresidual", &h->nresidual, err);
    if (!st && h->nresidual > h->nmode)
      st = fb_fbm_fail(r, 11, "nresidual", "a count no larger than nmode", err);
    if (!st) st = fb_fbm_count(r, "nnode", &h->nnode, err);
  } else if (!st) {
    st = fb_fbm_count_at(r, 0, "nnode", &h->nnode, err);
  }
  return st;
}

/* Fields of a data line: n numbers, the first (and, for shapes, the second) an index that
 * must equal want[0] (want[1]); the rest as check_nonneg asks. */
static fbStatus fb_fbm_record(fbFbmReader *r, const char *key, const char *what, int n,
                              const double *want, int nwant, int nonneg, double *v, fbError *err) {
  if (!fb_fbm_next(r)) return fb_fbm_fail(r, 0, key, what, err);
  int bad;
  size_t col = fb_fbm_numbers(r->buf, 0, n, v, 0, &bad);
  if (col) return fb_fbm_fail(r, col, key, bad < n ? what : "the end of the line", err);
  size_t pos = 0, at = 0;
  for (int i = 0; i < n; i++) {
    fb_text_token(r->buf, &pos, &at);
    if ((i < nwant && v[i] != want[i]) || (i >= nwant && nonneg && !(v[i] >= 0)))
      return fb_fbm_fail(r, at + 1, key, what, err);
  }
  return FB_OK;
}

/* Mass properties, quality figures, frequencies, nodes and shapes into m. */
static fbStatus fb_fbm_data(fbFbmReader *r, fbModal *m, fbError *err) {
  double v[9];
  char key[64], what[96];
  fbStatus st = fb_fbm_key(r, "mass", 1, 0, &m->mass.mass, err);
  if (!st && !(m->mass.mass > 0)) st = fb_fbm_fail(r, 6, "mass", "a mass > 0 [kg]", err);
  if (!st) st = fb_fbm_key(r, "cg", 3, 0, m->mass.cg, err);
  if (!st) st = fb_fbm_key(r, "inertia", 9, 0, v, err);
  for (int p = 0; !st && p < 9; p++)
    m->mass.I_cg[p / 3][p % 3] = v[p];
  const char *why = st ? NULL : fb_inertia_check((const double(*)[3])m->mass.I_cg, 1e-9);
  if (why) st = fb_fbm_fail(r, 9, "inertia", why, err);
  /* NaN where not known (a partial punch; rigid coupling of a constrained model) */
  static const char *const q[3] = {"ortho_mass", "ortho_stiff", "rigid_coupling"};
  double *qv[3] = {&m->ortho_mass, &m->ortho_stiff, &m->rigid_coupling};
  for (int k = 0; !st && k < 3; k++) {
    st = fb_fbm_key(r, q[k], 1, 1, qv[k], err);
    if (!st && !isnan(*qv[k]) && !(*qv[k] >= 0 && isfinite(*qv[k])))
      st = fb_fbm_fail(r, strlen(q[k]) + 2, q[k], "a residual >= 0 or nan", err);
  }
  if (!st) st = fb_fbm_word(r, "modes", err);
  size_t nt = m->nrigid + m->nmode;
  for (size_t j = 0; !st && j < nt; j++) {
    double want = (double)(j + 1);
    snprintf(key, sizeof key, "mode %zu", j + 1);
    snprintf(what, sizeof what, "'%zu freq_hz zeta' (freq_hz, zeta >= 0)", j + 1);
    st = fb_fbm_record(r, key, what, 3, &want, 1, 1, v, err);
    if (!st) m->freq_hz[j] = v[1], m->zeta[j] = v[2];
  }
  if (!st) st = fb_fbm_descriptions(r, m, err);
  for (size_t k = 0; !st && k < m->nnode; k++) {
    snprintf(key, sizeof key, "node %zu of %zu", k + 1, m->nnode);
    st = fb_fbm_record(r, key, "'node_id x y z' (a grid id)", 4, NULL, 0, 0, v, err);
    if (!st && !(v[0] >= 1 && v[0] <= 999999999 && v[0] == (double)(int)v[0]))
      st = fb_fbm_fail(r, 1, key, "'node_id x y z' (a grid id)", err);
    if (!st) {
      m->node_id[k] = (int)v[0];
      memcpy(&m->xyz[3 * k], &v[1], 3 * sizeof(double));
    }
  }
  if (!st) st = fb_fbm_word(r, "shapes", err);
  for (size_t j = 0; !st && j < nt; j++)
    for (size_t k = 0; !st && k < m->nnode; k++) {
      double want[2] = {(double)(j + 1), (double)m->node_id[k]};
      snprintf(key, sizeof key, "shape of mode %zu at node %d", j + 1, m->node_id[k]);
      snprintf(what, sizeof what, "'%zu %d T1 T2 T3 R1 R2 R3' (mode and node order)", j + 1,
               m->node_id[k]);
      st = fb_fbm_record(r, key, what, 8, want, 2, 0, v, err);
      if (!st) memcpy(&m->phi[(j * m->nnode + k) * 6], &v[2], 6 * sizeof(double));
    }
  if (!st) st = fb_fbm_word(r, "end", err);
  return st;
}

/* The counts of the header against the bytes left after it (left): each mode line takes at
 * least 6 bytes ("1 0 0"), each node line 8 ("1 0 0 0"), each shape line 16 ("1 1" and six
 * values), so no declared size allocates more than the file can fill. */
static fbStatus fb_fbm_fits(const fbFbmReader *r, const fbModal *h, size_t left, fbError *err) {
  size_t nt = h->nrigid + h->nmode; /* each count <= 1e7: no overflow below */
  size_t need = 6 * nt + 8 * h->nnode + 16 * nt * h->nnode;
  if (need <= left) return FB_OK;
  return fb_error_set(err, FB_ERR_INPUT,
                      "%s:%d:1: nnode: expected no more modes and nodes than the file holds "
                      "(%zu modes x %zu nodes take at least %zu bytes), found %zu bytes after "
                      "the header",
                      r->path, r->line, nt, h->nnode, need, left);
}

fbStatus fb_modal_file_load(const char *path, fbModal **out, fbError *err) {
  FB_ASSERT(path && out);
  *out = NULL;
  size_t len = 0;
  char *text = fb_file_load(path, FB_READ_MAX_MODAL, "a modal file", &len, err);
  if (!text) return err->status;
  fbFbmReader r = {NULL, path, 0, 0, ""};
  r.fp = fmemopen(text, len, "r");
  if (!r.fp) {
    free(text);
    return fb_error_set(err, FB_ERR_NOMEM, "%s: out of memory", path);
  }
  fbModal h;
  memset(&h, 0, sizeof h);
  fbStatus st = fb_fbm_header(&r, &h, err);
  long at = ftell(r.fp);
  if (!st) st = fb_fbm_fits(&r, &h, at < 0 ? 0 : len - (size_t)at, err);
  fbModal *m = NULL;
  if (!st && !(m = fb_modal_alloc(h.nrigid, h.nmode, h.nnode, err))) st = err->status;
  if (!st) {
    m->checksum = h.checksum;
    m->nresidual = h.nresidual;
    memcpy(m->method, h.method, sizeof m->method);
    st = fb_fbm_data(&r, m, err);
  }
  fclose(r.fp);
  free(text);
  if (st) {
    fb_modal_free(m);
    return st;
  }
  *out = m;
  return FB_OK;
}
