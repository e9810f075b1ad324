/* Output files: atomic writes (temporary name in the same folder, then rename), folders and
 * paths, CSV tables written with round-trip precision and read back with file:line:col
 * errors, and JSON documents with sorted keys. */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io_internal.h"

/* The staging folder's name inside the output folder (mkdtemp fills the XXXXXX). */
#define FR_STAGE_NAME ".flexride.tmp.XXXXXX"

const char *fr_out_final_path(const char *path, char *buf, size_t size) {
  static const char pre[] = ".flexride.tmp.";
  const size_t plen = sizeof pre - 1, clen = sizeof FR_STAGE_NAME - 1;
  for (const char *c = strstr(path, pre); c; c = strstr(c + 1, pre)) {
    if ((c != path && c[-1] != '/') || strlen(c) <= clen || c[clen] != '/' ||
        memchr(c + plen, '/', clen - plen))
      continue; /* not a staging folder component (a temporary file's name, say) */
    size_t head = (size_t)(c - path) - (c != path); /* the part before "/<stage>" */
    const char *tail = c + clen + (c == path);      /* "/name" (or "name" at the start) */
    int n = snprintf(buf, size, "%.*s%s", (int)head, path, tail);
    return n >= 0 && (size_t)n < size ? buf : path;
  }
  return path;
}

/* A file's path in messages: as published (a compound literal buffer, for one message). */
#define FR_SHOWN(path) fr_out_final_path((path), (char[4096]){0}, 4096)

frStatus fr_outfile_open(frOutFile *f, const char *path, frError *err) {
  memset(f, 0, sizeof *f);
  size_t len = strlen(path);
  if (len == 0 || len + 1 > sizeof f->path)
    return fr_error_set(err, FR_ERR_IO, "%s: output path empty or too long", FR_SHOWN(path));
  memcpy(f->path, path, len + 1);
  /* dir/.name.tmp.XXXXXX next to the final file, so rename stays on one file system */
  const char *slash = strrchr(path, '/');
  int dirlen = slash ? (int)(slash - path + 1) : 0;
  int n =
      snprintf(f->tmp_path, sizeof f->tmp_path, "%.*s.%s.tmp.XXXXXX", dirlen, path, path + dirlen);
  if (n < 0 || (size_t)n >= sizeof f->tmp_path)
    return fr_error_set(err, FR_ERR_IO, "%s: output path too long", FR_SHOWN(path));
  int fd = mkstemp(f->tmp_path);
  if (fd < 0) {
    int e = errno;
    f->tmp_path[0] = '\0';
    return fr_error_set(err, FR_ERR_IO, "%s: cannot create: %s", FR_SHOWN(path), strerror(e));
  }
  (void)fchmod(fd, 0644);
  f->fp = fdopen(fd, "w");
  if (!f->fp) {
    int e = errno;
    close(fd);
    unlink(f->tmp_path);
    f->tmp_path[0] = '\0';
    return fr_error_set(err, FR_ERR_IO, "%s: cannot open: %s", FR_SHOWN(path), strerror(e));
  }
  return FR_OK;
}

frStatus fr_outfile_commit(frOutFile *f, frError *err) {
  if (!f->fp) return fr_error_set(err, FR_ERR_IO, "%s: file not open", FR_SHOWN(f->path));
  int bad = fflush(f->fp) != 0 || ferror(f->fp);
  int e = errno;
  if (fclose(f->fp) != 0 && !bad) {
    bad = 1;
    e = errno;
  }
  f->fp = NULL;
  if (bad) {
    unlink(f->tmp_path);
    f->tmp_path[0] = '\0';
    return fr_error_set(err, FR_ERR_IO, "%s: write failed: %s", FR_SHOWN(f->path), strerror(e));
  }
  if (rename(f->tmp_path, f->path) != 0) {
    e = errno;
    unlink(f->tmp_path);
    f->tmp_path[0] = '\0';
    return fr_error_set(err, FR_ERR_IO, "%s: cannot rename into place: %s", FR_SHOWN(f->path),
                        strerror(e));
  }
  f->tmp_path[0] = '\0';
  return FR_OK;
}

