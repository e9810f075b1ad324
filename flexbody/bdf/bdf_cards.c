/* NASTRAN bulk-data card interpreter: field accessors with NASTRAN defaults and located errors,
 * and one handler per supported card (GRID, CBAR, CBEAM, CONM1, CONM2, CELAS1/2, PELAS, RBE2, RBE3,
 * SPC, SPC1, MAT1, PARAM, EIGRL, and the accepted output-only cards). Sections are in bdf_props.c,
 * coordinate systems in bdf_coord.c, RBAR in bdf_rbar.c. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "bdf_internal.h"
#include "bdf_props.h"

/* ---- fields ---- */

int fb_bdf_blank(const fbBdfCard *c, size_t i) { return i >= c->nf || c->f[i][0] == '\0'; }

static int fb_parse_int(const char *s, int *v) {
  if (!*s) return 0;
  char *end;
  errno = 0;
  long x = strtol(s, &end, 10);
  if (*end || errno || x > 2147483647L || x < -2147483647L) return 0;
  *v = (int)x;
  return 1;
}

int fb_bdf_parse_real(const char *s, double *v) {
  char buf[40];
  size_t n = 0;
  int has_digit = 0;
  for (size_t i = 0; s[i]; i++) {
    char ch = (char)toupper((unsigned char)s[i]);
    if (ch == 'D') ch = 'E';
    /* implicit exponent: a sign after a mantissa digit or point */
    if ((ch == '+' || ch == '-') && i > 0 && buf[n - 1] != 'E' && n + 1 < sizeof buf)
      buf[n++] = 'E';
    if (isdigit((unsigned char)ch)) has_digit = 1;
    if (n + 1 >= sizeof buf) return 0;
    buf[n++] = ch;
  }
  buf[n] = '\0';
  if (!has_digit) return 0;
  char *end;
  errno = 0;
  double x = strtod(buf, &end);
  if (*end || errno == ERANGE || x != x) return 0;
  *v = x;
  return 1;
}

int fb_bdf_is_int(const fbBdfCard *c, size_t i) {
  int v;
  return !fb_bdf_blank(c, i) && fb_parse_int(c->f[i], &v);
}

fbBdfAt fb_bdf_at(const fbBdfCard *c, size_t i) {
  fbBdfAt at = {c->line0, 1, i == 0 ? 1 : (int)((i - 1) % 8 + 2)};
  if (i < c->nf) {
    at.line = c->line[i], at.col = c->col[i];
  } else if (c->nf) { /* absent (free field cut short): just after the last field */
    at.line = c->line[c->nf - 1];
    at.col = c->col[c->nf - 1] + (int)strlen(c->f[c->nf - 1]) + 1;
  }
  return at;
}

fbStatus fb_bdf_undefined(const char *file, fbBdfAt at, const char *card, int eid, const char *what,
                          const char *kind, int id, fbError *err) {
  return fb_error_set(err, FB_ERR_INPUT,
                      "%s:%d:%d: %s %d field %d (%s): expected a defined %s, found %d", file,
                      at.line, at.col, card, eid, at.field, what, kind, id);
}

fbStatus fb_bdf_field_error(const fbBdfCard *c, size_t i, const char *what, const char *expected,
                            fbError *err) {
  fbBdfAt at = fb_bdf_at(c, i);
  const char *found = fb_bdf_blank(c, i) ? "blank" : c->f[i];
  return fb_error_set(err, FB_ERR_INPUT, "%s:%d:%d: %s field %d (%s): expected %s, found '%s'",
                      c->file, at.line, at.col, c->name, at.field, what, expected, found);
}

fbStatus fb_bdf_int(const fbBdfCard *c, size_t i, const char *what, int has_def, int def, int *out,
                    fbError *err) {
  if (fb_bdf_blank(c, i)) {
    if (!has_def) return fb_bdf_field_error(c, i, what, "an integer", err);
    *out = def;
    return FB_OK;
  }
  if (!fb_parse_int(c->f[i], out)) return fb_bdf_field_error(c, i, what, "an integer", err);
  return FB_OK;
}

fbStatus fb_bdf_real(const fbBdfCard *c, size_t i, const char *what, int has_def, double def,
                     double *out, fbError *err) {
  if (fb_bdf_blank(c, i)) {
    if (!has_def) return fb_bdf_field_error(c, i, what, "a real number", err);
    *out = def;
    return FB_OK;
  }
  if (!fb_bdf_parse_real(c->f[i], out)) return fb_bdf_field_error(c, i, what, "a real number", err);
  return FB_OK;
}

/* A DOF component list such as 123456: digits 1..6, each at most once; 0 allowed if zero_ok. */
fbStatus fb_bdf_dofs(const fbBdfCard *c, size_t i, const char *what, int zero_ok, int *out,
                     fbError *err) {
  int v = 0;
  fbStatus st = fb_bdf_int(c, i, what, zero_ok, 0, &v, err);
  if (st != FB_OK) return st;
  if (v == 0 && zero_ok) {
    *out = 0;
    return FB_OK;
  }
  int seen = 0;
  for (int x = v; x > 0; x /= 10) {
    int d = x % 10;
    if (d < 1 || d > 6 || (seen & (1 << d)))
      return fb_bdf_field_error(c, i, what, "DOF digits 1-6, each once", err);
    seen |= 1 << d;
  }
  if (v <= 0) return fb_bdf_field_error(c, i, what, "DOF digits 1-6, each once", err);
  *out = v;
  return FB_OK;
}

