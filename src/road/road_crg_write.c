/* The OpenCRG writer (ASAM OpenCRG 1.2): a grid written with its $CT, $ROAD_CRG and
 * $KD_Definition blocks and its data in one of the four formats, and a built road's two
 * tracks exported as such a grid (flexride road export). */
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "road_crg.h"
#include "road_internal.h"

static const char *const fr_crg_format_names[] = {"LRFI", "LDFI", "KRBI", "KDBI"};

const char *fr_crg_format_name(frCrgFormat f) { return fr_crg_format_names[f]; }

int fr_crg_format_parse(const char *name, frCrgFormat *out) {
  for (int i = 0; i < 4; i++) {
    const char *a = name, *b = fr_crg_format_names[i];
    while (*a && *b && toupper((unsigned char)*a) == *b)
      a++, b++;
    if (!*a && !*b) return *out = (frCrgFormat)i, 0;
  }
  return -1;
}

/* A text field: 10 characters (7 decimals, or 4 significant digits with an exponent at and
 * above 10 m) or 20 (13 significant digits). */
static void fr_crg_put_text(FILE *f, double z, int w) {
  if (w == 20)
    fprintf(f, "%20.12e", z);
  else if (fabs(z) < 9.9999999)
    fprintf(f, "%10.7f", z);
  else
    fprintf(f, "%10.3e", z);
}

static void fr_crg_put_binary(FILE *f, double z, int w) {
  unsigned char b[8];
  uint64_t x;
  if (w == 8) {
    memcpy(&x, &z, sizeof x);
  } else {
    float s = (float)z;
    uint32_t y;
    memcpy(&y, &s, sizeof y);
    x = y;
  }
  for (int i = 0; i < w; i++)
    b[i] = (unsigned char)(x >> (8 * (w - 1 - i)));
  fwrite(b, 1, (size_t)w, f);
}

/* The data rows: text rows wrapped at 80 characters, binary rows padded with NaN to whole
 * 80-byte records. */
static void fr_crg_put_rows(FILE *f, const frCrgGrid *g, frCrgFormat fmt) {
  int binary = fmt == FR_CRG_KRBI || fmt == FR_CRG_KDBI;
  int w = fmt == FR_CRG_LRFI ? 10 : fmt == FR_CRG_LDFI ? 20 : fmt == FR_CRG_KRBI ? 4 : 8;
  size_t per = (size_t)(80 / w),
         pad = binary ? ((g->nv * (size_t)w + 79) / 80 * 80 - g->nv * (size_t)w) / (size_t)w : 0;
  for (size_t i = 0; i < g->nu; i++) {
    const double *z = g->z + i * g->nv;
    for (size_t j = 0; j < g->nv; j++) {
      if (binary) {
        fr_crg_put_binary(f, z[j], w);
        continue;
      }
      fr_crg_put_text(f, z[j], w);
      if ((j + 1) % per == 0 || j + 1 == g->nv) fputc('\n', f);
    }
    for (size_t k = 0; k < pad; k++)
      fr_crg_put_binary(f, NAN, w);
  }
}

