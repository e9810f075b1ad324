/* NASTRAN coordinate systems: the CORD1R/C/S and CORD2R/C/S cards, their resolution to the
 * basic frame in any card order (chains of RID references, CORD1 grids whose CP is local), and
 * the grid geometry and displacement frames (GRID CP, CD), CBAR/CBEAM vectors and offsets and
 * CONM2 CID turned to the basic frame. QRG definitions: A (G1) the origin, B (G2) on the z
 * axis, C (G3) in the xz plane; cylindrical (R, theta deg, Z), spherical (R, theta, phi deg). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bdf_internal.h"

#define FB_DEG (3.14159265358979323846 / 180.0)
/* Sine of the angle below which C is taken to lie on the line AB. */
#define FB_COORD_COLLINEAR 1e-10

#define FB_TRY(x)                                                                                  \
  do {                                                                                             \
    fbStatus st_ = (x);                                                                            \
    if (st_ != FB_OK) return st_;                                                                  \
  } while (0)

static fbBdfCoord *fb_coord_push(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  fbBdfDeck *d = p->deck;
  if (!fb_bdf_grow((void **)&d->coords, &p->cap_coord, d->ncoord, sizeof *d->coords, err))
    return NULL;
  fbBdfCoord *s = &d->coords[d->ncoord];
  memset(s, 0, sizeof *s);
  s->type = c->name[5];
  s->form = c->name[4] - '0';
  s->col = c->col[0];
  s->loc.file = c->file;
  s->loc.line = c->line0;
  return s;
}

static void fb_field_at(const fbBdfCard *c, size_t i, int at[2]) {
  at[0] = i < c->nf ? c->line[i] : c->line0;
  at[1] = i < c->nf ? c->col[i] : c->col[0];
}

static fbStatus fb_cord_cid(const fbBdfCard *c, size_t i, int *cid, fbError *err) {
  FB_TRY(fb_bdf_int(c, i, "CID", 0, 0, cid, err));
  if (*cid <= 0) return fb_bdf_field_error(c, i, "CID", "a system id > 0", err);
  return FB_OK;
}

/* CORD1x CIDA G1A G2A G3A CIDB G1B G2B G3B: one or two systems on three grids each. */
static fbStatus fb_card_cord1(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  for (size_t k = 0; k < 2; k++) {
    size_t b = 1 + 4 * k;
    if (k == 1 && fb_bdf_blank(c, b) && fb_bdf_blank(c, b + 1) && fb_bdf_blank(c, b + 2) &&
        fb_bdf_blank(c, b + 3))
      break;
    fbBdfCoord *s = fb_coord_push(p, c, err);
    if (!s) return err->status;
    FB_TRY(fb_cord_cid(c, b, &s->id, err));
    static const char *const gn[3] = {"G1", "G2", "G3"};
    for (size_t j = 0; j < 3; j++) {
      FB_TRY(fb_bdf_int(c, b + 1 + j, gn[j], 0, 0, &s->g[j], err));
      if (s->g[j] <= 0) return fb_bdf_field_error(c, b + 1 + j, gn[j], "a grid id > 0", err);
      for (size_t q = 0; q < j; q++)
        if (s->g[q] == s->g[j])
          return fb_bdf_field_error(c, b + 1 + j, gn[j], "a grid other than G1 and G2", err);
      fb_field_at(c, b + 1 + j, s->at[j]);
    }
    p->deck->ncoord++;
  }
  for (size_t i = 9; i < c->nf; i++)
    if (!fb_bdf_blank(c, i)) return fb_bdf_field_error(c, i, "unused", "blank", err);
  return FB_OK;
}

/* CORD2x CID RID A1 A2 A3 B1 B2 B3 / C1 C2 C3 (blank coordinates 0.0). */
static fbStatus fb_card_cord2(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  fbBdfCoord *s = fb_coord_push(p, c, err);
  if (!s) return err->status;
  FB_TRY(fb_cord_cid(c, 1, &s->id, err));
  FB_TRY(fb_bdf_int(c, 2, "RID", 1, 0, &s->rid, err));
  if (s->rid < 0) return fb_bdf_field_error(c, 2, "RID", "a system id >= 0 or blank", err);
  if (s->rid == s->id)
    return fb_bdf_field_error(c, 2, "RID", "a system other than the card's own CID", err);
  fb_field_at(c, 2, s->at[0]);
  static const char *const pn[9] = {"A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"};
  for (size_t j = 0; j < 9; j++)
    FB_TRY(fb_bdf_real(c, 3 + j, pn[j], 1, 0.0, &s->abc[j / 3][j % 3], err));
  for (size_t i = 12; i < c->nf; i++)
    if (!fb_bdf_blank(c, i)) return fb_bdf_field_error(c, i, "unused", "blank", err);
  p->deck->ncoord++;
  return FB_OK;
}