#define FB_TRY(x)                                                                                  \
  do {                                                                                             \
    fbStatus st_ = (x);                                                                            \
    if (st_ != FB_OK) return st_;                                                                  \
  } while (0)

#define FB_PUSH(p, arr, n, capname)                                                                \
  (fb_bdf_grow((void **)&(p)->deck->arr, &(p)->capname, (p)->deck->n, sizeof *(p)->deck->arr, err))

static fbBdfLoc fb_loc(const fbBdfCard *c) {
  fbBdfLoc l = {c->file, c->line0};
  return l;
}

/* Fields beyond max are an error (catches misaligned fixed-field input). */
static fbStatus fb_bdf_no_more(const fbBdfCard *c, size_t max, fbError *err) {
  for (size_t i = max; i < c->nf; i++)
    if (!fb_bdf_blank(c, i)) return fb_bdf_field_error(c, i, "unused", "blank", err);
  return FB_OK;
}

/* ---- cards ---- */

static fbStatus fb_card_grid(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  if (!FB_PUSH(p, grids, ngrid, cap_grid)) return err->status;
  fbBdfGrid *g = &p->deck->grids[p->deck->ngrid];
  int seid;
  memset(g, 0, sizeof *g);
  FB_TRY(fb_bdf_int(c, 1, "ID", 0, 0, &g->id, err));
  FB_TRY(fb_bdf_int(c, 2, "CP", 1, 0, &g->cp, err));
  if (g->cp < 0) return fb_bdf_field_error(c, 2, "CP", "a system id >= 0 or blank", err);
  for (int k = 0; k < 3; k++)
    FB_TRY(fb_bdf_real(c, 3 + (size_t)k, "X", 1, 0.0, &g->x[k], err));
  FB_TRY(fb_bdf_int(c, 6, "CD", 1, 0, &g->cd, err));
  if (g->cd < 0) return fb_bdf_field_error(c, 6, "CD", "a system id >= 0 or blank", err);
  for (int k = 0; k < 3; k++) /* resolved with the systems (bdf_coord.c) */
    g->cd_axes[k][k] = 1.0;
  g->at_cp[0] = c->nf > 2 ? c->line[2] : c->line0, g->at_cp[1] = c->nf > 2 ? c->col[2] : 1;
  g->at_cd[0] = c->nf > 6 ? c->line[6] : c->line0, g->at_cd[1] = c->nf > 6 ? c->col[6] : 1;
  FB_TRY(fb_bdf_dofs(c, 7, "PS", 1, &g->ps, err));
  FB_TRY(fb_bdf_int(c, 8, "SEID", 1, 0, &seid, err));
  if (g->id <= 0) return fb_bdf_field_error(c, 1, "ID", "a positive integer", err);
  FB_TRY(fb_bdf_no_more(c, 9, err));
  g->loc = fb_loc(c);
  p->deck->ngrid++;
  return FB_OK;
}

/* CBAR / CBEAM: orientation by X1,X2,X3 or G0, offsets W1A..W3B (OFFT GGG only). */
static fbStatus fb_card_bar(fbBdfParse *p, const fbBdfCard *c, int is_beam, fbError *err) {
  if (!FB_PUSH(p, beams, nbeam, cap_beam)) return err->status;
  fbBdfBeam *b = &p->deck->beams[p->deck->nbeam];
  memset(b, 0, sizeof *b);
  b->is_beam = is_beam;
  FB_TRY(fb_bdf_int(c, 1, "EID", 0, 0, &b->id, err));
  FB_TRY(fb_bdf_int(c, 2, "PID", 1, b->id, &b->pid, err));
  FB_TRY(fb_bdf_int(c, 3, "GA", 0, 0, &b->ga, err));
  FB_TRY(fb_bdf_int(c, 4, "GB", 0, 0, &b->gb, err));
  b->at_pid = fb_bdf_at(c, 2), b->at_ga = fb_bdf_at(c, 3), b->at_gb = fb_bdf_at(c, 4);
  b->at_g0 = fb_bdf_at(c, 5);
  if (fb_bdf_is_int(c, 5) && fb_bdf_blank(c, 6) && fb_bdf_blank(c, 7)) {
    FB_TRY(fb_bdf_int(c, 5, "G0", 0, 0, &b->g0, err));
  } else {
    for (int k = 0; k < 3; k++)
      FB_TRY(fb_bdf_real(c, 5 + (size_t)k, "X", 0, 0.0, &b->v[k], err));
  }
  if (!fb_bdf_blank(c, 8)) {
    if (strcasecmp(c->f[8], "GGG") && strcasecmp(c->f[8], "BGG"))
      return fb_bdf_field_error(c, 8, "OFFT", "GGG or blank (others unsupported)", err);
    b->v_basic = !strcasecmp(c->f[8], "BGG");
  }
  int pa, pb;
  FB_TRY(fb_bdf_int(c, 9, "PA", 1, 0, &pa, err));
  FB_TRY(fb_bdf_int(c, 10, "PB", 1, 0, &pb, err));
  if (pa) return fb_bdf_field_error(c, 9, "PA", "blank (pin flags unsupported)", err);
  if (pb) return fb_bdf_field_error(c, 10, "PB", "blank (pin flags unsupported)", err);
  for (int k = 0; k < 3; k++) {
    FB_TRY(fb_bdf_real(c, 11 + (size_t)k, "WA", 1, 0.0, &b->wa[k], err));
    FB_TRY(fb_bdf_real(c, 14 + (size_t)k, "WB", 1, 0.0, &b->wb[k], err));
  }
  if (is_beam) {
    int sa, sb;
    FB_TRY(fb_bdf_int(c, 17, "SA", 1, 0, &sa, err));
    FB_TRY(fb_bdf_int(c, 18, "SB", 1, 0, &sb, err));
    if (sa || sb)
      return fb_bdf_field_error(c, sa ? 17 : 18, "SA/SB",
                                "blank (warping DOF "
                                "unsupported)",
                                err);
  }
  FB_TRY(fb_bdf_no_more(c, is_beam ? 19 : 17, err));
  if (b->ga == b->gb) return fb_bdf_field_error(c, 4, "GB", "a grid other than GA", err);
  b->group = c->group;
  b->loc = fb_loc(c);
  p->deck->nbeam++;
  return FB_OK;
}

