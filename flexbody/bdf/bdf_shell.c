/* PSHELL, CQUAD4 and CTRIA3 read field by field as the MSC QRG defines them, with located
 * errors, and their resolution once all cards are read: the grids, the PSHELL and its MAT1s,
 * the material system MCID and the corner thicknesses. Features not modelled are refused with
 * the field named: ZOFFS, MID4, MID2 = -1 (plane strain). */
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "bdf_internal.h"

#define FB_TRY(x)                                                                                  \
  do {                                                                                             \
    fbStatus st_ = (x);                                                                            \
    if (st_ != FB_OK) return st_;                                                                  \
  } while (0)

/* TS/T default of the QRG (5/6 written to six digits). */
#define FB_PSHELL_TS_T 0.833333

static fbStatus fb_shell_blank_from(const fbBdfCard *c, size_t from, size_t to, fbError *err) {
  for (size_t i = from; i < c->nf && i < to; i++)
    if (!fb_bdf_blank(c, i)) return fb_bdf_field_error(c, i, "unused", "blank", err);
  return FB_OK;
}

static void fb_shell_at(const fbBdfCard *c, size_t i, int at[2]) {
  at[0] = i < c->nf ? c->line[i] : c->line0;
  at[1] = i < c->nf ? c->col[i] : 1;
}

/* A MID field: blank 0, else a positive id. */
static fbStatus fb_pshell_mid(const fbBdfCard *c, size_t i, const char *what, int *mid, int at[2],
                              fbError *err) {
  FB_TRY(fb_bdf_int(c, i, what, 1, 0, mid, err));
  if (*mid < 0 || (fb_bdf_is_int(c, i) && *mid == 0))
    return fb_bdf_field_error(c, i, what,
                              *mid == -1 ? "a MAT1 id or blank (plane strain MID2 = -1 unsupported)"
                                         : "a MAT1 id or blank",
                              err);
  fb_shell_at(c, i, at);
  return FB_OK;
}

/* PSHELL PID MID1 T MID2 12I/T**3 MID3 TS/T NSM / Z1 Z2 MID4. */
fbStatus fb_bdf_card_pshell(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  fbBdfDeck *d = p->deck;
  if (!fb_bdf_grow((void **)&d->pshells, &p->cap_pshell, d->npshell, sizeof *d->pshells, err))
    return err->status;
  fbBdfPshell *s = &d->pshells[d->npshell];
  memset(s, 0, sizeof *s);
  FB_TRY(fb_bdf_int(c, 1, "PID", 0, 0, &s->id, err));
  if (s->id <= 0) return fb_bdf_field_error(c, 1, "PID", "a positive integer", err);
  FB_TRY(fb_pshell_mid(c, 2, "MID1", &s->mid1, s->at_mid[0], err));
  FB_TRY(fb_bdf_real(c, 3, "T", 1, 0.0, &s->t, err));
  if (!fb_bdf_blank(c, 3) && !(s->t > 0 && s->t < 1e300))
    return fb_bdf_field_error(c, 3, "T", "a thickness > 0 (or blank with T1-T4 on every element)",
                              err);
  FB_TRY(fb_pshell_mid(c, 4, "MID2", &s->mid2, s->at_mid[1], err));
  FB_TRY(fb_bdf_real(c, 5, "12I/T**3", 1, 1.0, &s->bend_ratio, err));
  if (!(s->bend_ratio > 0 && s->bend_ratio < 1e300))
    return fb_bdf_field_error(c, 5, "12I/T**3", "a ratio > 0", err);
  FB_TRY(fb_pshell_mid(c, 6, "MID3", &s->mid3, s->at_mid[2], err));
  FB_TRY(fb_bdf_real(c, 7, "TS/T", 1, FB_PSHELL_TS_T, &s->ts_ratio, err));
  if (!(s->ts_ratio > 0 && s->ts_ratio < 1e300))
    return fb_bdf_field_error(c, 7, "TS/T", "a ratio > 0", err);
  FB_TRY(fb_bdf_real(c, 8, "NSM", 1, 0.0, &s->nsm, err));
  if (!(s->nsm >= 0 && s->nsm < 1e300))
    return fb_bdf_field_error(c, 8, "NSM", "a mass per area >= 0", err);
  FB_TRY(fb_bdf_real(c, 9, "Z1", 1, -0.5 * s->t, &s->z1, err));
  FB_TRY(fb_bdf_real(c, 10, "Z2", 1, 0.5 * s->t, &s->z2, err));
  if (!fb_bdf_blank(c, 11))
    return fb_bdf_field_error(c, 11, "MID4", "blank (membrane-bending coupling unsupported)", err);
  FB_TRY(fb_shell_blank_from(c, 12, c->nf, err));
  if (!s->mid1 && !s->mid2) return fb_bdf_field_error(c, 2, "MID1", "MID1 or MID2", err);
  for (size_t i = 0; i < d->npshell; i++)
    if (d->pshells[i].id == s->id)
      return fb_error_set(err, FB_ERR_INPUT, "%s:%d:%d: PSHELL %d defined twice (also %s:%d)",
                          c->file, c->line0, c->col[0], s->id, d->pshells[i].loc.file,
                          d->pshells[i].loc.line);
  s->loc = (fbBdfLoc){c->file, c->line0};
  d->npshell++;
  return FB_OK;
}