fbStatus fb_bdf_card_cord(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  return c->name[4] == '1' ? fb_card_cord1(p, c, err) : fb_card_cord2(p, c, err);
}

/* ---- geometry ---- */

static void fb_local_rect(char type, const double x[3], double r[3]) {
  if (type == 'C') {
    r[0] = x[0] * cos(x[1] * FB_DEG), r[1] = x[0] * sin(x[1] * FB_DEG), r[2] = x[2];
  } else if (type == 'S') {
    double st = sin(x[1] * FB_DEG), ct = cos(x[1] * FB_DEG);
    r[0] = x[0] * st * cos(x[2] * FB_DEG), r[1] = x[0] * st * sin(x[2] * FB_DEG), r[2] = x[0] * ct;
  } else {
    memcpy(r, x, 3 * sizeof *r);
  }
}

void fb_bdf_coord_to_basic(const fbBdfCoord *c, const double x[3], double out[3]) {
  double r[3];
  fb_local_rect(c->type, x, r);
  for (int k = 0; k < 3; k++)
    out[k] = c->origin[k] + r[0] * c->axes[0][k] + r[1] * c->axes[1][k] + r[2] * c->axes[2][k];
}

void fb_bdf_coord_axes_at(const fbBdfCoord *c, const double xb[3], double axes[3][3]) {
  double r[3], loc[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}; /* rows in the local rectangle */
  for (int k = 0; k < 3; k++)
    r[k] = (xb[0] - c->origin[0]) * c->axes[k][0] + (xb[1] - c->origin[1]) * c->axes[k][1] +
           (xb[2] - c->origin[2]) * c->axes[k][2];
  if (c->type == 'C') {
    double th = atan2(r[1], r[0]), ct = cos(th), st = sin(th);
    double e[3][3] = {{ct, st, 0}, {-st, ct, 0}, {0, 0, 1}};
    memcpy(loc, e, sizeof loc);
  } else if (c->type == 'S') {
    double ph = atan2(r[1], r[0]), th = atan2(hypot(r[0], r[1]), r[2]);
    double ct = cos(th), st = sin(th), cp = cos(ph), sp = sin(ph);
    double e[3][3] = {{st * cp, st * sp, ct}, {ct * cp, ct * sp, -st}, {-sp, cp, 0}};
    memcpy(loc, e, sizeof loc);
  }
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      axes[i][k] =
          loc[i][0] * c->axes[0][k] + loc[i][1] * c->axes[1][k] + loc[i][2] * c->axes[2][k];
}

static int fb_coord_cmp(const void *a, const void *b) {
  int x = ((const fbBdfCoord *)a)->id, y = ((const fbBdfCoord *)b)->id;
  return (x > y) - (x < y);
}