/* The CONM2 inertia [I11 -I21 -I31; -I21 I22 -I32; -I31 -I32 I33] is that of a real body. */
static fbStatus fb_conm2_inertia(const fbBdfCard *c, const double *in, fbError *err) {
  const double I[3][3] = {
      {in[0], -in[1], -in[3]}, {-in[1], in[2], -in[4]}, {-in[3], -in[4], in[5]}};
  const char *why = fb_inertia_check(I, FB_BDF_INERTIA_TOL);
  if (!why) return FB_OK;
  int line = c->nf > 9 ? c->line[9] : c->line0, col = c->nf > 9 ? c->col[9] : 1;
  return fb_error_set(err, FB_ERR_INPUT,
                      "%s:%d:%d: CONM2 fields I11..I33: expected %s (to %g of the trace), found "
                      "I11 %g, I21 %g, I22 %g, I31 %g, I32 %g, I33 %g",
                      c->file, line, col, why, FB_BDF_INERTIA_TOL, in[0], in[1], in[2], in[3],
                      in[4], in[5]);
}

static fbStatus fb_card_conm2(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  if (!FB_PUSH(p, conm2s, nconm2, cap_conm2)) return err->status;
  fbBdfConm2 *m = &p->deck->conm2s[p->deck->nconm2];
  int cid;
  FB_TRY(fb_bdf_int(c, 1, "EID", 0, 0, &m->id, err));
  FB_TRY(fb_bdf_int(c, 2, "G", 0, 0, &m->grid, err));
  m->at_g = fb_bdf_at(c, 2);
  FB_TRY(fb_bdf_int(c, 3, "CID", 1, 0, &cid, err));
  if (cid < -1) return fb_bdf_field_error(c, 3, "CID", "a system id >= -1 or blank", err);
  m->cid = cid;
  FB_TRY(fb_bdf_real(c, 4, "M", 1, 0.0, &m->m, err));
  for (int k = 0; k < 3; k++)
    FB_TRY(fb_bdf_real(c, 5 + (size_t)k, "X", 1, 0.0, &m->off[k], err));
  for (int k = 0; k < 6; k++)
    FB_TRY(fb_bdf_real(c, 9 + (size_t)k, "I", 1, 0.0, &m->inertia[k], err));
  FB_TRY(fb_bdf_no_more(c, 15, err));
  if (m->m < 0) return fb_bdf_field_error(c, 4, "M", "a mass >= 0", err);
  FB_TRY(fb_conm2_inertia(c, m->inertia, err));
  m->group = cid == -1 ? -2 : c->group; /* -2 marks absolute CG position until resolved */
  m->loc = fb_loc(c);
  p->deck->nconm2++;
  return FB_OK;
}

/* Whether a symmetric 6x6 matrix is positive semi-definite (to tol of its largest diagonal
 * term): Gaussian elimination, a pivot at zero needing a zero row beside it. */
static int fb_psd6(const double in[6][6]) {
  double A[6][6], big = 0;
  memcpy(A, in, sizeof A);
  for (int k = 0; k < 6; k++)
    big = fmax(big, fabs(A[k][k]));
  double tol = 1e-9 * big;
  for (int k = 0; k < 6; k++) {
    if (A[k][k] < -tol) return 0;
    if (A[k][k] <= tol) {
      for (int j = k + 1; j < 6; j++)
        if (fabs(A[k][j]) > sqrt(tol * big)) return 0;
      continue;
    }
    for (int i = k + 1; i < 6; i++)
      for (int j = k + 1; j < 6; j++)
        A[i][j] -= A[i][k] * A[k][j] / A[k][k];
  }
  return 1;
}

/* CONM1 EID G CID M11 M21 M22 M31 M32 / M33 ... M53 / M54 ... M66: the lower triangle by rows
 * of a 6x6 mass matrix at G, CID 0 (the basic frame). */
static fbStatus fb_card_conm1(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  if (!FB_PUSH(p, conm1s, nconm1, cap_conm1)) return err->status;
  fbBdfConm1 *m = &p->deck->conm1s[p->deck->nconm1];
  memset(m, 0, sizeof *m);
  int cid;
  FB_TRY(fb_bdf_int(c, 1, "EID", 0, 0, &m->id, err));
  FB_TRY(fb_bdf_int(c, 2, "G", 0, 0, &m->grid, err));
  m->at_g = fb_bdf_at(c, 2);
  FB_TRY(fb_bdf_int(c, 3, "CID", 1, 0, &cid, err));
  if (cid != 0) return fb_bdf_field_error(c, 3, "CID", "0 or blank (others unsupported)", err);
  size_t f = 4;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j <= i; j++, f++) {
      char what[8];
      snprintf(what, sizeof what, "M%d%d", i + 1, j + 1);
      FB_TRY(fb_bdf_real(c, f, what, 1, 0.0, &m->m[i][j], err));
      m->m[j][i] = m->m[i][j];
    }
  FB_TRY(fb_bdf_no_more(c, 25, err));
  if (!fb_psd6((const double(*)[6])m->m))
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:%d: CONM1 fields M11..M66: expected a positive semi-definite "
                        "mass matrix, found one with a negative eigenvalue",
                        c->file, c->line0, c->col[0]);
  m->loc = fb_loc(c);
  p->deck->nconm1++;
  return FB_OK;
}