void fr_outfile_abort(frOutFile *f) {
  if (f->fp) fclose(f->fp);
  f->fp = NULL;
  if (f->tmp_path[0]) unlink(f->tmp_path);
  f->tmp_path[0] = '\0';
}

frStatus fr_mkdir_p(const char *dir, frError *err) {
  char buf[4096];
  size_t len = strlen(dir);
  if (len == 0) return FR_OK;
  if (len + 1 > sizeof buf) return fr_error_set(err, FR_ERR_IO, "%s: folder path too long", dir);
  memcpy(buf, dir, len + 1);
  for (size_t i = 1; i <= len; i++) {
    if (buf[i] != '/' && buf[i] != '\0') continue;
    char c = buf[i];
    buf[i] = '\0';
    struct stat sb;
    if (mkdir(buf, 0755) != 0 && !(errno == EEXIST && stat(buf, &sb) == 0 && S_ISDIR(sb.st_mode)))
      return fr_error_set(err, FR_ERR_IO, "%s: cannot create folder: %s", buf,
                          errno == EEXIST ? "a file is in the way" : strerror(errno));
    buf[i] = c;
  }
  return FR_OK;
}

frStatus fr_path_join(char *buf, size_t size, const char *dir, const char *name, frError *err) {
  size_t dl = strlen(dir);
  int sep = dl > 0 && dir[dl - 1] != '/';
  int n = snprintf(buf, size, "%s%s%s", dir, sep ? "/" : "", name);
  if (n < 0 || (size_t)n >= size)
    return fr_error_set(err, FR_ERR_IO, "%s/%s: path too long", dir, name);
  return FR_OK;
}

enum { FR_CSV_BUF = 1 << 16 };
struct frCsvStream {
  frOutFile f;
  size_t ncol;
  const unsigned char *keep;
  size_t k;             /* bytes in buf */
  char buf[FR_CSV_BUF]; /* rows formatted here, written in large blocks */
};

frStatus fr_csv_stream_open(const char *path, const char *const *names, size_t ncol,
                            const unsigned char *keep, frCsvStream **out, frError *err) {
  *out = NULL;
  frCsvStream *s = malloc(sizeof *s);
  if (!s) return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", FR_SHOWN(path));
  frStatus st = fr_outfile_open(&s->f, path, err);
  if (st != FR_OK) {
    free(s);
    return st;
  }
  s->ncol = ncol, s->keep = keep, s->k = 0;
  int first = 1;
  for (size_t c = 0; c < ncol; c++)
    if (!keep || keep[c]) fprintf(s->f.fp, "%s%s", first ? "" : ",", names[c]), first = 0;
  fputc('\n', s->f.fp);
  *out = s;
  return FR_OK;
}

void fr_csv_stream_rows(frCsvStream *s, const double *data, size_t nrow) {
  const unsigned char *keep = s->keep;
  char *buf = s->buf;
  size_t k = s->k;
  for (size_t r = 0; r < nrow; r++) {
    const double *row = data + r * s->ncol;
    int first = 1;
    for (size_t c = 0; c < s->ncol; c++) {
      if (keep && !keep[c]) continue;
      if (k + FR_FMT_G17_MAX + 2 > FR_CSV_BUF) {
        fwrite(buf, 1, k, s->f.fp);
        k = 0;
      }
      if (!first) buf[k++] = ',';
      first = 0;
      k += fr_fmt_g17(row[c], buf + k);
    }
    buf[k++] = '\n';
  }
  s->k = k;
}

frStatus fr_csv_stream_close(frCsvStream *s, int commit, frError *err) {
  if (!s) return FR_OK;
  frStatus st = FR_OK;
  if (commit) {
    fwrite(s->buf, 1, s->k, s->f.fp);
    st = fr_outfile_commit(&s->f, err);
  } else {
    fr_outfile_abort(&s->f);
  }
  free(s);
  return st;
}

frStatus fr_csv_write_cols(const char *path, const char *const *names, size_t ncol,
                           const double *data, size_t nrow, const unsigned char *keep,
                           frError *err) {
  frCsvStream *s = NULL;
  frStatus st = fr_csv_stream_open(path, names, ncol, keep, &s, err);
  if (st != FR_OK) return st;
  fr_csv_stream_rows(s, data, nrow);
  return fr_csv_stream_close(s, 1, err);
}

