/* NASTRAN bulk-data lexer: files into lines, lines into cards of fields. Handles free field
 * (commas), small (8-column) and large (16-column, name ending in '*') fixed field,
 * continuation lines ('+', '*', ',' or a blank first field), comments, "$GROUP" directives,
 * INCLUDE relative to the including file, and the executive and case control sections. */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "bdf_internal.h"

#define FB_BDF_MAX_DEPTH 16
#define FB_BDF_MAX_LINE 4096

uint64_t fb_fnv1a(uint64_t h, const void *data, size_t n) {
  const unsigned char *b = data;
  for (size_t i = 0; i < n; i++) {
    h ^= b[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

int fb_bdf_grow(void **arr, size_t *cap, size_t n, size_t sz, fbError *err) {
  if (n < *cap) return 1;
  size_t nc = *cap ? 2 * *cap : 16;
  void *p = realloc(*arr, nc * sz);
  if (!p) {
    fb_error_set(err, FB_ERR_NOMEM, "out of memory reading the deck");
    return 0;
  }
  memset((char *)p + *cap * sz, 0, (nc - *cap) * sz);
  *arr = p;
  *cap = nc;
  return 1;
}

/* Read a whole deck file into a NUL-terminated buffer, at most FB_READ_MAX_DECK bytes. */
static char *fb_read_all(const char *path, size_t *len, fbError *err) {
  return fb_file_load(path, FB_READ_MAX_DECK, "a NASTRAN deck", len, err);
}

/* Keep a copy of a file name in the deck, for locations that outlive the parse. */
static const char *fb_deck_file(fbBdfDeck *d, const char *name, fbError *err) {
  char **nf = realloc(d->files, (d->nfiles + 1) * sizeof *nf);
  if (!nf) {
    fb_error_set(err, FB_ERR_NOMEM, "out of memory");
    return NULL;
  }
  d->files = nf;
  size_t n = strlen(name);
  char *s = malloc(n + 1);
  if (!s) {
    fb_error_set(err, FB_ERR_NOMEM, "out of memory");
    return NULL;
  }
  memcpy(s, name, n + 1);
  d->files[d->nfiles++] = s;
  return s;
}

static int fb_card_push(fbBdfCard *c, const char *text, size_t len, int line, int col,
                        fbError *err) {
  if (c->nf == c->cap) {
    size_t nc = c->cap ? 2 * c->cap : 32;
    char(*f)[17] = realloc(c->f, nc * sizeof *f);
    if (f) c->f = f;
    int *l = realloc(c->line, nc * sizeof *l);
    if (l) c->line = l;
    int *k = realloc(c->col, nc * sizeof *k);
    if (k) c->col = k;
    if (!f || !l || !k) {
      fb_error_set(err, FB_ERR_NOMEM, "out of memory");
      return 0;
    }
    c->cap = nc;
  }
  /* Trim blanks. */
  while (len && isspace((unsigned char)*text))
    text++, len--, col++;
  while (len && isspace((unsigned char)text[len - 1]))
    len--;
  if (len > 16) {
    fb_error_set(err, FB_ERR_INPUT, "%s:%d:%d: %s: field longer than 16 characters: '%.*s'",
                 c->file, line, col, c->name[0] ? c->name : "card", (int)len, text);
    return 0;
  }
  memcpy(c->f[c->nf], text, len);
  c->f[c->nf][len] = '\0';
  c->line[c->nf] = line;
  c->col[c->nf] = col;
  c->nf++;
  return 1;
}

/* Pad the card to the start of a new 8-field block (a continuation line's field 2). */
static int fb_card_pad(fbBdfCard *c, int line, fbError *err) {
  while ((c->nf - 1) % 8 != 0)
    if (!fb_card_push(c, "", 0, line, 1, err)) return 0;
  return 1;
}

/* Append the data fields of one line (first field is name or continuation marker). */
static int fb_line_fields(fbBdfCard *c, const char *s, int line, int is_first, fbError *err) {
  size_t len = strlen(s);
  if (strchr(s, ',')) { /* free field */
    const char *p = s, *e;
    int k = 0;
    if (!is_first && !fb_card_pad(c, line, err)) return 0;
    while (1) {
      e = strchr(p, ',');
      size_t n = e ? (size_t)(e - p) : strlen(p);
      if (k >= 1 && k <= 8 && !fb_card_push(c, p, n, line, (int)(p - s) + 1, err)) return 0;
      if (k > 9) {
        fb_error_set(err, FB_ERR_INPUT, "%s:%d:%d: %s: more than 10 free fields on one line",
                     c->file, line, (int)(p - s) + 1, c->name);
        return 0;
      }
      k++;
      if (!e) break;
      p = e + 1;
    }
    return 1;
  }
  int large = 0;
  if (is_first) {
    size_t n1 = len < 8 ? len : 8;
    while (n1 && isspace((unsigned char)s[n1 - 1]))
      n1--;
    large = n1 > 0 && s[n1 - 1] == '*';
  } else {
    large = s[0] == '*';
  }
  if (len > 80) len = 80;
  if (large) {
    for (int k = 0; k < 4; k++) {
      size_t a = 8 + 16 * (size_t)k;
      size_t n = a >= len ? 0 : (len - a < 16 ? len - a : 16);
      if (!fb_card_push(c, s + (a < len ? a : len), n, line, (int)a + 1, err)) return 0;
    }
    return 1;
  }
  if (!is_first && !fb_card_pad(c, line, err)) return 0;
  for (int k = 0; k < 8; k++) {
    size_t a = 8 + 8 * (size_t)k;
    size_t n = a >= len ? 0 : (len - a < 8 ? len - a : 8);
    if (!fb_card_push(c, s + (a < len ? a : len), n, line, (int)a + 1, err)) return 0;
  }
  return 1;
}

/* Start a new card from its first line: the name and the fields. */
static int fb_card_start(fbBdfCard *c, const char *s, const char *file, int line, int group,
                         fbError *err) {
  c->nf = 0;
  c->file = file;
  c->line0 = line;
  c->group = group;
  size_t n = strcspn(s, ",");
  if (n > 8 && !strchr(s, ',')) n = 8;
  while (n && isspace((unsigned char)s[n - 1]))
    n--;
  size_t b = 0;
  while (b < n && isspace((unsigned char)s[b]))
    b++;
  size_t k = 0;
  for (size_t i = b; i < n && k < 16; i++)
    if (s[i] != '*') c->name[k++] = (char)toupper((unsigned char)s[i]);
  c->name[k] = '\0';
  if (!fb_card_push(c, c->name, k, line, (int)b + 1, err)) return 0;
  return fb_line_fields(c, s, line, 1, err);
}

/* Handle a comment line: "$GROUP NAME" opens a named group, "$END GROUP" closes it. */
static fbStatus fb_comment(fbBdfParse *p, const char *s, const char *file, int line, fbError *err) {
  const char *q = s + 1;
  while (*q == ' ' || *q == '\t')
    q++;
  char w1[16] = "", w2[80] = "";
  if (sscanf(q, "%15s %79s", w1, w2) < 1) return FB_OK;
  for (char *t = w1; *t; t++)
    *t = (char)toupper((unsigned char)*t);
  int is_end = !strcmp(w1, "ENDGROUP") || (!strcmp(w1, "END") && !strncasecmp(w2, "GROUP", 6));
  if (is_end) {
    if (p->group < 0)
      return fb_error_set(err, FB_ERR_INPUT, "%s:%d:1: $END GROUP without an open $GROUP", file,
                          line);
    p->group = -1;
    return FB_OK;
  }
  if (strcmp(w1, "GROUP")) return FB_OK;
  if (!w2[0] || strlen(w2) >= 64)
    return fb_error_set(err, FB_ERR_INPUT, "%s:%d:1: $GROUP: expected a name (< 64 chars)", file,
                        line);
  if (p->group >= 0)
    return fb_error_set(err, FB_ERR_INPUT, "%s:%d:1: $GROUP %s: group %s is still open", file, line,
                        w2, p->deck->groups[p->group].name);
  fbBdfDeck *d = p->deck;
  long gi = fb_bdf_group_index(d, w2);
  if (gi < 0) {
    if (!fb_bdf_grow((void **)&d->groups, &p->cap_group, d->ngroup, sizeof *d->groups, err))
      return err->status;
    snprintf(d->groups[d->ngroup].name, sizeof d->groups[0].name, "%.63s", w2);
    gi = (long)d->ngroup++;
  }
  p->group = (int)gi;
  return FB_OK;
}

static fbStatus fb_lex_text(fbBdfParse *p, const char *text, const char *file, const char *base_dir,
                            int bulk_only, fbError *err);

/* INCLUDE 'name': read the named file relative to base_dir. */
static fbStatus fb_include(fbBdfParse *p, const char *s, const char *file, int line,
                           const char *base_dir, fbError *err) {
  const char *a = strchr(s, '\''), *b = a ? strchr(a + 1, '\'') : NULL;
  if (!a || !b || b == a + 1)
    return fb_error_set(err, FB_ERR_INPUT, "%s:%d:1: INCLUDE: expected 'file name'", file, line);
  if (p->depth >= FB_BDF_MAX_DEPTH)
    return fb_error_set(err, FB_ERR_INPUT, "%s:%d:1: INCLUDE nested deeper than %d", file, line,
                        FB_BDF_MAX_DEPTH);
  char name[FB_BDF_MAX_LINE], path[2 * FB_BDF_MAX_LINE + 2];
  snprintf(name, sizeof name, "%.*s", (int)(b - a - 1), a + 1);
  if (name[0] == '/' || !base_dir || !base_dir[0])
    snprintf(path, sizeof path, "%s", name);
  else
    snprintf(path, sizeof path, "%s/%s", base_dir, name);
  size_t len = 0;
  fbError sub;
  char *buf = fb_read_all(path, &len, &sub);
  if (!buf) return fb_error_set(err, sub.status, "%s:%d:1: INCLUDE: %s", file, line, sub.msg);
  p->deck->checksum = fb_fnv1a(p->deck->checksum, buf, len);
  const char *fname = fb_deck_file(p->deck, path, err);
  char dir[sizeof path];
  snprintf(dir, sizeof dir, "%s", path);
  char *slash = strrchr(dir, '/');
  if (slash)
    *slash = '\0';
  else
    dir[0] = '\0';
  p->depth++;
  fbStatus st = fname ? fb_lex_text(p, buf, fname, dir, 1, err) : err->status;
  p->depth--;
  free(buf);
  return st;
}

/* 1 if line s (upper-cased compare) starts with word w, after blanks. */
static int fb_starts(const char *s, const char *w) {
  while (*s == ' ' || *s == '\t')
    s++;
  return !strncasecmp(s, w, strlen(w));
}

static int fb_is_begin_bulk(const char *s) {
  while (*s == ' ')
    s++;
  if (strncasecmp(s, "BEGIN", 5)) return 0;
  s += 5;
  while (*s == ' ')
    s++;
  return !strncasecmp(s, "BULK", 4);
}

/* Copy one line (tabs expanded to 8-column stops, comment after '$' cut) into out (size
 * bytes with the NUL). Blanks past the end of out are dropped; *too_long is set when any
 * other character of a data line does not fit. */
static const char *fb_next_line(const char *s, char *out, size_t size, int *raw_comment,
                                int *too_long) {
  size_t n = 0;
  *raw_comment = 0;
  *too_long = 0;
  int in_comment = 0;
  for (; *s && *s != '\n'; s++) {
    if (*s == '\r') continue;
    if (*s == '$' && n == 0) *raw_comment = 1;
    if (*s == '$' && !*raw_comment) in_comment = 1;
    if (in_comment) continue;
    if (*s == '\t' && !*raw_comment) {
      do
        if (n + 1 < size) out[n++] = ' ';
      while (n % 8 && n + 1 < size);
    } else if (n + 1 < size) {
      out[n++] = *s;
    } else if (*s != ' ' && *s != '\t' && !*raw_comment) {
      *too_long = 1;
    }
  }
  out[n] = '\0';
  return *s ? s + 1 : s;
}

static int fb_is_blank(const char *s) {
  for (; *s; s++)
    if (!isspace((unsigned char)*s)) return 0;
  return 1;
}

/* 1 if the line continues the open card: '+', '*', a leading ',' or a blank first field. */
static int fb_is_continuation(const char *s) {
  if (s[0] == '+' || s[0] == '*') return 1;
  size_t b = 0;
  while (s[b] == ' ')
    b++;
  if (s[b] == ',') return 1;
  return b >= 8;
}

/* Flush the open card (if any) to the interpreter. */
static fbStatus fb_flush(fbBdfParse *p, fbBdfCard *c, int *open, fbError *err) {
  if (!*open) return FB_OK;
  *open = 0;
  return fb_bdf_card(p, c, err);
}

/* One line of the executive (before CEND) or case control (before BEGIN BULK); a case
 * control PARAM is read as the bulk data card. */
static fbStatus fb_control(fbBdfParse *p, fbBdfCard *c, const char *buf, const char *file, int line,
                           int *in_bulk, int *in_case, fbError *err) {
  if (fb_is_begin_bulk(buf)) {
    *in_bulk = 1;
    return fb_bdf_control_end(p, file, err);
  }
  if (!*in_case && fb_starts(buf, "CEND")) {
    *in_case = 1;
    p->ctl_cont = 0;
    return FB_OK;
  }
  int is_param = 0;
  fbStatus st = fb_bdf_control_line(p, buf, file, line, *in_case, &is_param, err);
  if (st != FB_OK || !is_param) return st;
  return fb_card_start(c, buf, file, line, -1, err) ? fb_bdf_card(p, c, err) : err->status;
}

static fbStatus fb_lex_text(fbBdfParse *p, const char *text, const char *file, const char *base_dir,
                            int bulk_only, fbError *err) {
  int in_bulk = bulk_only, in_case = 0, has_begin = 0;
  if (!bulk_only) { /* executive and case control only when a BEGIN BULK line is present */
    for (const char *q = text; *q;) {
      if (fb_is_begin_bulk(q)) has_begin = 1;
      const char *nl = strchr(q, '\n');
      if (!nl) break;
      q = nl + 1;
    }
    in_bulk = !has_begin;
  }
  fbBdfCard c = {0};
  int open = 0, line = 0, is_comment, too_long;
  fbStatus st = FB_OK;
  char *buf = malloc(FB_BDF_MAX_LINE);
  if (!buf) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  for (const char *q = text; *q && st == FB_OK && !p->done;) {
    q = fb_next_line(q, buf, FB_BDF_MAX_LINE, &is_comment, &too_long);
    line++;
    if (too_long) {
      st = fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:%d: expected a line of at most %d columns (tabs expanded to "
                        "8-column stops), found a longer one",
                        file, line, FB_BDF_MAX_LINE, FB_BDF_MAX_LINE - 1);
      break;
    }
    if (!in_bulk) {
      if (!is_comment && !fb_is_blank(buf))
        st = fb_control(p, &c, buf, file, line, &in_bulk, &in_case, err);
      continue;
    }
    if (is_comment) {
      st = fb_comment(p, buf, file, line, err);
      continue;
    }
    if (fb_is_blank(buf)) continue;
    if (fb_is_continuation(buf)) {
      if (!open) {
        st = fb_error_set(err, FB_ERR_INPUT, "%s:%d:1: continuation line without a card", file,
                          line);
      } else if (!fb_line_fields(&c, buf, line, 0, err)) {
        st = err->status;
      }
      continue;
    }
    st = fb_flush(p, &c, &open, err);
    if (st != FB_OK) break;
    if (fb_starts(buf, "INCLUDE")) {
      st = fb_include(p, buf, file, line, base_dir, err);
    } else if (fb_starts(buf, "ENDDATA")) {
      p->done = 1;
    } else if (fb_starts(buf, "BEGIN")) {
      st =
          fb_error_set(err, FB_ERR_INPUT, "%s:%d:1: unexpected '%s' in bulk data", file, line, buf);
    } else if (!fb_card_start(&c, buf, file, line, p->group, err)) {
      st = err->status;
    } else {
      open = 1;
    }
  }
  if (st == FB_OK) st = fb_flush(p, &c, &open, err);
  /* a complete input file (BEGIN BULK) ends with ENDDATA: without it, it was cut short */
  if (st == FB_OK && has_begin && !p->done)
    st = fb_error_set(err, FB_ERR_INPUT,
                      "%s:%d:1: BEGIN BULK: expected ENDDATA, found the end of the file "
                      "(truncated?)",
                      file, line + 1);
  free(buf);
  free(c.f);
  free(c.line);
  free(c.col);
  return st;
}

static fbStatus fb_bdf_parse(const char *text, size_t len, const char *name, const char *base_dir,
                             fbBdfDeck **out, fbError *err) {
  *out = NULL;
  fbBdfDeck *d = calloc(1, sizeof *d);
  if (!d) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  d->wtmass = 1.0;
  d->autospc = 1;
  d->k6rot = 100.0;
  d->grdpnt = -1;
  d->checksum = fb_fnv1a(FB_FNV1A_INIT, text, len);
  fbBdfParse p = {0};
  p.deck = d;
  p.group = -1;
  fbStatus st = FB_OK;
  const char *fname = fb_deck_file(d, name, err);
  if (!fname) st = err->status;
  if (st == FB_OK) st = fb_lex_text(&p, text, fname, base_dir, 0, err);
  if (st == FB_OK && p.group >= 0)
    st = fb_error_set(err, FB_ERR_INPUT, "%s: $GROUP %s is not closed by $END GROUP", name,
                      d->groups[p.group].name);
  if (st == FB_OK) st = fb_bdf_finish(&p, err);
  if (st != FB_OK) {
    fb_bdf_free(d);
    return st;
  }
  if (d->ignored_params[0])
    fb_log(FB_LOG_WARNING, "%s: PARAMs that only steer NASTRAN's output, ignored: %s", name,
           d->ignored_params);
  if (d->ignored_control[0])
    fb_log(FB_LOG_WARNING,
           "%s: case control output requests and inputs of other solutions, ignored "
           "(flexride writes its own outputs): %s",
           name, d->ignored_control);
  *out = d;
  return FB_OK;
}

fbStatus fb_bdf_read_string(const char *text, const char *name, const char *base_dir,
                            fbBdfDeck **deck, fbError *err) {
  FB_ASSERT(text && name && deck);
  return fb_bdf_parse(text, strlen(text), name, base_dir, deck, err);
}

fbStatus fb_bdf_load(const char *path, fbBdfDeck **deck, fbError *err) {
  FB_ASSERT(path && deck);
  *deck = NULL;
  size_t len = 0;
  char *buf = fb_read_all(path, &len, err);
  if (!buf) return err->status;
  if (memchr(buf, '\0', len)) {
    free(buf);
    return fb_error_set(err, FB_ERR_INPUT, "%s: not a text file (NUL byte)", path);
  }
  char dir[FB_BDF_MAX_LINE];
  snprintf(dir, sizeof dir, "%s", path);
  char *slash = strrchr(dir, '/');
  if (slash)
    *slash = '\0';
  else
    dir[0] = '\0';
  fbStatus st = fb_bdf_parse(buf, len, path, dir, deck, err);
  free(buf);
  return st;
}

void fb_bdf_free(fbBdfDeck *d) {
  if (!d) return;
  for (size_t i = 0; i < d->nrbe2; i++)
    free(d->rbe2s[i].dep);
  free(d->grids);
  free(d->beams);
  free(d->props);
  free(d->mats);
  free(d->conm2s);
  free(d->conm1s);
  free(d->springs);
  free(d->rbe2s);
  for (size_t i = 0; i < d->nrbe3; i++) {
    free(d->rbe3s[i].grid);
    free(d->rbe3s[i].comp);
    free(d->rbe3s[i].wt);
  }
  free(d->rbe3s);
  free(d->spcs);
  free(d->eigrls);
  free(d->pelas);
  free(d->groups);
  free(d->coords);
  free(d->bushes);
  free(d->pbushes);
  free(d->shells);
  free(d->pshells);
  for (size_t i = 0; i < d->nfiles; i++)
    free(d->files[i]);
  free(d->files);
  free(d);
}

long fb_bdf_group_index(const fbBdfDeck *d, const char *name) {
  for (size_t i = 0; i < d->ngroup; i++)
    if (!strcasecmp(d->groups[i].name, name)) return (long)i;
  return -1;
}