static fbStatus fb_card_celas(fbBdfParse *p, const fbBdfCard *c, int type, fbError *err) {
  if (!FB_PUSH(p, springs, nspring, cap_spring)) return err->status;
  fbBdfSpring *s = &p->deck->springs[p->deck->nspring];
  memset(s, 0, sizeof *s);
  FB_TRY(fb_bdf_int(c, 1, "EID", 0, 0, &s->id, err));
  if (type == 1)
    FB_TRY(fb_bdf_int(c, 2, "PID", 1, s->id, &s->pid, err));
  else
    FB_TRY(fb_bdf_real(c, 2, "K", 0, 0.0, &s->k, err));
  if (type == 2 && s->k < 0) return fb_bdf_field_error(c, 2, "K", "a stiffness >= 0", err);
  FB_TRY(fb_bdf_int(c, 3, "G1", 0, 0, &s->g1, err));
  FB_TRY(fb_bdf_int(c, 4, "C1", 1, 0, &s->c1, err));
  FB_TRY(fb_bdf_int(c, 5, "G2", 1, 0, &s->g2, err));
  FB_TRY(fb_bdf_int(c, 6, "C2", 1, 0, &s->c2, err));
  s->at_pid = fb_bdf_at(c, 2), s->at_g1 = fb_bdf_at(c, 3), s->at_g2 = fb_bdf_at(c, 5);
  if (s->c1 < 1 || s->c1 > 6) return fb_bdf_field_error(c, 4, "C1", "a component 1-6", err);
  if (s->g2 && (s->c2 < 1 || s->c2 > 6))
    return fb_bdf_field_error(c, 6, "C2", "a component 1-6", err);
  if (s->g2 == s->g1 && s->c2 == s->c1) /* QRG: the two connection points must differ */
    return fb_bdf_field_error(c, 5, "G2", "a grid or component other than G1, C1", err);
  if (type == 2) {
    double ge, sc;
    FB_TRY(fb_bdf_real(c, 7, "GE", 1, 0.0, &ge, err));
    FB_TRY(fb_bdf_real(c, 8, "S", 1, 0.0, &sc, err));
  }
  FB_TRY(fb_bdf_no_more(c, type == 2 ? 9 : 7, err));
  s->group = c->group;
  s->loc = fb_loc(c);
  p->deck->nspring++;
  return FB_OK;
}

static fbStatus fb_card_pelas(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  for (size_t k = 0; k < 2; k++) {
    if (k == 1 && fb_bdf_blank(c, 5)) break;
    if (!FB_PUSH(p, pelas, npelas, cap_pelas)) return err->status;
    fbBdfPelas *e = &p->deck->pelas[p->deck->npelas];
    double ge, sc;
    FB_TRY(fb_bdf_int(c, 1 + 4 * k, "PID", 0, 0, &e->id, err));
    FB_TRY(fb_bdf_real(c, 2 + 4 * k, "K", 0, 0.0, &e->k, err));
    if (e->k < 0) return fb_bdf_field_error(c, 2 + 4 * k, "K", "a stiffness >= 0", err);
    FB_TRY(fb_bdf_real(c, 3 + 4 * k, "GE", 1, 0.0, &ge, err));
    FB_TRY(fb_bdf_real(c, 4 + 4 * k, "S", 1, 0.0, &sc, err));
    e->loc = fb_loc(c);
    p->deck->npelas++;
  }
  return fb_bdf_no_more(c, 9, err);
}

static fbStatus fb_card_rbe2(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  if (!FB_PUSH(p, rbe2s, nrbe2, cap_rbe2)) return err->status;
  fbBdfRbe2 *r = &p->deck->rbe2s[p->deck->nrbe2];
  memset(r, 0, sizeof *r);
  FB_TRY(fb_bdf_int(c, 1, "EID", 0, 0, &r->id, err));
  FB_TRY(fb_bdf_int(c, 2, "GN", 0, 0, &r->gn, err));
  FB_TRY(fb_bdf_dofs(c, 3, "CM", 0, &r->cm, err));
  r->dep = calloc(c->nf, sizeof *r->dep);
  r->at_dep = calloc(c->nf, sizeof *r->at_dep);
  p->deck->nrbe2++; /* owned by the deck from here, so it is freed on error */
  if (!r->dep || !r->at_dep) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  r->at_gn = fb_bdf_at(c, 2);
  size_t i = 4;
  for (; i < c->nf; i++) {
    if (fb_bdf_blank(c, i)) continue;
    if (!fb_bdf_is_int(c, i)) break; /* ALPHA (real) ends the list */
    FB_TRY(fb_bdf_int(c, i, "GM", 0, 0, &r->dep[r->ndep], err));
    r->at_dep[r->ndep++] = fb_bdf_at(c, i);
  }
  if (i < c->nf) {
    FB_TRY(fb_bdf_real(c, i, "ALPHA", 1, 0.0, &r->alpha, err));
    FB_TRY(fb_bdf_no_more(c, i + 1, err));
  }
  if (r->ndep == 0) return fb_bdf_field_error(c, 4, "GM1", "a dependent grid", err);
  r->loc = fb_loc(c);
  return FB_OK;
}

