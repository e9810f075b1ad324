/* Cross-machine regression of output files by their numbers, not their bytes: a golden copy of
 * a CSV or JSON output (made by `make`) is compared with a new output (`check`) number by number
 * within a relative tolerance, the worst difference printed with its file, row and column (or
 * JSON path).
 *   golden_numbers make GOLDEN FILE          write the golden copy of FILE
 *   golden_numbers check GOLDEN FILE RTOL [KEY=SCALE | RATIO/BASE=F]...
 *                                           compare FILE with it; exit 1 beyond RTOL
 * A number a passes against its golden g when |a - g| <= RTOL max(|a|, |g|, S): S is the scale
 * of its group, the largest magnitude in the golden file of the numbers of the same unit (CSV:
 * the columns whose header names the same `[unit]`, a column without one its own group; JSON:
 * the values of the same key, or the value of the key `KEY_limit` beside it where that is
 * larger: a check value is read against its limit; or the SCALE given for KEY), at least 100 for
 * percentages (`%` or a name ending in `pct`: a relative error e of the quantities compared moves
 * them by 100 e). So a lateral acceleration of 1e-12 m/s^2 in a symmetric run is compared on the
 * scale of the vertical ones, as its physics is. JSON: RATIO/BASE=F leaves out the key RATIO of an
 * object whose key BASE is below F times BASE's scale: a ratio of two rounding noises (the crest
 * factor of a channel that is zero but for rounding) is a number of order one that no machine
 * reproduces. Strings, headers, keys, row and array counts must match exactly. A long CSV (more
 * than FR_GOLD_ROWS rows) is kept as every k-th row, so that about FR_GOLD_ROWS remain, plus per
 * column over every row: the largest magnitude, the mean, the root mean square and the root mean
 * square of the row-to-row difference; the golden copy is a CSV with a first column `row` naming
 * the row (its index, or max, mean, rms, drms, rows). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FR_GOLD_ROWS 100
#define FR_GOLD_AGG 5 /* rows, max, mean, rms, drms */

static const char *const fr_agg_name[FR_GOLD_AGG] = {"rows", "max", "mean", "rms", "drms"};

/* A CSV read whole: the header cells and the rows' cells as text. */
typedef struct frCsv {
  char *text;   /* the file's bytes, which the cells point into */
  char **head;  /* header cells (ncol) */
  char ***cell; /* cells (nrow x ncol) */
  size_t ncol, nrow;
} frCsv;

static void fr_die(const char *fmt, const char *a, const char *b) {
  fprintf(stderr, "golden_numbers: ");
  fprintf(stderr, fmt, a, b);
  fprintf(stderr, "\n");
  exit(2);
}

static char *fr_slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) fr_die("cannot open %s%s", path, "");
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  if (!s || fread(s, 1, (size_t)n, f) != (size_t)n) fr_die("cannot read %s%s", path, "");
  s[n] = 0;
  fclose(f);
  return s;
}

/* Split one line (ended by '\n' or 0) at commas in place; returns the cells (malloc). */
static char **fr_split(char **pos, size_t *n) {
  char *s = *pos, *end = strchr(s, '\n');
  if (end) *end = 0;
  size_t cap = 16, k = 0;
  char **c = malloc(cap * sizeof *c);
  for (char *p = s;; p++) {
    if (k == cap) c = realloc(c, (cap *= 2) * sizeof *c);
    c[k++] = p;
    p = strchr(p, ',');
    if (!p) break;
    *p = 0;
  }
  *n = k;
  *pos = end ? end + 1 : s + strlen(s);
  return c;
}

static void fr_csv_read(const char *path, frCsv *t) {
  char *s = fr_slurp(path), *pos = s;
  memset(t, 0, sizeof *t);
  t->text = s;
  t->head = fr_split(&pos, &t->ncol);
  size_t cap = 1024;
  t->cell = malloc(cap * sizeof *t->cell);
  while (*pos) {
    size_t n;
    char **row = fr_split(&pos, &n);
    if (n != t->ncol) fr_die("%s: a row with another number of cells than the header%s", path, "");
    if (t->nrow == cap) t->cell = realloc(t->cell, (cap *= 2) * sizeof *t->cell);
    t->cell[t->nrow++] = row;
  }
}

static void fr_csv_free(frCsv *t) {
  for (size_t i = 0; i < t->nrow; i++)
    free(t->cell[i]);
  free(t->cell), free(t->head), free(t->text);
}

static int fr_number(const char *s, double *x) {
  char *end;
  *x = strtod(s, &end);
  return *s && !*end;
}

