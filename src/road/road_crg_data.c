/* The OpenCRG reader, data part (ASAM OpenCRG 1.2, 3.4.7 road data): the header checked
 * against itself, the rows read (text: fixed fields of 10 or 20 characters, 8 or 4 to a
 * line, each row on a new line, '*' placeholders for NaN; binary: big-endian 4- or 8-byte
 * numbers filling 80-byte records, a row padded to whole records), checked against the
 * header (a size that disagrees is refused at the byte or line), and the grid built: the
 * reference line's slope integrated and its banking added, NaN cells filled and marked. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "road_crg_parse.h"

#define FR_CRG_MAX_V 1000.0   /* largest |v| of a long section [m] */
#define FR_CRG_MAX_SLOPE 10.0 /* largest |slope|, |banking| [-] */

/* The rows read: the channels used, and where each row starts. */
typedef struct frCrgRows {
  size_t n, cap, nz;
  int has_slope, has_bank, has_u; /* channels given */
  double *z;                      /* long sections (n nz) */
  double *slope; /* slope, banking, u per row (n each; NaN where the channel is absent) */
  double *bank;
  double *u;
  size_t *at; /* line or byte of each row (n) */
} frCrgRows;

static void fr_crg_rows_free(frCrgRows *r) {
  free(r->z), free(r->slope), free(r->bank), free(r->u), free(r->at);
  memset(r, 0, sizeof *r);
}

static frStatus fr_crg_row_store(const frCrgParse *p, frCrgRows *r, const double *row, size_t at,
                                 frError *err) {
  if (r->n == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 256;
    double *z = realloc(r->z, cap * r->nz * sizeof *z);
    if (z) r->z = z;
    double *s = realloc(r->slope, cap * sizeof *s);
    if (s) r->slope = s;
    double *b = realloc(r->bank, cap * sizeof *b);
    if (b) r->bank = b;
    double *u = realloc(r->u, cap * sizeof *u);
    if (u) r->u = u;
    size_t *a = realloc(r->at, cap * sizeof *a);
    if (a) r->at = a;
    if (!z || !s || !b || !u || !a)
      return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory (%zu rows)", p->path, cap);
    r->cap = cap;
  }
  size_t k = 0;
  r->slope[r->n] = r->bank[r->n] = r->u[r->n] = NAN;
  for (size_t c = 0; c < p->nch; c++) {
    int kind = p->ch[c].kind;
    if (kind == FR_CRGCH_Z) r->z[r->n * r->nz + k++] = row[c];
    if (kind == FR_CRGCH_SLOPE) r->slope[r->n] = row[c];
    if (kind == FR_CRGCH_BANK) r->bank[r->n] = row[c];
    if (kind == FR_CRGCH_U) r->u[r->n] = row[c];
  }
  r->at[r->n++] = at;
  return FR_OK;
}

/* One text field of w characters: a number, or NaN for a placeholder with '*'. */
static frStatus fr_crg_field(const frCrgParse *p, const char *s, int w, size_t line, size_t col,
                             double *out, frError *err) {
  char f[32];
  memcpy(f, s, (size_t)w);
  f[w] = '\0';
  char *t = f;
  while (*t == ' ')
    t++;
  size_t n = strlen(t);
  while (n > 0 && t[n - 1] == ' ')
    t[--n] = '\0';
  if (n > 0 && memchr(f, '*', (size_t)w)) return *out = NAN, FR_OK;
  if (fr_crg_number(t, out)) return FR_OK;
  for (size_t i = 0; i < n; i++)
    if ((unsigned char)t[i] < 32 || (unsigned char)t[i] > 126) t[i] = '?';
  return fr_error_set(err, FR_ERR_INPUT,
                      "%s:%zu:%zu: data: expected a number of %d characters or a "
                      "'*' placeholder, found '%s'",
                      p->path, line, col, w, t);
}