static fbStatus fb_add_spc(fbBdfParse *p, const fbBdfCard *c, size_t gi, int sid, int grid,
                           int dofs, double value, fbError *err) {
  if (!FB_PUSH(p, spcs, nspc, cap_spc)) return err->status;
  fbBdfSpc *s = &p->deck->spcs[p->deck->nspc++];
  s->sid = sid;
  s->grid = grid;
  s->grid_thru = 0;
  s->dofs = dofs;
  s->value = value;
  s->at_g = fb_bdf_at(c, gi);
  s->loc = fb_loc(c);
  return FB_OK;
}

static fbStatus fb_card_spc(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  int sid, g, dofs;
  double v;
  FB_TRY(fb_bdf_int(c, 1, "SID", 0, 0, &sid, err));
  for (size_t k = 0; k < 2; k++) {
    if (k == 1 && fb_bdf_blank(c, 5)) break;
    FB_TRY(fb_bdf_int(c, 2 + 3 * k, "G", 0, 0, &g, err));
    FB_TRY(fb_bdf_dofs(c, 3 + 3 * k, "C", 1, &dofs, err));
    FB_TRY(fb_bdf_real(c, 4 + 3 * k, "D", 1, 0.0, &v, err));
    if (v != 0.0)
      return fb_bdf_field_error(c, 4 + 3 * k, "D",
                                "0.0 (modes: no enforced "
                                "motion)",
                                err);
    FB_TRY(fb_add_spc(p, c, 2 + 3 * k, sid, g, dofs, v, err));
  }
  return fb_bdf_no_more(c, 8, err);
}

static fbStatus fb_card_spc1(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  int sid, dofs;
  FB_TRY(fb_bdf_int(c, 1, "SID", 0, 0, &sid, err));
  FB_TRY(fb_bdf_dofs(c, 2, "C", 0, &dofs, err));
  if (c->nf > 4 && !strcasecmp(c->f[4], "THRU")) {
    int g1, g2;
    FB_TRY(fb_bdf_int(c, 3, "G1", 0, 0, &g1, err));
    FB_TRY(fb_bdf_int(c, 5, "G2", 0, 0, &g2, err));
    if (g2 < g1) return fb_bdf_field_error(c, 5, "G2", "an id >= G1", err);
    /* one entry for the range (1 THRU 99999999 took 2.4 GB as one entry per id) */
    FB_TRY(fb_add_spc(p, c, 3, sid, g1, dofs, 0.0, err));
    p->deck->spcs[p->deck->nspc - 1].grid_thru = g2;
    return fb_bdf_no_more(c, 6, err);
  }
  for (size_t i = 3; i < c->nf; i++) {
    if (fb_bdf_blank(c, i)) continue;
    int g;
    FB_TRY(fb_bdf_int(c, i, "G", 0, 0, &g, err));
    FB_TRY(fb_add_spc(p, c, i, sid, g, dofs, 0.0, err));
  }
  return FB_OK;
}

/* MAT1 MID E G NU RHO A TREF GE / ST SC SS MCSID: NASTRAN's rules, two of E, G, NU give the
 * third; a beam needs E > 0 and G > 0, so E or G and one more of the three must be given. */
static fbStatus fb_mat1_moduli(const fbBdfCard *c, fbBdfMat *m, fbError *err) {
  int hasE = !fb_bdf_blank(c, 2), hasG = !fb_bdf_blank(c, 3), hasNU = !fb_bdf_blank(c, 4);
  double E = 0, G = 0, nu = 0;
  FB_TRY(fb_bdf_real(c, 2, "E", 1, 0.0, &E, err));
  FB_TRY(fb_bdf_real(c, 3, "G", 1, 0.0, &G, err));
  FB_TRY(fb_bdf_real(c, 4, "NU", 1, 0.0, &nu, err));
  if (hasE && !(E > 0)) return fb_bdf_field_error(c, 2, "E", "a Young's modulus > 0", err);
  if (hasG && !(G > 0)) return fb_bdf_field_error(c, 3, "G", "a shear modulus > 0", err);
  if (hasNU && !(nu > -1.0 && nu <= 0.5))
    return fb_bdf_field_error(c, 4, "NU", "a Poisson's ratio in (-1, 0.5]", err);
  if (!hasE && !hasG) return fb_bdf_field_error(c, 2, "E", "E or G", err);
  if (!hasNU && (!hasE || !hasG))
    return fb_bdf_field_error(c, hasE ? 3 : 2, hasE ? "G" : "E",
                              "a value or NU (a beam needs both E and G)", err);
  if (!hasG) G = E / (2.0 * (1.0 + nu));
  if (!hasE) E = 2.0 * (1.0 + nu) * G;
  if (!hasNU) {
    nu = E / (2.0 * G) - 1.0;
    if (!(nu > -1.0 && nu <= 0.5))
      return fb_bdf_field_error(c, 3, "G", "a shear modulus with NU = E/(2G) - 1 in (-1, 0.5]",
                                err);
  }
  m->E = E;
  m->G = G;
  m->nu = nu;
  return FB_OK;
}