/* The unit of a header cell: the text in its last [...], else the whole name (its own group). */
static void fr_unit(const char *h, char *u, size_t size) {
  const char *a = strrchr(h, '[');
  snprintf(u, size, "%s", a && strchr(a, ']') ? a : h);
}

static int fr_is_pct(const char *name) {
  size_t n = strlen(name);
  return strstr(name, "[%]") || (n >= 3 && !strcmp(name + n - 3, "pct"));
}

/* Aggregates of column j over every row: max |x|, mean, rms, rms of the differences. */
static void fr_aggregates(const frCsv *t, size_t j, double agg[FR_GOLD_AGG]) {
  double mx = 0, s = 0, s2 = 0, d2 = 0, prev = 0;
  for (size_t i = 0; i < t->nrow; i++) {
    double x;
    if (!fr_number(t->cell[i][j], &x)) return;
    mx = fmax(mx, fabs(x)), s += x, s2 += x * x;
    if (i) d2 += (x - prev) * (x - prev);
    prev = x;
  }
  double n = t->nrow ? (double)t->nrow : 1.0;
  agg[0] = (double)t->nrow, agg[1] = mx, agg[2] = s / n, agg[3] = sqrt(s2 / n);
  agg[4] = t->nrow > 1 ? sqrt(d2 / (n - 1)) : 0.0;
}

static int fr_column_numeric(const frCsv *t, size_t j) {
  double x;
  for (size_t i = 0; i < t->nrow; i++)
    if (!fr_number(t->cell[i][j], &x)) return 0;
  return t->nrow > 0;
}

static void fr_make_csv(const char *golden, const char *path) {
  frCsv t;
  fr_csv_read(path, &t);
  FILE *f = fopen(golden, "w");
  if (!f) fr_die("cannot write %s%s", golden, "");
  fprintf(f, "row");
  for (size_t j = 0; j < t.ncol; j++)
    fprintf(f, ",%s", t.head[j]);
  fprintf(f, "\n");
  size_t stride = t.nrow > FR_GOLD_ROWS ? (t.nrow + FR_GOLD_ROWS - 1) / FR_GOLD_ROWS : 1;
  for (size_t i = 0; i < t.nrow; i++) {
    if (i % stride && i + 1 != t.nrow) continue;
    fprintf(f, "%zu", i);
    for (size_t j = 0; j < t.ncol; j++)
      fprintf(f, ",%s", t.cell[i][j]);
    fprintf(f, "\n");
  }
  for (int a = 0; stride > 1 && a < FR_GOLD_AGG; a++) {
    fprintf(f, "%s", fr_agg_name[a]);
    for (size_t j = 0; j < t.ncol; j++) {
      double agg[FR_GOLD_AGG] = {0};
      if (fr_column_numeric(&t, j))
        fr_aggregates(&t, j, agg), fprintf(f, ",%.17g", agg[a]);
      else
        fprintf(f, ",-");
    }
    fprintf(f, "\n");
  }
  if (fclose(f)) fr_die("cannot write %s%s", golden, "");
  fr_csv_free(&t);
}

/* The worst difference found, where. */
typedef struct frWorst {
  double ratio; /* |a - g| / (rtol-free scale): compared with rtol */
  char where[512];
  double got, want;
  long n;       /* numbers compared */
  int mismatch; /* a structural or text difference */
  /* RATIO/BASE=F rules: RATIO not compared where its sibling BASE is below F x BASE's scale */
  char rname[8][64], rbase[8][64];
  double frac[8];
  int nrule;
  long skipped; /* numbers not compared by those rules */
} frWorst;

/* 1 where the value of key k in object g is a ratio of noise by a rule of w. */
static int fr_ratio_of_noise(const frWorst *w, json_t *g, const char *k, json_t *scales) {
  for (int r = 0; r < w->nrule; r++) {
    json_t *b = json_object_get(g, w->rbase[r]);
    if (strcmp(k, w->rname[r]) || !json_is_number(b)) continue;
    double sc = json_number_value(json_object_get(scales, w->rbase[r]));
    if (fabs(json_number_value(b)) < w->frac[r] * sc) return 1;
  }
  return 0;
}

static void fr_note(frWorst *w, double a, double g, double scale, const char *file,
                    const char *where) {
  double s = fmax(fmax(fabs(a), fabs(g)), scale);
  double r = a == g ? 0.0 : (s > 0 ? fabs(a - g) / s : INFINITY);
  if (isnan(a) != isnan(g) || (!isnan(a) && isnan(r))) r = INFINITY;
  w->n++;
  if (r > w->ratio || (r == 0 && w->n == 1)) {
    w->ratio = r, w->got = a, w->want = g;
    snprintf(w->where, sizeof w->where, "%s: %s", file, where);
  }
}