long fb_bdf_coord_index(const fbBdfDeck *d, int id) {
  size_t lo = 0, hi = d->ncoord;
  while (lo < hi) {
    size_t mid = (lo + hi) / 2;
    if (d->coords[mid].id < id)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < d->ncoord && d->coords[lo].id == id ? (long)lo : -1;
}

static const char *fb_cname(const fbBdfCoord *s) {
  static const char *const n[2][3] = {{"CORD1R", "CORD1C", "CORD1S"},
                                      {"CORD2R", "CORD2C", "CORD2S"}};
  return n[s->form == 2][s->type == 'C' ? 1 : s->type == 'S' ? 2 : 0];
}

/* Origin and axes from three basic points: z along AB, y along z x AC, x = y x z. */
static fbStatus fb_coord_axes(fbBdfCoord *s, double P[3][3], fbError *err) {
  double z[3], ac[3], y[3];
  for (int k = 0; k < 3; k++)
    z[k] = P[1][k] - P[0][k], ac[k] = P[2][k] - P[0][k];
  double lz = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
  double lac = sqrt(ac[0] * ac[0] + ac[1] * ac[1] + ac[2] * ac[2]);
  y[0] = z[1] * ac[2] - z[2] * ac[1], y[1] = z[2] * ac[0] - z[0] * ac[2];
  y[2] = z[0] * ac[1] - z[1] * ac[0];
  double ly = sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
  double lbc =
      sqrt(pow(P[2][0] - P[1][0], 2) + pow(P[2][1] - P[1][1], 2) + pow(P[2][2] - P[1][2], 2));
  const char *pts = s->form == 2 ? "A, B, C" : "G1, G2, G3";
  if (!isfinite(lz) || !isfinite(lac) || !isfinite(P[0][0] + P[0][1] + P[0][2]))
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:%d: %s %d: expected points finite in basic, found (%g, %g, %g), "
                        "(%g, %g, %g), (%g, %g, %g)",
                        s->loc.file, s->loc.line, s->col, fb_cname(s), s->id, P[0][0], P[0][1],
                        P[0][2], P[1][0], P[1][1], P[1][2], P[2][0], P[2][1], P[2][2]);
  if (!(lz > 0) || !(lac > 0) || !(ly > FB_COORD_COLLINEAR * lz * lac) || !isfinite(ly))
    return fb_error_set(
        err, FB_ERR_INPUT,
        "%s:%d:%d: %s %d: expected %s not on one line (%s), found %s at "
        "(%g, %g, %g), (%g, %g, %g), (%g, %g, %g) in basic",
        s->loc.file, s->loc.line, s->col, fb_cname(s), s->id, pts,
        s->form == 2 ? "origin, z axis, xz plane" : "distinct grids",
        !(lz > 0) || !(lac > 0) || !(lbc > 0) ? "coincident points" : "collinear points", P[0][0],
        P[0][1], P[0][2], P[1][0], P[1][1], P[1][2], P[2][0], P[2][1], P[2][2]);
  for (int k = 0; k < 3; k++)
    s->axes[2][k] = z[k] / lz, s->axes[1][k] = y[k] / ly, s->origin[k] = P[0][k];
  const double *a = s->axes[1], *b = s->axes[2];
  s->axes[0][0] = a[1] * b[2] - a[2] * b[1], s->axes[0][1] = a[2] * b[0] - a[0] * b[2];
  s->axes[0][2] = a[0] * b[1] - a[1] * b[0];
  s->resolved = 1;
  return FB_OK;
}

/* ---- resolution ---- */

/* References exist: CORD2 RID, CORD1 grids, GRID CP and CD; ids unique. */
static fbStatus fb_coord_refs(const fbBdfDeck *d, fbError *err) {
  for (size_t i = 1; i < d->ncoord; i++)
    if (d->coords[i].id == d->coords[i - 1].id)
      return fb_error_set(err, FB_ERR_INPUT,
                          "%s:%d:%d: %s %d: expected a new CID, found one "
                          "defined before (%s:%d)",
                          d->coords[i].loc.file, d->coords[i].loc.line, d->coords[i].col,
                          fb_cname(&d->coords[i]), d->coords[i].id, d->coords[i - 1].loc.file,
                          d->coords[i - 1].loc.line);
  for (size_t i = 0; i < d->ncoord; i++) {
    const fbBdfCoord *s = &d->coords[i];
    if (s->form == 2 && s->rid && fb_bdf_coord_index(d, s->rid) < 0)
      return fb_error_set(err, FB_ERR_INPUT,
                          "%s:%d:%d: %s %d field 3 (RID): expected a defined coordinate system, "
                          "found %d",
                          s->loc.file, s->at[0][0], s->at[0][1], fb_cname(s), s->id, s->rid);
    for (int j = 0; s->form == 1 && j < 3; j++)
      if (fb_bdf_grid_index(d, s->g[j]) < 0)
        return fb_error_set(
            err, FB_ERR_INPUT, "%s:%d:%d: %s %d field G%d: expected a defined grid, found %d",
            s->loc.file, s->at[j][0], s->at[j][1], fb_cname(s), s->id, j + 1, s->g[j]);
  }
  for (size_t i = 0; i < d->nconm2; i++) {
    const fbBdfConm2 *m = &d->conm2s[i];
    if (m->cid > 0 && fb_bdf_coord_index(d, m->cid) < 0)
      return fb_error_set(err, FB_ERR_INPUT,
                          "%s:%d: CONM2 %d field 4 (CID): expected a defined coordinate system, "
                          "found %d",
                          m->loc.file, m->loc.line, m->id, m->cid);
  }
  for (size_t g = 0; g < d->ngrid; g++) {
    const fbBdfGrid *q = &d->grids[g];
    for (int w = 0; w < 2; w++) {
      int cid = w ? q->cd : q->cp;
      const int *at = w ? q->at_cd : q->at_cp;
      if (cid > 0 && fb_bdf_coord_index(d, cid) < 0)
        return fb_error_set(err, FB_ERR_INPUT,
                            "%s:%d:%d: GRID %d field %d (%s): expected a defined coordinate "
                            "system, found %d",
                            q->loc.file, at[0], at[1], q->id, w ? 7 : 3, w ? "CD" : "CP", cid);
    }
  }
  return FB_OK;
}