static fbStatus fb_card_mat1(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  if (!FB_PUSH(p, mats, nmat, cap_mat)) return err->status;
  fbBdfMat *m = &p->deck->mats[p->deck->nmat];
  FB_TRY(fb_bdf_int(c, 1, "MID", 0, 0, &m->id, err));
  FB_TRY(fb_mat1_moduli(c, m, err));
  FB_TRY(fb_bdf_real(c, 5, "RHO", 1, 0.0, &m->rho, err));
  if (!(m->rho >= 0)) return fb_bdf_field_error(c, 5, "RHO", "a density >= 0", err);
  static const char *const more[] = {"A", "TREF", "GE", "ST", "SC", "SS"};
  for (size_t i = 0; i < 6; i++) { /* no effect on modes, but numbers */
    double v;
    FB_TRY(fb_bdf_real(c, 6 + i, more[i], 1, 0.0, &v, err));
  }
  int mcsid;
  FB_TRY(fb_bdf_int(c, 12, "MCSID", 1, 0, &mcsid, err));
  FB_TRY(fb_bdf_no_more(c, 13, err));
  m->loc = fb_loc(c);
  p->deck->nmat++;
  return FB_OK;
}

/* PARAMs that only steer NASTRAN's output (printing, post-processing files, checks of the
 * solution, resequencing): accepted, listed in one warning. */
static const char *const fb_param_output[] = {
    "POST",     "POSTEXT",  "PRTMAXIM", "OGEOM",    "AUTOSKIP", "NOCOMPS",  "MAXRATIO", "BAILOUT",
    "OUGCORD",  "PRGPST",   "PATVER",   "EST",      "SRCOMPS",  "PRTGPL",   "PRTGPDT",  "PRTCSTM",
    "PRTBGPDT", "PRTEQXIN", "PRTGPTT",  "USETPRT",  "NEWSEQ",   "SEQOUT",   "OMACHPR",  "CHECKOUT",
    "DBALL",    "DBDICT",   "ERROR",    "EXTOUT",   "OLDSEQ",   "PRTRESLT", "PRTMGG",   "PRTKGG",
    "NASPRT",   "OPGTKG",   "OMID",     "PRTPCOEF", "SESDAMP",  "BIGSTRN",  "CURVPLOT", "SECOMB",
    "TINY",     "ADSTAT",   "PEDGEP",   "EPPRT",    "OPTEXIT",  "OPPHIPA",  "PROUT",    "RMSINT",
    "XFLAG",    NULL};

/* A PARAM's V1 as YES or NO. */
static fbStatus fb_param_yesno(const fbBdfCard *c, int *out, fbError *err) {
  if (fb_bdf_blank(c, 2)) return fb_bdf_field_error(c, 2, "V1", "YES or NO", err);
  if (!strcasecmp(c->f[2], "YES"))
    *out = 1;
  else if (!strcasecmp(c->f[2], "NO"))
    *out = 0;
  else
    return fb_bdf_field_error(c, 2, "V1", "YES or NO", err);
  return FB_OK;
}

/* PARAM N V1: those that change K or M applied (WTMASS, COUPMASS, AUTOSPC), K6ROT and GRDPNT
 * recorded (no shells; the weight output's reference point), SNORM, AUTOMSET and RESVEC
 * without effect on this reader's elements, the output-only ones noted; any other refused. */
static fbStatus fb_card_param(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  if (fb_bdf_blank(c, 1)) return fb_bdf_field_error(c, 1, "N", "a parameter name", err);
  const char *n = c->f[1];
  fbBdfDeck *d = p->deck;
  if (!strcasecmp(n, "COUPMASS")) {
    FB_TRY(fb_bdf_int(c, 2, "V1", 0, 0, &d->coupmass, err));
  } else if (!strcasecmp(n, "WTMASS")) {
    FB_TRY(fb_bdf_real(c, 2, "V1", 0, 1.0, &d->wtmass, err));
    if (!(d->wtmass > 0)) return fb_bdf_field_error(c, 2, "V1", "a factor > 0", err);
  } else if (!strcasecmp(n, "AUTOSPC")) {
    FB_TRY(fb_param_yesno(c, &d->autospc, err));
  } else if (!strcasecmp(n, "K6ROT")) {
    FB_TRY(fb_bdf_real(c, 2, "V1", 0, 100.0, &d->k6rot, err));
    if (!(d->k6rot >= 0)) return fb_bdf_field_error(c, 2, "V1", "a factor >= 0", err);
  } else if (!strcasecmp(n, "GRDPNT")) {
    FB_TRY(fb_bdf_int(c, 2, "V1", 0, -1, &d->grdpnt, err));
    if (d->grdpnt < -1) return fb_bdf_field_error(c, 2, "V1", "a grid id, 0 or -1", err);
    d->grdpnt_at = fb_loc(c);
    d->grdpnt_field = fb_bdf_at(c, 2);
  } else if (!strcasecmp(n, "SNORM") || !strcasecmp(n, "AUTOMSET") || !strcasecmp(n, "RESVEC")) {
    return FB_OK; /* shell normals, MPC dependents, NASTRAN's residual vectors: README */
  } else {
    size_t i = 0;
    while (fb_param_output[i] && strcasecmp(n, fb_param_output[i]))
      i++;
    if (!fb_param_output[i])
      return fb_bdf_field_error(c, 1, "N",
                                "a PARAM that changes K or M (WTMASS, COUPMASS, AUTOSPC, K6ROT, "
                                "GRDPNT) or one that only steers output (POST, PRTMAXIM, ...)",
                                err);
    fb_bdf_note(d->ignored_params, sizeof d->ignored_params, fb_param_output[i]);
    return FB_OK;
  }
  return fb_bdf_no_more(c, 3, err);
}