static int fr_crg_blank(const char *s, size_t n) {
  for (size_t i = 0; i < n; i++)
    if (s[i] != ' ' && s[i] != '\t') return 0;
  return 1;
}

/* The text rows (LRFI, LDFI): each row from a new line, wrapped after 80 characters. */
static frStatus fr_crg_text_rows(const frCrgParse *p, frCrgRows *r, double *row, frError *err) {
  int w = p->format == FR_CRG_LDFI ? 20 : 10;
  size_t per = (size_t)(80 / w), pos = p->data_at, line = p->data_line - 1, k = 0, first = 0;
  while (pos < p->size) {
    const char *s = p->buf + pos;
    size_t n = 0;
    while (pos + n < p->size && s[n] != '\n')
      n++;
    size_t len = n > 0 && s[n - 1] == '\r' ? n - 1 : n;
    pos += n + 1, line++;
    if (fr_crg_blank(s, len)) continue;
    if (k == 0) first = line;
    size_t want = p->nch - k < per ? p->nch - k : per;
    if (len < want * (size_t)w)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: data: expected %zu values of %d characters (%zu "
                          "characters), found %zu characters",
                          p->path, line, want, w, want * (size_t)w, len);
    if (!fr_crg_blank(s + want * (size_t)w, len - want * (size_t)w))
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:%zu: data: expected the end of the line after %zu "
                          "values of %d characters (%zu channels), found more",
                          p->path, line, want * (size_t)w + 1, want, w, p->nch);
    for (size_t j = 0; j < want; j++, k++) {
      frStatus st = fr_crg_field(p, s + j * (size_t)w, w, line, j * (size_t)w + 1, &row[k], err);
      if (st != FR_OK) return st;
    }
    if (k == p->nch) {
      frStatus st = fr_crg_row_store(p, r, row, first, err);
      if (st != FR_OK) return st;
      k = 0;
    }
  }
  if (k > 0)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: data: expected %zu values in the row from line %zu "
                        "(one per channel), found %zu before the end of the file",
                        p->path, line, p->nch, first, k);
  return FR_OK;
}

static double fr_crg_be(const unsigned char *b, int bytes) {
  uint64_t x = 0;
  for (int i = 0; i < bytes; i++)
    x = (x << 8) | b[i];
  if (bytes == 8) {
    double d;
    memcpy(&d, &x, sizeof d);
    return d;
  }
  uint32_t y = (uint32_t)x;
  float f;
  memcpy(&f, &y, sizeof f);
  return (double)f;
}

/* The binary rows (KRBI, KDBI): whole rows of 80-byte records, nothing after the last one. */
static frStatus fr_crg_binary_rows(const frCrgParse *p, frCrgRows *r, double *row, frError *err) {
  int w = p->format == FR_CRG_KDBI ? 8 : 4;
  size_t rowbytes = (p->nch * (size_t)w + 79) / 80 * 80, avail = p->size - p->data_at;
  size_t nrow = avail / rowbytes;
  if (avail % rowbytes)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: byte %zu: data: expected whole rows of %zu bytes (%zu "
                        "channels of %d bytes in 80-byte records), found %zu bytes after row %zu",
                        p->path, p->data_at + nrow * rowbytes, rowbytes, p->nch, w,
                        avail % rowbytes, nrow);
  for (size_t i = 0; i < nrow; i++) {
    const unsigned char *b = (const unsigned char *)p->buf + p->data_at + i * rowbytes;
    for (size_t c = 0; c < p->nch; c++)
      row[c] = fr_crg_be(b + c * (size_t)w, w);
    frStatus st = fr_crg_row_store(p, r, row, p->data_at + i * rowbytes, err);
    if (st != FR_OK) return st;
  }
  return FR_OK;
}

/* Where row i is, for a message: "path:LINE" or "path: byte N". */
static const char *fr_crg_where(const frCrgParse *p, const frCrgRows *r, size_t i, char *buf,
                                size_t n) {
  int binary = p->format == FR_CRG_KRBI || p->format == FR_CRG_KDBI;
  snprintf(buf, n, binary ? "%s: byte %zu" : "%s:%zu:1", p->path, r->at[i]);
  return buf;
}

