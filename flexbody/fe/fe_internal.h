/* Internal pieces of the FE assembly (fe_dofs.c, fe_assemble.c, fe_static.c). Not installed. */
#ifndef FLEXBODY_FE_INTERNAL_H
#define FLEXBODY_FE_INTERNAL_H

#include "flexbody/fe.h"

/* Most DOFs of one element matrix (a CQUAD4's 4 grids x 6). */
#define FB_FE_MAXND 24

/* Shell element i of the deck (fe_shell.c): its section with the E factor fE and the
 * thickness factor ft, ke and me (nd x nd) and the full grid DOFs fd (nd = 6 grids). Errors
 * name the element and its card. */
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
