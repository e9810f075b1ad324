/* Internal pieces of the FE assembly (fe_dofs.c, fe_assemble.c, fe_static.c). Not installed. */
#ifndef FLEXBODY_FE_INTERNAL_H
#define FLEXBODY_FE_INTERNAL_H

#include "flexbody/fe.h"

/* Most DOFs of one element matrix entering fb_scatter (a 4-grid shell: 24). */
#define FB_FE_MAXND 24

/* Sparse assembly in three passes over the same element loops (fe_sparse.c): count the
 * contributions of each row (an upper bound: beams and shells count their whole DOF block, their
 * matrices not computed), list their columns (the nonzero entries), then (the pattern sorted and
 * merged) add the values in element order, as a dense matrix would sum them. */
enum { FB_SP_COUNT, FB_SP_LIST, FB_SP_ADD };
typedef struct fbSpAsm {
  int pass;      /* FB_SP_COUNT, FB_SP_LIST or FB_SP_ADD */
  size_t n;      /* rows */
  size_t *start; /* first raw column of each row (n + 1) */
  size_t *fill;  /* contributions counted / listed so far per row (n) */
  int *raw;      /* the listed columns, row by row, repeats included */
  fbFeSparse *S; /* the matrices built */
} fbSpAsm;

fbStatus fb_sp_begin(fbSpAsm *a, fbFeSparse *S, size_t n, fbError *err);
/* One contribution v to entry (i, j) of K or M (is_mass). */
void fb_sp_add(fbSpAsm *a, int i, int j, double v, int is_mass);
/* End of a pass: the raw lists allocated (after COUNT), the pattern built (after LIST). */
fbStatus fb_sp_next(fbSpAsm *a, fbError *err);
void fb_sp_end(fbSpAsm *a);
void fb_fe_sparse_free(fbFeSparse *S);
/* Keep the rows and columns i with map[i] >= 0, renumbered to map[i] (ascending in i). */
void fb_fe_sparse_compact(fbFeSparse *S, size_t n, const int *map);
/* Dense row-major copies of K and M (n x n). */
fbStatus fb_fe_sparse_dense(const fbFeSparse *S, size_t n, double **K, double **M, fbError *err);

/* Shell element i of the deck (fe_shell.c): its section with the E factor fE and the
 * thickness factor ft, ke and me (nd x nd) and the full grid DOFs fd (nd = 6 grids). Errors
 * name the element and its card. ke NULL: fd and nd only, no matrix computed. */
fbStatus fb_fe_shell_element(const fbBdfDeck *d, size_t i, double fE, double ft, int consistent,
                             double *ke, double *me, size_t *fd, int *nd, fbError *err);

/* Build the grid DOF -> independent DOF terms, dof_grid, dof_comp and n. */
fbStatus fb_fe_dofs(const fbBdfDeck *d, const fbFeOptions *o, fbFeModel *m, fbError *err);

/* Rigid-body row of a grid DOF at x (component c 0..5): u = t + theta x x (D, 6 entries). */
/* RBE3 (fe_rbe3.c): mark the reference DOFs with st value dep, then, once every other grid
 * DOF has its terms, the reference DOFs' terms. */
fbStatus fb_fe_rbe3_mark(const fbBdfDeck *d, unsigned char *st, unsigned char dep, fbError *err);
fbStatus fb_fe_rbe3_terms(const fbBdfDeck *d, fbFeModel *m, fbError *err);
void fb_fe_rigid_row(const double *x, int c, double *D);

/* CBUSH stiffness over the basic DOFs of GA (and GB) at xa, xb (fe_bush.c): ke (nd x nd),
 * returns nd, 12, or 6 for a grounded CBUSH. */
int fb_fe_bush_matrix(const fbBdfBush *b, const double *xa, const double *xb, double *ke);

#endif