static void fr_mismatch(frWorst *w, const char *file, const char *what, const char *detail) {
  if (!w->mismatch) fprintf(stderr, "golden_numbers: %s: %s %s\n", file, what, detail);
  w->mismatch = 1;
}

/* Scales of the golden CSV's columns (g: golden copy, column 0 the row name). */
static void fr_csv_scales(const frCsv *g, double *scale) {
  for (size_t j = 1; j < g->ncol; j++) {
    char u[256];
    fr_unit(g->head[j], u, sizeof u);
    double m = 0, x;
    for (size_t k = 1; k < g->ncol; k++) {
      char v[256];
      fr_unit(g->head[k], v, sizeof v);
      if (strcmp(u, v)) continue;
      for (size_t i = 0; i < g->nrow; i++)
        if (strcmp(g->cell[i][0], "rows") && fr_number(g->cell[i][k], &x)) m = fmax(m, fabs(x));
    }
    scale[j] = fr_is_pct(g->head[j]) ? fmax(m, 100.0) : m;
  }
}

static void fr_check_cell(const char *gc, const char *ac, double scale, const char *file,
                          const char *where, frWorst *w) {
  double a, g;
  if (fr_number(gc, &g) && fr_number(ac, &a))
    fr_note(w, a, g, scale, file, where);
  else if (strcmp(gc, ac))
    fr_mismatch(w, file, "text differs at", where);
}

static void fr_check_csv(const char *golden, const char *path, frWorst *w) {
  frCsv g, t;
  double *scale = NULL;
  fr_csv_read(golden, &g);
  fr_csv_read(path, &t);
  if (g.ncol != t.ncol + 1) {
    fr_mismatch(w, path, "column count differs", "");
    goto done;
  }
  for (size_t j = 0; j < t.ncol; j++)
    if (strcmp(g.head[j + 1], t.head[j])) {
      fr_mismatch(w, path, "header differs:", t.head[j]);
      goto done;
    }
  scale = calloc(g.ncol, sizeof *scale);
  fr_csv_scales(&g, scale);
  for (size_t i = 0; i < g.nrow; i++) {
    const char *rn = g.cell[i][0];
    char *end;
    unsigned long r = strtoul(rn, &end, 10);
    int agg = -1;
    for (int a = 0; a < FR_GOLD_AGG; a++)
      if (!strcmp(rn, fr_agg_name[a])) agg = a;
    if (agg < 0 && (*end || r >= t.nrow)) {
      fr_mismatch(w, path, "row missing:", rn);
      break;
    }
    for (size_t j = 0; j < t.ncol; j++) {
      char where[400], val[64];
      snprintf(where, sizeof where, "row %s column %s", rn, t.head[j]);
      const char *ac = agg < 0 ? t.cell[r][j] : "-";
      if (agg >= 0 && strcmp(g.cell[i][j + 1], "-")) {
        double v[FR_GOLD_AGG] = {0};
        fr_aggregates(&t, j, v);
        snprintf(val, sizeof val, "%.17g", v[agg]);
        ac = val;
      }
      fr_check_cell(g.cell[i][j + 1], ac, agg == 0 ? 0.0 : scale[j + 1], path, where, w);
    }
  }
done:
  free(scale);
  fr_csv_free(&g), fr_csv_free(&t);
}

/* JSON: the scale of a key is the largest magnitude of its numbers in the golden document. */
static void fr_json_scales(json_t *j, const char *key, json_t *scales) {
  if (json_is_object(j)) {
    const char *k;
    json_t *v;
    json_object_foreach(j, k, v) fr_json_scales(v, k, scales);
  } else if (json_is_array(j)) {
    size_t i;
    json_t *v;
    json_array_foreach(j, i, v) fr_json_scales(v, key, scales);
  } else if (json_is_number(j)) {
    double m = json_number_value(json_object_get(scales, key)); /* floors given are kept */
    double x = fabs(json_number_value(j));
    if (x > m || !json_object_get(scales, key)) json_object_set_new(scales, key, json_real(x));
  }
}