static fbStatus fb_card_eigrl(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  if (!FB_PUSH(p, eigrls, neigrl, cap_eigrl)) return err->status;
  fbBdfEigrl *e = &p->deck->eigrls[p->deck->neigrl];
  FB_TRY(fb_bdf_int(c, 1, "SID", 0, 0, &e->sid, err));
  FB_TRY(fb_bdf_real(c, 2, "V1", 1, 0.0, &e->v1, err));
  FB_TRY(fb_bdf_real(c, 3, "V2", 1, 0.0, &e->v2, err));
  FB_TRY(fb_bdf_int(c, 4, "ND", 1, 0, &e->nd, err));
  if (e->nd < 0) return fb_bdf_field_error(c, 4, "ND", "a number of modes >= 0", err);
  if (!fb_bdf_blank(c, 2) && !fb_bdf_blank(c, 3) && !(e->v2 > e->v1))
    return fb_bdf_field_error(c, 3, "V2", "a frequency > V1", err);
  p->deck->neigrl++;
  return FB_OK;
}

/* The card table: name, handler. */
typedef fbStatus (*fbCardFn)(fbBdfParse *, const fbBdfCard *, fbError *);
static fbStatus fb_c_cbar(fbBdfParse *p, const fbBdfCard *c, fbError *e) {
  return fb_card_bar(p, c, 0, e);
}
static fbStatus fb_c_cbeam(fbBdfParse *p, const fbBdfCard *c, fbError *e) {
  return fb_card_bar(p, c, 1, e);
}
static fbStatus fb_c_celas1(fbBdfParse *p, const fbBdfCard *c, fbError *e) {
  return fb_card_celas(p, c, 1, e);
}
static fbStatus fb_c_celas2(fbBdfParse *p, const fbBdfCard *c, fbError *e) {
  return fb_card_celas(p, c, 2, e);
}
/* Cards that define output sets or unused properties: accepted, no effect on K or M. */
static fbStatus fb_c_ignore(fbBdfParse *p, const fbBdfCard *c, fbError *e) {
  (void)p, (void)c, (void)e;
  return FB_OK;
}

static const struct {
  const char *name;
  fbCardFn fn;
} fb_cards[] = {
    {"GRID", fb_card_grid},         {"CBAR", fb_c_cbar},
    {"CBEAM", fb_c_cbeam},          {"PBAR", fb_card_pbar},
    {"PBEAM", fb_card_pbeam},       {"PBARL", fb_card_pbarl},
    {"PBEAML", fb_card_pbarl},      {"MAT1", fb_card_mat1},
    {"CONM2", fb_card_conm2},       {"CONM1", fb_card_conm1},
    {"CELAS1", fb_c_celas1},        {"CELAS2", fb_c_celas2},
    {"PELAS", fb_card_pelas},       {"RBE2", fb_card_rbe2},
    {"RBE3", fb_bdf_card_rbe3},     {"SPC", fb_card_spc},
    {"SPC1", fb_card_spc1},         {"PARAM", fb_card_param},
    {"EIGRL", fb_card_eigrl},       {"PROD", fb_c_ignore},
    {"USET", fb_c_ignore},          {"USET1", fb_c_ignore},
    {"CORD1R", fb_bdf_card_cord},   {"CORD1C", fb_bdf_card_cord},
    {"CORD1S", fb_bdf_card_cord},   {"CORD2R", fb_bdf_card_cord},
    {"CORD2C", fb_bdf_card_cord},   {"CORD2S", fb_bdf_card_cord},
    {"CBUSH", fb_bdf_card_cbush},   {"PBUSH", fb_bdf_card_pbush},
    {"PSHELL", fb_bdf_card_pshell}, {"CQUAD4", fb_bdf_card_cquad4},
    {"CTRIA3", fb_bdf_card_ctria3}, {"RBAR", fb_bdf_card_rbar},
};

fbStatus fb_bdf_card(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  for (size_t i = 0; i < sizeof fb_cards / sizeof fb_cards[0]; i++)
    if (!strcmp(c->name, fb_cards[i].name)) return fb_cards[i].fn(p, c, err);
  return fb_error_set(
      err, FB_ERR_INPUT,
      "%s:%d:%d: unsupported bulk data card '%s' (supported: GRID, CBAR, CBEAM, "
      "PBAR, PBEAM, PBARL, PBEAML, MAT1, CONM1, CONM2, CELAS1, CELAS2, PELAS, RBE2, RBE3, RBAR, "
      "SPC, SPC1, PARAM, EIGRL, PROD, USET, USET1, CORD1R/C/S, CORD2R/C/S, CBUSH, PBUSH, "
      "PSHELL, CQUAD4, CTRIA3)",
      c->file, c->line0, c->col[0], c->name);
}

static int fb_grid_cmp(const void *a, const void *b) {
  int x = ((const fbBdfGrid *)a)->id, y = ((const fbBdfGrid *)b)->id;
  return (x > y) - (x < y);
}