frStatus fr_csv_write(const char *path, const char *const *names, size_t ncol, const double *data,
                      size_t nrow, frError *err) {
  return fr_csv_write_cols(path, names, ncol, data, nrow, NULL, err);
}

void fr_table_free(frTable *t) {
  if (!t) return;
  if (t->names)
    for (size_t c = 0; c < t->ncol; c++)
      free(t->names[c]);
  free(t->names);
  free(t->data);
  free(t->line);
  free(t->name_col);
  memset(t, 0, sizeof *t);
}

/* Whole file into a '\0'-terminated buffer, at most FR_CSV_MAX_BYTES: a larger file (or a
 * pipe or device that passes it) is refused before it fills the memory. */
static frStatus fr_read_all(const char *path, char **text, size_t *len, frError *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return fr_error_set(err, FR_ERR_INPUT, "%s: cannot open: %s", path, strerror(errno));
  struct stat sb;
  if (fstat(fileno(fp), &sb) == 0 && S_ISDIR(sb.st_mode)) { /* an input problem: exit 2 */
    fclose(fp);
    return fr_error_set(err, FR_ERR_INPUT, "%s: cannot read: a folder, not a file", path);
  }
  double mib = (double)FR_CSV_MAX_BYTES / (1 << 20);
  if (fstat(fileno(fp), &sb) == 0 && S_ISREG(sb.st_mode) && sb.st_size > (off_t)FR_CSV_MAX_BYTES) {
    fclose(fp);
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: expected a CSV file of at most %g MiB, found %.1f MiB", path, mib,
                        (double)sb.st_size / (1 << 20));
  }
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap);
  while (buf) {
    n += fread(buf + n, 1, cap - n - 1, fp);
    if (n < cap - 1 || n > FR_CSV_MAX_BYTES) break;
    char *nb = realloc(buf, cap * 2);
    if (!nb) {
      free(buf);
      buf = NULL;
      break;
    }
    buf = nb;
    cap *= 2;
  }
  int bad = ferror(fp);
  fclose(fp);
  if (!buf) return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", path);
  if (bad || n > FR_CSV_MAX_BYTES) {
    free(buf);
    if (bad) return fr_error_set(err, FR_ERR_INPUT, "%s: cannot read: read error", path);
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: expected a CSV file of at most %g MiB, found more (reading stopped "
                        "there)",
                        path, mib);
  }
  buf[n] = '\0';
  *text = buf;
  *len = n;
  return FR_OK;
}

/* Split a line (no newline) into cells in place (commas become '\0'); the first maxc cell
 * starts go to cells[]; returns the number of cells. */
static size_t fr_csv_split(char *line, char **cells, size_t maxc) {
  size_t n = 0;
  char *p = line;
  for (;;) {
    if (n < maxc) cells[n] = p;
    n++;
    char *q = strchr(p, ',');
    if (!q) break;
    *q = '\0';
    p = q + 1;
  }
  return n;
}

static char *fr_trim(char *s) {
  while (*s == ' ' || *s == '\t')
    s++;
  size_t l = strlen(s);
  while (l && (s[l - 1] == ' ' || s[l - 1] == '\t'))
    s[--l] = '\0';
  if (l >= 2 && s[0] == '"' && s[l - 1] == '"') {
    s[l - 1] = '\0';
    s++;
  }
  return s;
}

/* Length of a column name before its "[unit]" (trailing blanks dropped). */
static size_t fr_name_len(const char *s) {
  const char *br = strchr(s, '[');
  size_t l = br ? (size_t)(br - s) : strlen(s);
  while (l && s[l - 1] == ' ')
    l--;
  return l;
}

/* 1 if two column names are the same name, whatever their units. */
static int fr_name_same(const char *a, const char *b) {
  size_t la = fr_name_len(a);
  return la == fr_name_len(b) && !strncmp(a, b, la);
}