/* CQUAD4 EID PID G1 G2 G3 G4 THETA/MCID ZOFFS / - TFLAG T1 T2 T3 T4 and CTRIA3 EID PID G1 G2
 * G3 THETA/MCID ZOFFS - / - TFLAG T1 T2 T3 (the continuation's field 2 blank). */
static fbStatus fb_card_shell(fbBdfParse *p, const fbBdfCard *c, int nn, fbError *err) {
  fbBdfDeck *d = p->deck;
  if (!fb_bdf_grow((void **)&d->shells, &p->cap_shell, d->nshell, sizeof *d->shells, err))
    return err->status;
  fbBdfShell *e = &d->shells[d->nshell];
  memset(e, 0, sizeof *e);
  e->nn = nn;
  FB_TRY(fb_bdf_int(c, 1, "EID", 0, 0, &e->id, err));
  if (e->id <= 0) return fb_bdf_field_error(c, 1, "EID", "a positive integer", err);
  FB_TRY(fb_bdf_int(c, 2, "PID", 1, e->id, &e->pid, err));
  if (e->pid <= 0) return fb_bdf_field_error(c, 2, "PID", "a positive integer", err);
  fb_shell_at(c, 2, e->at_pid);
  static const char *const gname[] = {"G1", "G2", "G3", "G4"};
  for (int k = 0; k < nn; k++) {
    size_t f = 3 + (size_t)k;
    FB_TRY(fb_bdf_int(c, f, gname[k], 0, 0, &e->g[k], err));
    if (e->g[k] <= 0) return fb_bdf_field_error(c, f, gname[k], "a grid id > 0", err);
    for (int q = 0; q < k; q++)
      if (e->g[q] == e->g[k])
        return fb_bdf_field_error(c, f, gname[k], "a grid not already on the element", err);
    fb_shell_at(c, f, e->at_g[k]);
  }
  size_t ft = 3 + (size_t)nn; /* THETA/MCID */
  e->mcid = -1;
  if (fb_bdf_is_int(c, ft)) {
    FB_TRY(fb_bdf_int(c, ft, "MCID", 0, 0, &e->mcid, err));
    if (e->mcid < 0) return fb_bdf_field_error(c, ft, "MCID", "a system id >= 0", err);
  } else {
    FB_TRY(fb_bdf_real(c, ft, "THETA", 1, 0.0, &e->theta, err));
  }
  double zoffs;
  FB_TRY(fb_bdf_real(c, ft + 1, "ZOFFS", 1, 0.0, &zoffs, err));
  if (zoffs != 0.0)
    return fb_bdf_field_error(c, ft + 1, "ZOFFS", "0 or blank (offset shells unsupported)", err);
  FB_TRY(fb_shell_blank_from(c, ft + 2, 10, err)); /* to the continuation's TFLAG */
  FB_TRY(fb_bdf_int(c, 10, "TFLAG", 1, 0, &e->tflag, err));
  if (e->tflag != 0 && e->tflag != 1)
    return fb_bdf_field_error(c, 10, "TFLAG", "0, 1 or blank", err);
  static const char *const tname[] = {"T1", "T2", "T3", "T4"};
  for (int k = 0; k < nn; k++) {
    size_t f = 11 + (size_t)k;
    e->tc[k] = -1.0;
    if (fb_bdf_blank(c, f)) continue;
    FB_TRY(fb_bdf_real(c, f, tname[k], 0, 0.0, &e->tc[k], err));
    if (!(e->tc[k] > 0 && e->tc[k] < 1e300))
      return fb_bdf_field_error(c, f, tname[k], "a corner thickness > 0 or blank", err);
  }
  FB_TRY(fb_shell_blank_from(c, 11 + (size_t)nn, c->nf, err));
  e->group = c->group;
  e->col = c->col[0];
  e->loc = (fbBdfLoc){c->file, c->line0};
  d->nshell++;
  return FB_OK;
}

fbStatus fb_bdf_card_cquad4(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  return fb_card_shell(p, c, 4, err);
}

fbStatus fb_bdf_card_ctria3(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  return fb_card_shell(p, c, 3, err);
}

static const char *fb_shell_name(const fbBdfShell *e) { return e->nn == 4 ? "CQUAD4" : "CTRIA3"; }