static frStatus fr_crg_missing(const frCrgParse *p, const char *what, frError *err) {
  return fr_error_set(err, FR_ERR_INPUT, "%s:%zu:1: %s: expected the key in $ROAD_CRG, found none",
                      p->path, p->road_line, what);
}

/* The numbered long sections' v from LONG_SECTION_V_RIGHT and the increment (or the left
 * border). */
static frStatus fr_crg_numbered_v(frCrgParse *p, size_t nz, frError *err) {
  const frCrgKey *k = p->key;
  for (size_t c = 0; c < p->nch; c++) {
    frCrgChannel *ch = &p->ch[c];
    if (ch->kind != FR_CRGCH_Z || ch->index == 0) continue;
    if (!k[FR_CRGK_V_RIGHT].line) return fr_crg_missing(p, "LONG_SECTION_V_RIGHT", err);
    double inc = k[FR_CRGK_V_INC].value;
    if (!k[FR_CRGK_V_INC].line) {
      if (!k[FR_CRGK_V_LEFT].line || nz < 2)
        return fr_crg_missing(p, "LONG_SECTION_V_INCREMENT", err);
      inc = (k[FR_CRGK_V_LEFT].value - k[FR_CRGK_V_RIGHT].value) / (double)(nz - 1);
    }
    ch->v = k[FR_CRGK_V_RIGHT].value + (double)(ch->index - 1) * inc;
  }
  return FR_OK;
}

/* The long sections ascending in v, within range, and inside the borders the header states. */
static frStatus fr_crg_check_v(const frCrgParse *p, frError *err) {
  const frCrgKey *k = p->key;
  const frCrgChannel *prev = NULL, *first = NULL;
  for (size_t c = 0; c < p->nch; c++) {
    const frCrgChannel *ch = &p->ch[c];
    if (ch->kind != FR_CRGCH_Z) continue;
    if (!(fabs(ch->v) <= FR_CRG_MAX_V))
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: D:long section: expected v within +-%g m, "
                          "found %g",
                          p->path, ch->line, FR_CRG_MAX_V, ch->v);
    if (prev && !(ch->v > prev->v + 1e-9))
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: D:long section: expected v ascending (right "
                          "to left), found %g after %g (line %zu)",
                          p->path, ch->line, ch->v, prev->v, prev->line);
    if (!first) first = ch;
    prev = ch;
  }
  static const int border[2] = {FR_CRGK_V_RIGHT, FR_CRGK_V_LEFT};
  for (int s = 0; s < 2; s++) {
    const frCrgKey *b = &k[border[s]];
    double v = s ? prev->v : first->v;
    if (b->line && fabs(b->value - v) > 1e-6)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: %s: expected the %s long section's v = %g m "
                          "(line %zu), found %g",
                          p->path, b->line, fr_crg_key_name(border[s]),
                          s ? "leftmost" : "rightmost", v, s ? prev->line : first->line, b->value);
  }
  return FR_OK;
}

/* The header checked: its sections and keys, the long sections ascending in v and inside the
 * borders the header states, one slope, banking and u channel at most. */
