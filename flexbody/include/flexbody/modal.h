/* The modal model of a flexible body: natural frequencies, modal damping, mass-normalised
 * 6-DOF mode shapes at chosen nodes, mass properties and quality figures; its text file
 * format (.fbm) and the import of NASTRAN SOL 103 punch output. */
#ifndef FLEXBODY_MODAL_H
#define FLEXBODY_MODAL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "flexbody/fb_base.h"
#include "flexbody/fe.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FB_MODAL_DESC_MAX 32 /* a mode description's characters, its end included */

typedef struct fbModal {
  size_t nrigid;         /* rigid-body modes, stored first (0 or 6) */
  size_t nmode;          /* elastic modes, after the rigid ones */
  size_t nresidual;      /* of those, residual modes (the last nresidual, see
                            fb_modal_residual_modes) [-] */
  double *freq_hz;       /* natural frequencies [Hz] (nrigid + nmode) */
  double *zeta;          /* modal damping ratios [-] (nrigid + nmode) */
  size_t nnode;          /* nodes with shapes */
  int *node_id;          /* node (grid) ids (nnode) */
  double *xyz;           /* node positions [m] (nnode x 3) */
  double *phi;           /* shapes, mass-normalised [1/sqrt(kg), rad/sqrt(kg m^2)]:
                            phi[((mode * nnode) + node) * 6 + dof], dof 0..5 = T1 T2 T3 R1 R2 R3 */
  fbMassProps mass;      /* mass properties of the body */
  double ortho_mass;     /* max |Phi^T M Phi - I| over the modes [-] */
  double ortho_stiff;    /* max |Phi^T K Phi - Omega^2| / max(Omega^2) [-] */
  double rigid_coupling; /* max |D^T M phi| over elastic modes (D rigid motions) [sqrt(kg), sqrt(kg)
                            m] */
  uint64_t checksum;     /* FNV-1a 64 of the source deck (0 unknown) */
  char method[16];       /* "free", "cb" or "punch" */
  char (*desc)[FB_MODAL_DESC_MAX]; /* each mode's description from its shape at every node,
                                      kept when the nodes are cut ("": computed from the
                                      shapes held) (nrigid + nmode) */
} fbModal;

/* Allocate an empty (zeroed) modal model of nrigid rigid-body and nmode elastic modes (arrays
 * for nrigid + nmode) at nnode nodes; NULL and FB_ERR_NOMEM in err when out of memory. */
fbModal *fb_modal_alloc(size_t nrigid, size_t nmode, size_t nnode, fbError *err);
void fb_modal_free(fbModal *m);
/* Shape value of a mode at a node index and DOF (0..5). */
static inline double fb_modal_phi(const fbModal *m, size_t mode, size_t node, int dof) {
  return m->phi[(mode * m->nnode + node) * 6 + (size_t)dof];
}
/* Node index of an id, -1 if absent. */
long fb_modal_node_index(const fbModal *m, int id);
/* Copy mass properties, quality figures, checksum and method from src to dst. */
void fb_modal_copy_props(fbModal *dst, const fbModal *src);
/* A copy holding only the nodes ids[n] (all must exist), the descriptions m holds kept
 * (fb_modal_describe_keep on m first, so the copy names its modes as m's nodes do). */
fbStatus fb_modal_subset(const fbModal *m, const int *ids, size_t n, fbModal **out, fbError *err);

/* The default modal damping: 1 % below 100 Hz, 10 % below 1 kHz, 100 % above. */
double fb_modal_default_zeta(double freq_hz);
/* The frequencies where that law jumps, ascending [Hz]; returns their number. */
size_t fb_modal_default_zeta_breaks(const double **f_hz);

/* The .fbm text format (see the README's "Modal file" section). Written atomically. */
fbStatus fb_modal_file_write(const char *path, const fbModal *m, fbError *err);
fbStatus fb_modal_file_load(const char *path, fbModal **m, fbError *err);

/* NASTRAN punch (SOL 103 DISPLACEMENT(PUNCH) eigenvectors with $EIGENVALUE lines). The
 * import keeps the shapes as punched (NASTRAN's default EIGRL normalisation is MASS), counts
 * the modes below rigid_tol_hz as rigid-body modes (they must come first) and applies the
 * default damping; coordinates are unknown until fb_modal_attach_model. */
fbStatus fb_punch_write(const char *path, const fbModal *m, fbError *err);
/* The same with each grid's shape in its CD frame of fe (NASTRAN's global output frame, as
 * fb_modal_attach_model reads it back); fe NULL: as stored (basic). */
fbStatus fb_punch_write_model(const char *path, const fbModal *m, const fbFeModel *fe,
                              fbError *err);
fbStatus fb_punch_load(const char *path, double rigid_tol_hz, fbModal **m, fbError *err);
/* Give an imported modal model the coordinates and mass properties of the FE model it came
 * from, its shapes turned from the grids' CD frames (as punched) into basic, and, with normalise,
 * scale each shape to unit generalized mass phi^T M phi (needs the shapes at every grid with
 * independent DOFs, as DISPLACEMENT(PUNCH) = ALL gives). */
fbStatus fb_modal_attach_model(fbModal *m, const fbFeModel *fe, int normalise, fbError *err);

#ifdef __cplusplus
}
#endif
#endif
