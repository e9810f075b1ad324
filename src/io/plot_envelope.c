/* The data of a plot of a long record: a CSV of the least and greatest value of each run of
 * samples (flexride/output.h fr_plot_envelope_write), written by the library for the host's
 * plot renderer. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "flexride/output.h"

/* One value as CSV text (the plot data need no more than 9 digits). */
static void fr_env_cell(FILE *fp, int first, double v) { fprintf(fp, first ? "%.9g" : ",%.9g", v); }

frStatus fr_plot_envelope_write(const char *path, const double *x, size_t xstride,
                                const double *const *y, size_t ystride, size_t ny, size_t n,
                                size_t nbin, frError *err) {
  FILE *fp = fopen(path, "w");
  if (!fp) return fr_error_set(err, FR_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
  fputs("x", fp);
  for (size_t j = 0; j < ny; j++)
    fprintf(fp, ",y%zu", j + 1);
  fputc('\n', fp);
  int all = n <= 2 * nbin;
  size_t nb = all ? n : nbin;
  for (size_t b = 0; b < nb; b++) {
    size_t i0 = all ? b : b * n / nbin, i1 = all ? b + 1 : (b + 1) * n / nbin;
    for (int half = 0; half < (all ? 1 : 2); half++) {
      fr_env_cell(fp, 1, x[(half ? i1 - 1 : i0) * xstride]);
      for (size_t j = 0; j < ny; j++) {
        size_t lo = i0, hi = i0;
        for (size_t i = i0; i < i1; i++) {
          if (y[j][i * ystride] < y[j][lo * ystride]) lo = i;
          if (y[j][i * ystride] > y[j][hi * ystride]) hi = i;
        }
        size_t pick = (lo < hi) == !half ? lo : hi; /* the earlier extreme first */
        fr_env_cell(fp, 0, y[j][pick * ystride]);
      }
      fputc('\n', fp);
    }
  }
  int bad = ferror(fp), e = errno;
  if (fclose(fp) != 0 && !bad) bad = 1, e = errno;
  if (bad) return fr_error_set(err, FR_ERR_IO, "%s: write failed: %s", path, strerror(e));
  return FR_OK;
}