/* Each MID of a PSHELL names a MAT1. */
static fbStatus fb_pshell_mats(const fbBdfDeck *d, const fbBdfPshell *s, fbError *err) {
  static const char *const name[] = {"MID1", "MID2", "MID3"};
  const int mid[3] = {s->mid1, s->mid2, s->mid3};
  for (int k = 0; k < 3; k++) {
    if (!mid[k]) continue;
    size_t m = 0;
    while (m < d->nmat && d->mats[m].id != mid[k])
      m++;
    if (m == d->nmat)
      return fb_error_set(err, FB_ERR_INPUT,
                          "%s:%d:%d: PSHELL %d field %d (%s): expected a MAT1, found MAT1 %d not "
                          "defined",
                          s->loc.file, s->at_mid[k][0], s->at_mid[k][1], s->id, 3 + 2 * k, name[k],
                          mid[k]);
  }
  return FB_OK;
}

/* One element: its grids and PSHELL exist, MCID is a system, each corner has a thickness. */
static fbStatus fb_shell_resolve(const fbBdfDeck *d, fbBdfShell *e, fbError *err) {
  static const char *const gname[] = {"G1", "G2", "G3", "G4"};
  for (int k = 0; k < e->nn; k++)
    if (fb_bdf_grid_index(d, e->g[k]) < 0)
      return fb_error_set(err, FB_ERR_INPUT, "%s:%d:%d: %s %d %s: grid %d is not defined",
                          e->loc.file, e->at_g[k][0], e->at_g[k][1], fb_shell_name(e), e->id,
                          gname[k], e->g[k]);
  size_t j = 0;
  while (j < d->npshell && d->pshells[j].id != e->pid)
    j++;
  if (j == d->npshell)
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:%d: %s %d field 3 (PID): expected a PSHELL, found PSHELL %d not "
                        "defined",
                        e->loc.file, e->at_pid[0], e->at_pid[1], fb_shell_name(e), e->id, e->pid);
  const fbBdfPshell *s = &d->pshells[j];
  if (e->mcid > 0 && fb_bdf_coord_index(d, e->mcid) < 0)
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d: %s %d MCID: expected a defined coordinate system, found %d",
                        e->loc.file, e->loc.line, fb_shell_name(e), e->id, e->mcid);
  for (int k = 0; k < e->nn; k++) {
    double t = e->tc[k] < 0 ? s->t : e->tflag ? e->tc[k] * s->t : e->tc[k];
    if (!(t > 0))
      return fb_error_set(err, FB_ERR_INPUT,
                          "%s:%d: %s %d T%d: expected a corner thickness (PSHELL %d has T "
                          "blank%s), found %s",
                          e->loc.file, e->loc.line, fb_shell_name(e), e->id, k + 1, s->id,
                          e->tflag ? " and TFLAG = 1 makes Ti relative to it" : "",
                          e->tc[k] < 0 ? "blank" : "zero");
    e->t[k] = t;
  }
  return FB_OK;
}

static int fb_shell_cmp(const void *a, const void *b) {
  const fbBdfShell *x = *(const fbBdfShell *const *)a, *y = *(const fbBdfShell *const *)b;
  return (x->id > y->id) - (x->id < y->id);
}

/* Element ids unique among the shells (QRG: unique among all elements). */
static fbStatus fb_shell_unique(const fbBdfDeck *d, fbError *err) {
  if (d->nshell < 2) return FB_OK;
  const fbBdfShell **s = malloc(d->nshell * sizeof *s);
  if (!s) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  for (size_t i = 0; i < d->nshell; i++)
    s[i] = &d->shells[i];
  qsort(s, d->nshell, sizeof *s, fb_shell_cmp);
  fbStatus st = FB_OK;
  for (size_t i = 1; i < d->nshell && st == FB_OK; i++)
    if (s[i]->id == s[i - 1]->id) {
      const fbBdfShell *a = s[i - 1] < s[i] ? s[i - 1] : s[i], *b = a == s[i] ? s[i - 1] : s[i];
      st = fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:%d: %s %d: element id already used (%s %d at %s:%d)", b->loc.file,
                        b->loc.line, b->col, fb_shell_name(b), b->id, fb_shell_name(a), a->id,
                        a->loc.file, a->loc.line);
    }
  free(s);
  return st;
}

fbStatus fb_bdf_shell_finish(fbBdfDeck *d, fbError *err) {
  FB_TRY(fb_shell_unique(d, err));
  for (size_t i = 0; i < d->npshell; i++)
    FB_TRY(fb_pshell_mats(d, &d->pshells[i], err));
  for (size_t i = 0; i < d->nshell; i++)
    FB_TRY(fb_shell_resolve(d, &d->shells[i], err));
  return FB_OK;
}