void fr_table_unit(const frTable *t, size_t c, char *buf, size_t size) {
  if (!size) return;
  buf[0] = '\0';
  const char *s = c < t->ncol ? t->names[c] : NULL, *br = s ? strchr(s, '[') : NULL;
  const char *end = br ? strchr(br, ']') : NULL;
  if (!end) return;
  size_t l = (size_t)(end - br - 1);
  if (l >= size) l = size - 1;
  memcpy(buf, br + 1, l);
  buf[l] = '\0';
}

/* Parse the header line into t->names. */
static frStatus fr_csv_header(const char *path, size_t ln, char *line, frTable *t, frError *err) {
  size_t nc = fr_csv_split(line, NULL, 0);
  char **cells = malloc(nc * sizeof *cells);
  t->names = calloc(nc, sizeof *t->names);
  if (!cells || !t->names) {
    free(cells);
    return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", path);
  }
  /* fr_csv_split above cut the line; walk the '\0'-separated cells again */
  char *p = line;
  for (size_t c = 0; c < nc; c++) {
    cells[c] = p;
    p += strlen(p) + 1;
  }
  t->ncol = nc;
  t->header_line = ln;
  t->name_col = calloc(nc, sizeof *t->name_col);
  frStatus st = t->name_col ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", path);
  for (size_t c = 0; c < nc && st == FR_OK; c++) {
    t->name_col[c] = (size_t)(cells[c] - line) + 1;
    char *name = fr_trim(cells[c]), *end;
    double v = strtod(name, &end);
    (void)v;
    if (!*name)
      st = fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:%zu: header: expected a column name, found an empty cell", path, ln,
                        (size_t)(cells[c] - line) + 1);
    else if (end != name && *end == '\0')
      st = fr_error_set(
          err, FR_ERR_INPUT,
          "%s:%zu:%zu: header: expected a header row of column names, found the number '%s'", path,
          ln, (size_t)(cells[c] - line) + 1, name);
    else if (!(t->names[c] = strdup(name)))
      st = fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", path);
  }
  free(cells);
  for (size_t c = 1; c < nc && st == FR_OK; c++) /* each column once, by its name */
    for (size_t d = 0; d < c && st == FR_OK; d++)
      if (fr_name_same(t->names[c], t->names[d]))
        st = fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:%zu: %s: expected each column name once, found it again "
                          "(first at column %zu, '%s')",
                          path, ln, t->name_col[c], t->names[c], t->name_col[d], t->names[d]);
  return st;
}

/* A row of plain decimals separated by ',' (blanks around a cell allowed), read in one pass
 * with fr_parse_number: 1, or 0 where the row holds anything else (fr_csv_row then reads it
 * cell by cell with strtod and names what is wrong). */
static int fr_csv_row_fast(const char *line, size_t ncol, double *row) {
  const char *p = line;
  for (size_t c = 0; c < ncol; c++) {
    while (*p == ' ' || *p == '\t')
      p++;
    const char *end;
    if (!fr_parse_number(p, &end, &row[c]) || !isfinite(row[c])) return 0;
    p = end;
    while (*p == ' ' || *p == '\t')
      p++;
    if (*p != (c + 1 < ncol ? ',' : '\0')) return 0;
    p++;
  }
  return 1;
}

/* Parse one data line (line number ln) into row[ncol]. */
static frStatus fr_csv_row(const char *path, size_t ln, char *line, const frTable *t, double *row,
                           char **cells, frError *err) {
  if (fr_csv_row_fast(line, t->ncol, row)) return FR_OK;
  size_t nc = fr_csv_split(line, cells, t->ncol);
  if (nc != t->ncol)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: row: expected %zu cells as in the header, found %zu", path, ln,
                        t->ncol, nc);
  for (size_t c = 0; c < nc; c++) {
    char *cell = fr_trim(cells[c]), *end;
    size_t col = (size_t)(cells[c] - line) + 1;
    errno = 0;
    double v = strtod(cell, &end);
    if (end == cell || *end != '\0')
      return fr_error_set(err, FR_ERR_INPUT, "%s:%zu:%zu: %s: expected a number, found '%s'%s",
                          path, ln, col, t->names[c], cell,
                          strpbrk(cell, ";\t") ? " (cells are separated by ',')" : "");
    if (!isfinite(v))
      return fr_error_set(err, FR_ERR_INPUT, "%s:%zu:%zu: %s: expected a finite number, found '%s'",
                          path, ln, col, t->names[c], cell);
    row[c] = v;
  }
  return FR_OK;
}