static frStatus fr_crg_layout(frCrgParse *p, frCrgRows *r, frError *err) {
  const frCrgKey *k = p->key;
  if (!p->road_line)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:1:1: header: expected a $ROAD_CRG section, found none", p->path);
  if (!p->kd_line)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:1:1: header: expected a $KD_Definition section, found none", p->path);
  if (!k[FR_CRGK_INC].line) return fr_crg_missing(p, "REFERENCE_LINE_INCREMENT", err);
  if (!(k[FR_CRGK_INC].value >= 1e-6 && k[FR_CRGK_INC].value <= 1e4))
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: REFERENCE_LINE_INCREMENT: expected a value "
                        "in [1e-06, 10000] m, found %g",
                        p->path, k[FR_CRGK_INC].line, k[FR_CRGK_INC].value);
  size_t nz = 0, count[5] = {0};
  for (size_t c = 0; c < p->nch; c++) {
    int kind = p->ch[c].kind;
    nz += kind == FR_CRGCH_Z;
    if (kind != FR_CRGCH_Z && kind != FR_CRGCH_OTHER && ++count[kind] > 1)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: D: expected one channel of its kind, found "
                          "a second",
                          p->path, p->ch[c].line);
  }
  if (nz < 2)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: $KD_Definition: expected at least 2 long "
                        "sections (D:long section ...), found %zu",
                        p->path, p->kd_line, nz);
  frStatus st = fr_crg_numbered_v(p, nz, err);
  if (st != FR_OK) return st;
  if ((st = fr_crg_check_v(p, err)) != FR_OK) return st;
  r->nz = nz, r->has_slope = count[FR_CRGCH_SLOPE] > 0, r->has_bank = count[FR_CRGCH_BANK] > 0;
  r->has_u = count[FR_CRGCH_U] > 0;
  return FR_OK;
}

/* The rows against the header: their count against REFERENCE_LINE_END_U, values in range. */
static frStatus fr_crg_check_rows(const frCrgParse *p, const frCrgRows *r, frError *err) {
  const frCrgKey *k = p->key;
  double u0 = k[FR_CRGK_START_U].value, du = k[FR_CRGK_INC].value;
  char at[1100];
  if (r->n < 2)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: data: expected at least 2 rows (cross sections) of "
                        "data, found %zu",
                        p->path, p->data_line, r->n);
  if (k[FR_CRGK_END_U].line) {
    double m = (k[FR_CRGK_END_U].value - u0) / du;
    double tol = 1e-6 * (double)r->n + 1e-12 * (fabs(k[FR_CRGK_END_U].value) + fabs(u0)) / du;
    if (!(fabs(m - (double)(r->n - 1)) <= tol))
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: REFERENCE_LINE_END_U: expected %g m (%zu rows "
                          "of REFERENCE_LINE_INCREMENT %g m from %g m, as the data holds from line "
                          "%zu), found %g m (%.6g rows)",
                          p->path, k[FR_CRGK_END_U].line, u0 + (double)(r->n - 1) * du, r->n, du,
                          u0, p->data_line, k[FR_CRGK_END_U].value, m + 1.0);
  }
  if (!(fabs(u0) + (double)(r->n - 1) * du <= FR_CRG_MAX_UV))
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: data: expected u within +-%g m, found %zu rows of "
                        "%g m from %g m",
                        p->path, p->data_line, FR_CRG_MAX_UV, r->n, du, u0);
  for (size_t i = 0; i < r->n; i++) {
    for (size_t j = 0; j < r->nz; j++) {
      double z = r->z[i * r->nz + j];
      if (!isnan(z) && !(fabs(z) <= FR_CRG_MAX_Z))
        return fr_error_set(err, FR_ERR_INPUT,
                            "%s: data: expected elevations within +-%g m, found %g "
                            "in long section %zu of the row",
                            fr_crg_where(p, r, i, at, sizeof at), FR_CRG_MAX_Z, z, j + 1);
    }
    /* a slope holds between rows: the first row's is not used ("**unused**" or a NaN) */
    double q[2] = {i > 0 || !r->has_slope ? r->slope[i] : 0.0, r->bank[i]};
    int has[2] = {r->has_slope, r->has_bank};
    for (int c = 0; c < 2; c++)
      if (has[c] && !(fabs(q[c]) <= FR_CRG_MAX_SLOPE))
        return fr_error_set(err, FR_ERR_INPUT, "%s: data: expected a %s within +-%g, found %g",
                            fr_crg_where(p, r, i, at, sizeof at), c ? "banking" : "slope",
                            FR_CRG_MAX_SLOPE, q[c]);
    double want = u0 + (double)i * du;
    if (r->has_u && !(fabs(r->u[i] - want) <= 1e-3 * du))
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s: D:reference line u: expected u = %g m (row %zu "
                          "of REFERENCE_LINE_INCREMENT %g m), found %g",
                          fr_crg_where(p, r, i, at, sizeof at), want, i + 1, du, r->u[i]);
  }
  return FR_OK;
}