/* Grid g's position to basic, its CP system resolved; done[g] marks it. */
static fbStatus fb_grid_resolve(fbBdfDeck *d, size_t g, unsigned char *done, fbError *err) {
  fbBdfGrid *q = &d->grids[g];
  if (done[g]) return FB_OK;
  double x[3];
  fb_bdf_coord_to_basic(&d->coords[fb_bdf_coord_index(d, q->cp)], q->x, x);
  if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2]))
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:%d: GRID %d field 3 (CP): expected a position that is finite in "
                        "basic, found (%g, %g, %g) in system %d",
                        q->loc.file, q->at_cp[0], q->at_cp[1], q->id, q->x[0], q->x[1], q->x[2],
                        q->cp);
  memcpy(q->x, x, sizeof x);
  done[g] = 1;
  return FB_OK;
}

/* The first system that s needs and that is not resolved (-1 none): RID, or the CP systems of
 * the CORD1 grids; *via gets the grid (0 for RID). */
static long fb_coord_need(const fbBdfDeck *d, const fbBdfCoord *s, const unsigned char *done,
                          int *via) {
  *via = 0;
  if (s->form == 2) {
    long r = s->rid ? fb_bdf_coord_index(d, s->rid) : -1;
    return r >= 0 && !d->coords[r].resolved ? r : -1;
  }
  for (int j = 0; j < 3; j++) {
    long g = fb_bdf_grid_index(d, s->g[j]);
    if (done[g]) continue;
    long r = fb_bdf_coord_index(d, d->grids[g].cp);
    if (!d->coords[r].resolved) {
      *via = s->g[j];
      return r;
    }
  }
  return -1;
}

/* System s, whose references are resolved. */
static fbStatus fb_coord_resolve(fbBdfDeck *d, fbBdfCoord *s, unsigned char *done, fbError *err) {
  double P[3][3];
  if (s->form == 2) {
    const fbBdfCoord *r = s->rid ? &d->coords[fb_bdf_coord_index(d, s->rid)] : NULL;
    for (int j = 0; j < 3; j++)
      if (r)
        fb_bdf_coord_to_basic(r, s->abc[j], P[j]);
      else
        memcpy(P[j], s->abc[j], sizeof P[j]);
  } else {
    for (int j = 0; j < 3; j++) {
      size_t g = (size_t)fb_bdf_grid_index(d, s->g[j]);
      FB_TRY(fb_grid_resolve(d, g, done, err));
      memcpy(P[j], d->grids[g].x, sizeof P[j]);
    }
  }
  return fb_coord_axes(s, P, err);
}

/* A cycle: stack[from..top] wait on each other, the top on stack[from]. */
static fbStatus fb_coord_cycle(const fbBdfDeck *d, const long *stack, size_t from, size_t top,
                               const unsigned char *done, fbError *err) {
  const fbBdfCoord *s0 = &d->coords[stack[from]];
  char path[256];
  size_t n = (size_t)snprintf(path, sizeof path, "%d", s0->id);
  for (size_t k = from; k <= top; k++) {
    int via;
    long next = fb_coord_need(d, &d->coords[stack[k]], done, &via);
    char step[48];
    if (via)
      snprintf(step, sizeof step, " -> GRID %d -> %d", via, d->coords[next].id);
    else
      snprintf(step, sizeof step, " -> %d", d->coords[next].id);
    size_t len = strlen(step);
    if (n + len >= sizeof path) break;
    memcpy(path + n, step, len + 1);
    n += len;
  }
  /* the field that starts the cycle: RID, or the grid Gj that waits on a system in it */
  int via0, j = 0;
  fb_coord_need(d, s0, done, &via0);
  while (s0->form == 1 && j < 2 && s0->g[j] != via0)
    j++;
  char what[8];
  snprintf(what, sizeof what, s0->form == 2 ? "RID" : "G%d", j + 1);
  return fb_error_set(err, FB_ERR_INPUT,
                      "%s:%d:%d: %s %d %s: expected references that end in the basic system, "
                      "found a cycle %s",
                      s0->loc.file, s0->at[j][0], s0->at[j][1], fb_cname(s0), s0->id, what, path);
}