long fb_bdf_grid_index(const fbBdfDeck *d, int id) {
  size_t lo = 0, hi = d->ngrid;
  while (lo < hi) {
    size_t mid = (lo + hi) / 2;
    if (d->grids[mid].id < id)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < d->ngrid && d->grids[lo].id == id ? (long)lo : -1;
}

/* The grid id of an element's field (at, named what) is defined. */
#define FB_NEED_GRID(e, card, at, gid, what)                                                       \
  do {                                                                                             \
    if (fb_bdf_grid_index(d, (gid)) < 0)                                                           \
      return fb_bdf_undefined((e)->loc.file, (at), (card), (e)->id, (what), "GRID", (gid), err);   \
  } while (0)

/* What the case control and the PARAMs name exists: the SPC set, the EIGRL of METHOD, the
 * GRDPNT grid (NASTRAN stops on each). */
static fbStatus fb_bdf_control_refs(const fbBdfDeck *d, fbError *err) {
  size_t i = 0;
  while (d->case_spc > 0 && i < d->nspc && d->spcs[i].sid != d->case_spc)
    i++;
  if (d->case_spc > 0 && i == d->nspc)
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d: case control SPC = %d: expected an SPC or SPC1 set %d in the "
                        "bulk data, found none",
                        d->case_spc_at.file, d->case_spc_at.line, d->case_spc, d->case_spc);
  i = 0;
  while (d->case_method > 0 && i < d->neigrl && d->eigrls[i].sid != d->case_method)
    i++;
  if (d->case_method > 0 && i == d->neigrl)
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d: case control METHOD = %d: expected an EIGRL %d in the bulk data, "
                        "found none",
                        d->case_method_at.file, d->case_method_at.line, d->case_method,
                        d->case_method);
  if (d->grdpnt > 0 && fb_bdf_grid_index(d, d->grdpnt) < 0)
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:%d: PARAM GRDPNT field %d (V1): expected a defined GRID (or 0, -1), "
                        "found %d",
                        d->grdpnt_at.file, d->grdpnt_field.line, d->grdpnt_field.col,
                        d->grdpnt_field.field, d->grdpnt);
  return FB_OK;
}

/* Sort grids, check ids and references, resolve CELAS1 through PELAS and CONM2 CID=-1. */
fbStatus fb_bdf_finish(fbBdfParse *p, fbError *err) {
  fbBdfDeck *d = p->deck;
  if (d->ngrid) qsort(d->grids, d->ngrid, sizeof *d->grids, fb_grid_cmp);
  for (size_t i = 1; i < d->ngrid; i++)
    if (d->grids[i].id == d->grids[i - 1].id)
      return fb_error_set(err, FB_ERR_INPUT, "%s:%d: GRID %d defined twice (also %s:%d)",
                          d->grids[i].loc.file, d->grids[i].loc.line, d->grids[i].id,
                          d->grids[i - 1].loc.file, d->grids[i - 1].loc.line);
  for (size_t i = 0; i < d->nbeam; i++) {
    fbBdfBeam *b = &d->beams[i];
    const char *card = b->is_beam ? "CBEAM" : "CBAR";
    FB_NEED_GRID(b, card, b->at_ga, b->ga, "GA");
    FB_NEED_GRID(b, card, b->at_gb, b->gb, "GB");
    if (b->g0) FB_NEED_GRID(b, card, b->at_g0, b->g0, "G0");
  }
  for (size_t i = 0; i < d->nconm2; i++)
    FB_NEED_GRID(&d->conm2s[i], "CONM2", d->conm2s[i].at_g, d->conm2s[i].grid, "G");
  for (size_t i = 0; i < d->nconm1; i++)
    FB_NEED_GRID(&d->conm1s[i], "CONM1", d->conm1s[i].at_g, d->conm1s[i].grid, "G");
  /* systems, CP positions and CD frames to basic before anything uses the geometry */
  fbStatus cst = fb_bdf_coord_finish(d, err);
  if (cst != FB_OK) return cst;
  for (size_t i = 0; i < d->nconm2; i++) {
    fbBdfConm2 *m = &d->conm2s[i];
    if (m->group == -2) { /* CID = -1: X is the centre of mass in the basic frame */
      const double *x = d->grids[fb_bdf_grid_index(d, m->grid)].x;
      for (int k = 0; k < 3; k++)
        m->off[k] -= x[k];
      m->group = -1;
    }
  }
  for (size_t i = 0; i < d->nspring; i++) {
    fbBdfSpring *s = &d->springs[i];
    const char *card = s->pid ? "CELAS1" : "CELAS2";
    FB_NEED_GRID(s, card, s->at_g1, s->g1, "G1");
    if (s->g2) FB_NEED_GRID(s, card, s->at_g2, s->g2, "G2");
    if (!s->pid) continue;
    size_t j = 0;
    while (j < d->npelas && d->pelas[j].id != s->pid)
      j++;
    if (j == d->npelas)
      return fb_bdf_undefined(s->loc.file, s->at_pid, "CELAS1", s->id, "PID", "PELAS", s->pid, err);
    s->k = d->pelas[j].k;
  }
  for (size_t i = 0; i < d->nrbe2; i++) {
    const fbBdfRbe2 *r = &d->rbe2s[i];
    const char *card = r->is_rbar ? "RBAR" : "RBE2";
    const char *gn = r->is_rbar ? (r->is_rbar == 1 ? "GA" : "GB") : "GN";
    const char *gm = r->is_rbar ? (r->is_rbar == 1 ? "GB" : "GA") : "GM";
    FB_NEED_GRID(r, card, r->at_gn, r->gn, gn);
    for (int k = 0; k < r->ndep; k++)
      FB_NEED_GRID(r, card, r->at_dep[k], r->dep[k], gm);
  }
  FB_TRY(fb_bdf_bush_finish(d, err));
  FB_TRY(fb_bdf_shell_finish(d, err));
  FB_TRY(fb_bdf_rbe3_finish(d, err));
  FB_TRY(fb_bdf_control_refs(d, err));
  return fb_bdf_props_finish(d, err);
}