/* Slope and banking at row i from the channel or, where none, the header's start value held
 * (as the reference C library integrates); the slope of row i holds over (u_{i-1}, u_i). */
static void fr_crg_slope_bank(const frCrgParse *p, const frCrgRows *r, size_t i, double *s,
                              double *b) {
  *s = r->has_slope ? r->slope[i] : p->key[FR_CRGK_START_S].value;
  *b = r->has_bank ? r->bank[i] : p->key[FR_CRGK_START_B].value;
}

/* NaN cells of a cross section (nv) filled as the reference C library's default does: each
 * from its right neighbour (lower v), then the leading ones from their left neighbour; a
 * section of NaN only is 0. */
static void fr_crg_fill_nan(double *z, size_t nv) {
  for (size_t j = 1; j < nv; j++)
    if (isnan(z[j])) z[j] = z[j - 1];
  for (size_t j = nv - 1; j > 0; j--)
    if (isnan(z[j - 1]) && !isnan(z[j])) z[j - 1] = z[j];
  for (size_t j = 0; j < nv; j++)
    if (isnan(z[j])) z[j] = 0.0;
}

/* The grid: z = the cell + the reference line's elevation (its slope integrated from 0 at the
 * start) + banking v; a NaN cell marked and filled (fr_crg_fill_nan). */
static frStatus fr_crg_grid(const frCrgParse *p, const frCrgRows *r, frCrgGrid *g, frError *err) {
  size_t nu = r->n, nv = r->nz;
  g->nu = nu, g->nv = nv, g->u0 = p->key[FR_CRGK_START_U].value, g->du = p->key[FR_CRGK_INC].value;
  g->format = p->format, g->binary = p->format == FR_CRG_KRBI || p->format == FR_CRG_KDBI;
  g->v = malloc(nv * sizeof *g->v), g->z = malloc(nu * nv * sizeof *g->z);
  g->nan = calloc(nu * nv, 1), g->row_at = malloc(nu * sizeof *g->row_at);
  if (!g->v || !g->z || !g->nan || !g->row_at)
    return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory (%zu x %zu grid)", p->path, nu, nv);
  for (size_t c = 0, j = 0; c < p->nch; c++)
    if (p->ch[c].kind == FR_CRGCH_Z) g->v[j++] = p->ch[c].v;
  memcpy(g->row_at, r->at, nu * sizeof *r->at);
  double zref = 0.0;
  for (size_t i = 0; i < nu; i++) {
    double s, b;
    fr_crg_slope_bank(p, r, i, &s, &b);
    if (i > 0) zref += s * g->du;
    double *z = g->z + i * nv;
    memcpy(z, r->z + i * nv, nv * sizeof *z);
    for (size_t j = 0; j < nv; j++)
      g->nan[i * nv + j] = isnan(z[j]) != 0;
    fr_crg_fill_nan(z, nv);
    for (size_t j = 0; j < nv; j++) {
      z[j] += zref + b * g->v[j];
      if (!(fabs(z[j]) <= FR_CRG_MAX_Z)) { /* a written grid must read again */
        char at[1100];
        return fr_error_set(err, FR_ERR_INPUT,
                            "%s: data: expected elevations within +-%g m with "
                            "the reference line's slope and banking, found %g in long section %zu",
                            fr_crg_where(p, r, i, at, sizeof at), FR_CRG_MAX_Z, z[j], j + 1);
      }
    }
    if (!(fabs(zref) <= FR_CRG_MAX_Z))
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:1:1: data: expected the reference line's elevation within "
                          "+-%g m, found %g from its slope",
                          p->path, FR_CRG_MAX_Z, zref);
  }
  return FR_OK;
}