/* Every system, depth first along its references (an explicit stack: chains may be long). */
static fbStatus fb_coord_resolve_all(fbBdfDeck *d, unsigned char *done, fbError *err) {
  long *stack = malloc((d->ncoord + 1) * sizeof *stack);
  unsigned char *on = calloc(d->ncoord + 1, 1);
  fbStatus st = stack && on ? FB_OK : fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  for (size_t i = 0; i < d->ncoord && st == FB_OK; i++) {
    if (d->coords[i].resolved) continue;
    size_t top = 0;
    stack[0] = (long)i, on[i] = 1;
    while (st == FB_OK) {
      int via;
      long need = fb_coord_need(d, &d->coords[stack[top]], done, &via);
      if (need < 0) {
        st = fb_coord_resolve(d, &d->coords[stack[top]], done, err);
        on[stack[top]] = 0;
        if (top-- == 0) break;
      } else if (on[need]) {
        size_t from = 0;
        while (stack[from] != need)
          from++;
        st = fb_coord_cycle(d, stack, from, top, done, err);
      } else {
        stack[++top] = need, on[need] = 1;
      }
    }
  }
  free(stack), free(on);
  return st;
}

/* A vector given in grid g's CD frame, in basic. */
static void fb_cd_to_basic(const fbBdfGrid *g, double v[3]) {
  double w[3];
  for (int k = 0; k < 3; k++)
    w[k] = v[0] * g->cd_axes[0][k] + v[1] * g->cd_axes[1][k] + v[2] * g->cd_axes[2][k];
  memcpy(v, w, sizeof w);
}

/* CD frames at the grids; CBAR/CBEAM v and offsets (in the CD frames of GA, GB); CONM2 X, I in
 * CID (at the grid: the system's directions there). Grids are resolved and sorted. */
static void fb_coord_frames(fbBdfDeck *d) {
  for (size_t g = 0; g < d->ngrid; g++) {
    fbBdfGrid *q = &d->grids[g];
    if (q->cd > 0) fb_bdf_coord_axes_at(&d->coords[fb_bdf_coord_index(d, q->cd)], q->x, q->cd_axes);
  }
  for (size_t i = 0; i < d->nbeam; i++) {
    fbBdfBeam *b = &d->beams[i];
    const fbBdfGrid *ga = &d->grids[fb_bdf_grid_index(d, b->ga)];
    const fbBdfGrid *gb = &d->grids[fb_bdf_grid_index(d, b->gb)];
    if (!b->g0 && !b->v_basic) fb_cd_to_basic(ga, b->v);
    fb_cd_to_basic(ga, b->wa);
    fb_cd_to_basic(gb, b->wb);
  }
  for (size_t i = 0; i < d->nconm2; i++) {
    fbBdfConm2 *m = &d->conm2s[i];
    if (m->cid <= 0) continue;
    double T[3][3], *in = m->inertia;
    fb_bdf_coord_axes_at(&d->coords[fb_bdf_coord_index(d, m->cid)],
                         d->grids[fb_bdf_grid_index(d, m->grid)].x, T);
    double w[3],
        I[3][3] = {{in[0], -in[1], -in[3]}, {-in[1], in[2], -in[4]}, {-in[3], -in[4], in[5]}},
        J[3][3];
    for (int k = 0; k < 3; k++)
      w[k] = m->off[0] * T[0][k] + m->off[1] * T[1][k] + m->off[2] * T[2][k];
    memcpy(m->off, w, sizeof w);
    for (int p = 0; p < 3; p++) /* J = T^T I T: T's rows the local axes in basic */
      for (int q = 0; q < 3; q++) {
        J[p][q] = 0;
        for (int a = 0; a < 3; a++)
          for (int b = 0; b < 3; b++)
            J[p][q] += T[a][p] * I[a][b] * T[b][q];
      }
    in[0] = J[0][0], in[1] = -J[1][0], in[2] = J[1][1];
    in[3] = -J[2][0], in[4] = -J[2][1], in[5] = J[2][2];
  }
}

fbStatus fb_bdf_coord_finish(fbBdfDeck *d, fbError *err) {
  if (d->ncoord) qsort(d->coords, d->ncoord, sizeof *d->coords, fb_coord_cmp);
  FB_TRY(fb_coord_refs(d, err));
  unsigned char *done = calloc(d->ngrid + 1, 1);
  if (!done) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  for (size_t g = 0; g < d->ngrid; g++)
    done[g] = d->grids[g].cp == 0;
  fbStatus st = fb_coord_resolve_all(d, done, err);
  for (size_t g = 0; g < d->ngrid && st == FB_OK; g++)
    st = fb_grid_resolve(d, g, done, err);
  free(done);
  if (st != FB_OK) return st;
  fb_coord_frames(d);
  return FB_OK;
}