/* Next line of text at *p: cut at '\n' (and a trailing '\r'); NULL at the end. */
static char *fr_next_line(char **p) {
  if (!**p) return NULL;
  char *line = *p, *nl = strchr(line, '\n');
  if (nl) {
    *nl = '\0';
    *p = nl + 1;
  } else {
    *p = line + strlen(line);
  }
  size_t l = strlen(line);
  if (l && line[l - 1] == '\r') line[l - 1] = '\0';
  return line;
}

static int fr_blank(const char *s) {
  while (*s == ' ' || *s == '\t')
    s++;
  return *s == '\0' || *s == '#';
}

/* Rows of a CSV from text p (up to its '\0'), lines numbered from ln + 1, into their own
 * arrays: the row loop of fr_csv_load, for the whole text or for a part of it. */
#define FR_CSV_SPLIT (8u << 20) /* bytes of rows above which two threads read them */
typedef struct frCsvPart {
  const char *path;
  char *p;
  size_t ln;        /* line before the part's first */
  const frTable *t; /* the header: ncol and names */
  size_t cap;       /* rows first allocated */
  double *data;
  size_t *line, nrow;
  frStatus st;
  frError err;
} frCsvPart;

/* A table's rows and their line numbers resized to n rows of ncol: 1, or 0 out of memory (what
 * was there kept, in place or moved). */
static int fr_rows_resize(double **data, size_t **line, size_t n, size_t ncol) {
  double *nd = realloc(*data, n * ncol * sizeof *nd);
  if (nd) *data = nd;
  size_t *nl = nd ? realloc(*line, n * sizeof *nl) : NULL;
  if (nl) *line = nl;
  return nd && nl;
}

static void *fr_csv_part_read(void *arg) {
  frCsvPart *q = arg;
  const frTable *t = q->t;
  size_t cap = q->cap, ln = q->ln;
  char **cells = malloc(t->ncol * sizeof *cells), *line, *p = q->p;
  q->data = malloc(cap * t->ncol * sizeof *q->data);
  q->line = malloc(cap * sizeof *q->line);
  frStatus st = FR_OK;
  if (!cells || !q->data || !q->line)
    st = fr_error_set(&q->err, FR_ERR_NOMEM, "%s: out of memory", q->path);
  while (st == FR_OK && (line = fr_next_line(&p))) {
    ln++;
    if (fr_blank(line)) continue;
    if (q->nrow == cap) {
      if (!fr_rows_resize(&q->data, &q->line, 2 * cap, t->ncol)) {
        st = fr_error_set(&q->err, FR_ERR_NOMEM, "%s: out of memory", q->path);
        break;
      }
      cap *= 2;
    }
    st = fr_csv_row(q->path, ln, line, t, q->data + q->nrow * t->ncol, cells, &q->err);
    if (st == FR_OK) q->line[q->nrow++] = ln;
  }
  free(cells);
  q->st = st;
  return NULL;
}