frStatus fr_crg_read_buffer(const char *name, const char *buf, size_t size, frCrgGrid *g,
                            frError *err) {
  memset(g, 0, sizeof *g);
  frCrgParse *p = calloc(1, sizeof *p);
  frCrgRows r;
  memset(&r, 0, sizeof r);
  double *row = NULL;
  if (!p) return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", name);
  p->path = name, p->buf = buf, p->size = size, p->format = FR_CRG_KRBI;
  frStatus st = fr_crg_header(p, err);
  if (st == FR_OK) st = fr_crg_layout(p, &r, err);
  if (st == FR_OK && !(row = malloc(p->nch * sizeof *row)))
    st = fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", name);
  if (st == FR_OK) {
    int binary = p->format == FR_CRG_KRBI || p->format == FR_CRG_KDBI;
    st = binary ? fr_crg_binary_rows(p, &r, row, err) : fr_crg_text_rows(p, &r, row, err);
  }
  if (st == FR_OK) st = fr_crg_check_rows(p, &r, err);
  if (st == FR_OK) st = fr_crg_grid(p, &r, g, err);
  free(row);
  fr_crg_rows_free(&r);
  free(p);
  if (st != FR_OK) fr_crg_free(g);
  return st;
}

frStatus fr_crg_read(const char *path, frCrgGrid *g, frError *err) {
  memset(g, 0, sizeof *g);
  struct stat sb;
  if (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode))
    return fr_error_set(err, FR_ERR_INPUT, "%s: expected a readable CRG file, found %s", path,
                        stat(path, &sb) != 0 ? "none" : "no regular file");
  if ((unsigned long long)sb.st_size > FR_CRG_MAX_BYTES)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: expected a CRG file of at most %zu MiB, found %lld "
                        "bytes",
                        path, FR_CRG_MAX_BYTES >> 20, (long long)sb.st_size);
  FILE *f = fopen(path, "rb");
  if (!f) return fr_error_set(err, FR_ERR_INPUT, "%s: cannot be opened", path);
  size_t size = (size_t)sb.st_size;
  char *buf = malloc(size + 1);
  if (!buf) {
    fclose(f);
    return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory (%zu bytes)", path, size);
  }
  size_t got = fread(buf, 1, size, f);
  fclose(f);
  buf[got] = '\0';
  frStatus st = fr_crg_read_buffer(path, buf, got, g, err);
  free(buf);
  return st;
}

void fr_crg_free(frCrgGrid *g) {
  if (!g) return;
  free(g->v), free(g->z), free(g->nan), free(g->row_at);
  memset(g, 0, sizeof *g);
}

size_t fr_crg_column(const frCrgGrid *g, double v, double *w) {
  size_t lo = 0, hi = g->nv - 1;
  if (!(v > g->v[0])) return *w = 0.0, 0;
  if (v >= g->v[hi]) return *w = 1.0, hi - 1;
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (g->v[mid] <= v)
      lo = mid;
    else
      hi = mid;
  }
  *w = (v - g->v[lo]) / (g->v[lo + 1] - g->v[lo]);
  return lo;
}

/* OpenCRG's bilinear interpolation in the cell (i, j) around (u, v). */
double fr_crg_eval(const frCrgGrid *g, double u, double v) {
  double t = (u - g->u0) / g->du, a = 0.0, b;
  size_t i = 0, nv = g->nv;
  if (t >= (double)(g->nu - 1))
    i = g->nu - 2, a = 1.0;
  else if (t > 0.0)
    i = (size_t)t, a = t - (double)i;
  size_t j = fr_crg_column(g, v, &b);
  const double *r0 = g->z + i * nv, *r1 = r0 + nv;
  return (1.0 - a) * ((1.0 - b) * r0[j] + b * r0[j + 1]) + a * ((1.0 - b) * r1[j] + b * r1[j + 1]);
}
