/* The road as a VTK file for ParaView (legacy ASCII POLYDATA): per track, its line and the
 * lines beside it (a tire's slices) sampled at the union of their break points; where a track
 * has lines beside it, the quads between neighbouring lines (the surface, obstacles
 * included, as the tires' lines see it), else the track's polyline alone. Scalars: height. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "road_internal.h"

static int fr_cmp_dbl(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The lines of one track ordered by y (right to left): the count, into t. */
static size_t fr_vtk_lines(const frRoad *r, int track, const frRoadTrack **t) {
  size_t n = 0;
  t[n++] = &r->track[track];
  for (size_t j = 0; j < r->nline; j++)
    t[n++] = &r->line[2 * j + (size_t)track];
  for (size_t i = 1; i < n; i++) /* insertion sort by y */
    for (size_t k = i; k > 0 && t[k]->y < t[k - 1]->y; k--) {
      const frRoadTrack *s = t[k];
      t[k] = t[k - 1], t[k - 1] = s;
    }
  return n;
}

/* The union of the lines' x, sorted, closer than 1e-9 m merged: the count, *x allocated. */
static size_t fr_vtk_grid(const frRoadTrack *const *t, size_t n, double **x) {
  size_t m = 0, cap = 0;
  for (size_t i = 0; i < n; i++)
    cap += t[i]->n;
  *x = malloc((cap ? cap : 1) * sizeof **x);
  if (!*x) return 0;
  for (size_t i = 0; i < n; i++) {
    memcpy(*x + m, t[i]->x, t[i]->n * sizeof **x);
    m += t[i]->n;
  }
  qsort(*x, m, sizeof **x, fr_cmp_dbl);
  size_t k = 0;
  for (size_t i = 0; i < m; i++)
    if (k == 0 || (*x)[i] - (*x)[k - 1] >= 1e-9) (*x)[k++] = (*x)[i];
  return k;
}

typedef struct frVtkSide {
  const frRoadTrack *t[1 + FR_ROAD_VTK_LINES];
  size_t nl, nx; /* lines, samples along each */
  double *x;
} frVtkSide;

static void fr_vtk_cells(FILE *fp, const frVtkSide *s, size_t base) {
  if (s->nl < 2) {
    fprintf(fp, "%zu", s->nx);
    for (size_t i = 0; i < s->nx; i++)
      fprintf(fp, " %zu", base + i);
    fputc('\n', fp);
    return;
  }
  for (size_t l = 0; l + 1 < s->nl; l++)
    for (size_t i = 0; i + 1 < s->nx; i++) {
      size_t a = base + l * s->nx + i, b = a + s->nx;
      fprintf(fp, "4 %zu %zu %zu %zu\n", a, a + 1, b + 1, b);
    }
}

frStatus fr_road_vtk_write(const frRoad *road, const char *path, frError *err) {
  frVtkSide side[2];
  size_t np = 0, nquad = 0, nline = 0, nlidx = 0;
  memset(side, 0, sizeof side);
  if (road->nline > FR_ROAD_VTK_LINES)
    return fr_error_set(err, FR_ERR_INPUT, "%s: road: at most %d lines per track, found %zu", path,
                        FR_ROAD_VTK_LINES, road->nline);
  frStatus st = FR_OK;
  for (int k = 0; k < 2 && st == FR_OK; k++) {
    frVtkSide *s = &side[k];
    s->nl = fr_vtk_lines(road, k, s->t);
    s->nx = fr_vtk_grid(s->t, s->nl, &s->x);
    if (!s->x) st = fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", path);
    np += s->nl * s->nx;
    if (s->nl > 1)
      nquad += (s->nl - 1) * (s->nx - 1);
    else
      nline++, nlidx += s->nx + 1;
  }
  FILE *fp = st == FR_OK ? fopen(path, "w") : NULL;
  if (st == FR_OK && !fp) st = fr_error_set(err, FR_ERR_IO, "%s: cannot write", path);
  if (fp) {
    fprintf(fp,
            "# vtk DataFile Version 3.0\nflexride road: the tracks and the tires' lines\n"
            "ASCII\nDATASET POLYDATA\nPOINTS %zu double\n",
            np);
    for (int k = 0; k < 2; k++)
      for (size_t l = 0; l < side[k].nl; l++)
        for (size_t i = 0; i < side[k].nx; i++)
          fprintf(fp, "%.9g %.9g %.9g\n", side[k].x[i], side[k].t[l]->y,
                  fr_track_height(side[k].t[l], side[k].x[i]));
    if (nline) fprintf(fp, "LINES %zu %zu\n", nline, nlidx);
    for (int k = 0; k < 2; k++)
      if (side[k].nl < 2) fr_vtk_cells(fp, &side[k], k ? side[0].nl * side[0].nx : 0);
    if (nquad) fprintf(fp, "POLYGONS %zu %zu\n", nquad, 5 * nquad);
    for (int k = 0; k < 2; k++)
      if (side[k].nl > 1) fr_vtk_cells(fp, &side[k], k ? side[0].nl * side[0].nx : 0);
    fprintf(fp, "POINT_DATA %zu\nSCALARS height double 1\nLOOKUP_TABLE default\n", np);
    for (int k = 0; k < 2; k++)
      for (size_t l = 0; l < side[k].nl; l++)
        for (size_t i = 0; i < side[k].nx; i++)
          fprintf(fp, "%.9g\n", fr_track_height(side[k].t[l], side[k].x[i]));
    if (fclose(fp) != 0) st = fr_error_set(err, FR_ERR_IO, "%s: write failed", path);
  }
  free(side[0].x), free(side[1].x);
  return st;
}