frStatus fr_csv_load_host(const char *path, frTable *t, const frHostOps *host, frError *err) {
  memset(t, 0, sizeof *t);
  char *text = NULL;
  size_t len = 0;
  frStatus st = fr_read_all(path, &text, &len, err);
  if (st != FR_OK) return st;
  const char *nul = memchr(text, '\0', len);
  if (nul) { /* a binary file: name where it stops being text */
    size_t ln = 1, col = 1;
    for (const char *c = text; c < nul; c++, col++)
      if (*c == '\n') ln++, col = 0;
    free(text);
    return fr_error_set(err, FR_ERR_INPUT, "%s:%zu:%zu: expected text, found a NUL byte", path, ln,
                        col);
  }
  char *p = text, *line;
  if (len >= 3 && !memcmp(p, "\xEF\xBB\xBF", 3)) p += 3; /* UTF-8 byte order mark */
  size_t ln = 0;
  /* header: the first line that is not blank or a '#' comment */
  while ((line = fr_next_line(&p)) && (++ln, fr_blank(line))) {
  }
  if (!line) {
    free(text);
    return fr_error_set(
        err, FR_ERR_INPUT,
        "%s:1:1: header: expected a header row of column names, found an empty file", path);
  }
  size_t ncol = 1;
  for (const char *c = line; *c; c++)
    ncol += *c == ',';
  if (ncol > FR_CSV_MAX_COLS) {
    free(text);
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: header: expected at most %d columns, found %zu", path, ln,
                        FR_CSV_MAX_COLS, ncol);
  }
  st = fr_csv_header(path, ln, line, t, err);
  /* rows first allocated: no more than the rest of the text can hold (2 bytes a cell) */
  size_t cap = (len - (size_t)(p - text)) / (2 * ncol) + 1;
  if (cap > 1024) cap = 1024;
  if (st != FR_OK) {
    free(text);
    fr_table_free(t);
    return st;
  }
  /* the rows; a large file in two halves, the second in a thread of the host's */
  frCsvPart a = {path, p, ln, t, cap, NULL, NULL, 0, FR_OK, {0}}, b = a;
  size_t rest = len - (size_t)(p - text);
  void *th = NULL;
  int two = 0, threads = host && host->thread_start && host->thread_join;
  char *mid = threads && rest > FR_CSV_SPLIT ? memchr(p + rest / 2, '\n', rest - rest / 2) : NULL;
  if (mid) {
    size_t k = 1; /* lines up to and with the one mid ends */
    for (const char *c = memchr(p, '\n', (size_t)(mid - p)); c;
         c = memchr(c + 1, '\n', (size_t)(mid - c - 1)))
      k++;
    *mid = '\0';
    b.p = mid + 1;
    b.ln = ln + k;
    two = host->thread_start(&th, fr_csv_part_read, &b, host->user) == 0;
    if (!two) *mid = '\n';
  }
  fr_csv_part_read(&a);
  if (two) host->thread_join(th, host->user);
  st = a.st != FR_OK ? a.st : b.st;
  if (st != FR_OK) *err = a.st != FR_OK ? a.err : b.err;
  t->data = a.data, t->line = a.line, t->nrow = a.nrow;
  if (st == FR_OK && two && b.nrow) {
    if (fr_rows_resize(&t->data, &t->line, a.nrow + b.nrow, t->ncol)) {
      memcpy(t->data + a.nrow * t->ncol, b.data, b.nrow * t->ncol * sizeof *t->data);
      memcpy(t->line + a.nrow, b.line, b.nrow * sizeof *t->line);
      t->nrow += b.nrow;
    } else {
      st = fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", path);
    }
  }
  if (two) free(b.data), free(b.line);
  free(text);
  if (st != FR_OK) fr_table_free(t);
  return st;
}

int fr_table_column(const frTable *t, const char *name) {
  size_t nl = strlen(name);
  for (size_t c = 0; c < t->ncol; c++)
    if (!strcmp(t->names[c], name)) return (int)c;
  for (size_t c = 0; c < t->ncol; c++) {
    const char *s = t->names[c], *br = strchr(s, '[');
    if (!br) continue;
    size_t l = (size_t)(br - s);
    while (l && s[l - 1] == ' ')
      l--;
    if (l == nl && !strncmp(s, name, nl)) return (int)c;
  }
  return -1;
}

frStatus fr_json_write(const char *path, void *json, frError *err) {
  char *text =
      json_dumps((const json_t *)json, JSON_SORT_KEYS | JSON_INDENT(2) | JSON_REAL_PRECISION(17));
  if (!text) return fr_error_set(err, FR_ERR_INTERNAL, "%s: JSON could not be serialised", path);
  frOutFile f;
  frStatus st = fr_outfile_open(&f, path, err);
  if (st == FR_OK) {
    fputs(text, f.fp);
    fputc('\n', f.fp);
    st = fr_outfile_commit(&f, err);
  }
  free(text);
  return st;
}