static void fr_json_cmp(json_t *g, json_t *a, const char *key, double floor, const char *path,
                        json_t *scales, const char *file, frWorst *w) {
  char sub[512];
  if (json_is_number(g) && json_is_number(a)) {
    double s = fmax(json_number_value(json_object_get(scales, key)), floor);
    fr_note(w, json_number_value(a), json_number_value(g), fr_is_pct(key) ? fmax(s, 100) : s, file,
            path);
  } else if (json_typeof(g) != json_typeof(a)) {
    fr_mismatch(w, file, "type differs at", path);
  } else if (json_is_object(g)) {
    const char *k;
    json_t *v;
    json_object_foreach(a, k, v) {
      snprintf(sub, sizeof sub, "%s.%s", path, k);
      if (!json_object_get(g, k)) fr_mismatch(w, file, "key not in the golden copy:", sub);
    }
    json_object_foreach(g, k, v) {
      snprintf(sub, sizeof sub, "%s.%s", path, k);
      json_t *av = json_object_get(a, k);
      char lim[256]; /* a check value is compared on the scale of the limit beside it */
      snprintf(lim, sizeof lim, "%s_limit", k);
      double fl = fabs(json_number_value(json_object_get(g, lim)));
      if (!av)
        fr_mismatch(w, file, "key missing:", sub);
      else if (json_is_number(v) && fr_ratio_of_noise(w, g, k, scales))
        w->skipped++;
      else
        fr_json_cmp(v, av, k, fl, sub, scales, file, w);
    }
  } else if (json_is_array(g)) {
    if (json_array_size(g) != json_array_size(a)) {
      fr_mismatch(w, file, "length at", path);
      return;
    }
    for (size_t i = 0; i < json_array_size(g); i++) {
      snprintf(sub, sizeof sub, "%s[%zu]", path, i);
      fr_json_cmp(json_array_get(g, i), json_array_get(a, i), key, floor, sub, scales, file, w);
    }
  } else if (!json_equal(g, a)) {
    fr_mismatch(w, file, "value differs at", path);
  }
}

static json_t *fr_json_load(const char *path) {
  json_error_t e;
  json_t *j = json_load_file(path, JSON_DECODE_INT_AS_REAL, &e);
  if (!j) fr_die("%s: not JSON: %s", path, e.text);
  return j;
}

static int fr_is_json(const char *path) {
  size_t n = strlen(path);
  return n > 5 && !strcmp(path + n - 5, ".json");
}

int main(int argc, char **argv) {
  if (argc == 4 && !strcmp(argv[1], "make")) {
    if (fr_is_json(argv[3])) {
      char *s = fr_slurp(argv[3]);
      FILE *f = fopen(argv[2], "w");
      if (!f || fputs(s, f) < 0 || fclose(f)) fr_die("cannot write %s%s", argv[2], "");
      free(s);
    } else {
      fr_make_csv(argv[2], argv[3]);
    }
    return 0;
  }
  if (argc < 5 || strcmp(argv[1], "check")) {
    fprintf(stderr,
            "usage: golden_numbers make GOLDEN FILE | check GOLDEN FILE RTOL [KEY=SCALE]...\n");
    return 2;
  }
  double rtol = atof(argv[4]);
  frWorst w = {0};
  if (fr_is_json(argv[3])) {
    json_t *g = fr_json_load(argv[2]), *a = fr_json_load(argv[3]), *scales = json_object();
    for (int i = 5; i < argc; i++) { /* KEY=SCALE: the scale of a key, at least */
      char key[256];
      const char *eq = strchr(argv[i], '='), *sl = strchr(argv[i], '/');
      if (!eq || eq == argv[i])
        fr_die("expected KEY=SCALE or RATIO/BASE=F, found %s%s", argv[i], "");
      if (sl && sl < eq && w.nrule < 8) { /* RATIO/BASE=F */
        snprintf(w.rname[w.nrule], 64, "%.*s", (int)(sl - argv[i]), argv[i]);
        snprintf(w.rbase[w.nrule], 64, "%.*s", (int)(eq - sl - 1), sl + 1);
        w.frac[w.nrule++] = atof(eq + 1);
        continue;
      }
      snprintf(key, sizeof key, "%.*s", (int)(eq - argv[i]), argv[i]);
      json_object_set_new(scales, key, json_real(atof(eq + 1)));
    }
    fr_json_scales(g, "", scales);
    fr_json_cmp(g, a, "", 0.0, "$", scales, argv[3], &w);
    json_decref(g), json_decref(a), json_decref(scales);
  } else {
    fr_check_csv(argv[2], argv[3], &w);
  }
  int bad = w.mismatch || !(w.ratio <= rtol);
  char skip[64] = "";
  if (w.skipped) snprintf(skip, sizeof skip, ", %ld ratios of noise not", w.skipped);
  printf("%-4s %9.2e (rtol %.0e, %ld numbers%s%s) worst at %s: %.17g, golden %.17g\n",
         bad ? "FAIL" : "ok", w.ratio, rtol, w.n, skip,
         w.mismatch ? "; its form differs, above" : "", w.where, w.got, w.want);
  return bad;
}