frStatus fr_crg_write(const char *path, const frCrgGrid *g, frCrgFormat fmt, const char *comment,
                      frError *err) {
  char tmp[1100];
  if (snprintf(tmp, sizeof tmp, "%s.XXXXXX", path) >= (int)sizeof tmp)
    return fr_error_set(err, FR_ERR_INPUT, "%s: expected a shorter path", path);
  int fd = mkstemp(tmp);
  if (fd >= 0) fchmod(fd, 0644); /* as a file made with fopen would be */
  FILE *f = fd >= 0 ? fdopen(fd, "wb") : NULL;
  if (!f) {
    if (fd >= 0) close(fd), remove(tmp);
    return fr_error_set(err, FR_ERR_IO, "%s: cannot be written", path);
  }
  fprintf(f, "$CT\n%s%s$\n$ROAD_CRG\n", comment ? comment : "",
          comment && *comment && comment[strlen(comment) - 1] != '\n' ? "\n" : "");
  fprintf(f, "REFERENCE_LINE_START_U   = %.17g\nREFERENCE_LINE_END_U     = %.17g\n", g->u0,
          g->u0 + (double)(g->nu - 1) * g->du);
  fprintf(f, "REFERENCE_LINE_INCREMENT = %.17g\nLONG_SECTION_V_RIGHT     = %.17g\n", g->du,
          g->v[0]);
  fprintf(f, "LONG_SECTION_V_LEFT      = %.17g\n$\n$KD_Definition\n#:%s\n", g->v[g->nv - 1],
          fr_crg_format_name(fmt));
  for (size_t j = 0; j < g->nv; j++)
    fprintf(f, "D:long section at v = %.17g,m\n", g->v[j]);
  fprintf(f,
          "$\n$$$$$$$$10$$$$$$$$20$$$$$$$$30$$$$$$$$40$$$$$$$$50$$$$$$$$60$$$$$$$$70$$$$$$$$80\n");
  fr_crg_put_rows(f, g, fmt);
  int bad = ferror(f);
  if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
    remove(tmp);
    return fr_error_set(err, FR_ERR_IO, "%s: cannot be written", path);
  }
  return FR_OK;
}

void fr_road_range(const frRoad *road, double *x0, double *x1) {
  const frRoadTrack *l = &road->track[0], *r = &road->track[1];
  *x0 = fmax(l->x[0], r->x[0]);
  *x1 = fmin(l->x[l->n - 1], r->x[r->n - 1]);
}

frStatus fr_road_export_crg(const frRoad *road, double x0, double x1, double increment,
                            double margin, frCrgFormat fmt, const char *path, double *x_start,
                            frError *err) {
  const frRoadTrack *l = &road->track[0], *r = &road->track[1];
  /* the first cross section on a whole multiple of the increment: a profile sampled on such a
     grid (an ISO 8608 road's) keeps its points */
  if (increment > 0.0 && fabs(x0 / increment) < 1e15) x0 = ceil(x0 / increment - 1e-9) * increment;
  if (x_start) *x_start = x0;
  if (!(increment > 0.0) || !(x1 > x0) || !((x1 - x0) / increment < 1e8))
    return fr_error_set(err, FR_ERR_INPUT,
                        "road export: expected an increment > 0 and below "
                        "(x1 - x0) / 1e8 over x0 < x1, found %g m over [%g, %g] m",
                        increment, x0, x1);
  if (!(margin >= 0.0) || !(r->y + margin < l->y - margin))
    return fr_error_set(err, FR_ERR_INPUT,
                        "road export: expected a margin in [0, %g) m (half the "
                        "distance between the tracks), found %g m",
                        0.5 * (l->y - r->y), margin);
  frCrgGrid g;
  memset(&g, 0, sizeof g);
  g.nu = (size_t)floor((x1 - x0) / increment + 1e-9) + 1, g.nv = 4, g.u0 = 0.0, g.du = increment;
  if (g.nu < 2) g.nu = 2;
  double v[4] = {r->y - margin, r->y + margin, l->y - margin, l->y + margin};
  g.v = v;
  g.z = malloc(g.nu * 4 * sizeof *g.z);
  if (!g.z) return fr_error_set(err, FR_ERR_NOMEM, "road export: out of memory (%zu rows)", g.nu);
  for (size_t i = 0; i < g.nu; i++) {
    double x = x0 + (double)i * increment, zr = fr_track_height(r, x), zl = fr_track_height(l, x);
    g.z[4 * i] = g.z[4 * i + 1] = zr;
    g.z[4 * i + 2] = g.z[4 * i + 3] = zl;
  }
  char comment[512];
  snprintf(comment, sizeof comment,
           "flexride road export: the two wheel tracks at v = %.6g m (left) and %.6g m (right),\n"
           "each held over +-%.6g m around its line; u = 0 at the road's x = %.17g m:\n"
           "read back with {type: crg, file: NAME, x0: %.17g}\n",
           l->y, r->y, margin, x0, x0);
  frStatus st = fr_crg_write(path, &g, fmt, comment, err);
  free(g.z);
  return st;
}
