/* NASTRAN bulk-data subset reader: the cards a beam-frame body model uses, read into a plain
 * deck (grids, elements, properties, materials, constraints, parameters, named groups), with
 * file:line:col errors. Free, small and large fixed field, continuations, INCLUDE. */
#ifndef FLEXBODY_BDF_H
#define FLEXBODY_BDF_H

#include <stddef.h>
#include <stdint.h>

#include "flexbody/fb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Where a card came from, for error messages. */
typedef struct fbBdfLoc {
  const char *file; /* file name as given or resolved (owned by the deck) */
  int line;         /* 1-based line of the card's first line */
} fbBdfLoc;

typedef struct fbBdfGrid {
  int id;      /* grid id */
  double x[3]; /* position in the basic frame [length] (as read: in system cp, until resolved) */
  int ps;      /* permanent single-point constraints in the CD frame, DOF digits, 0 none */
  int cp, cd;  /* coordinate systems of the position and of the displacements (0 basic) */
  double cd_axes[3][3];   /* rows: the displacement frame's axes 1, 2, 3 in basic at the grid
                             (identity for CD 0); DOFs 1-3 and 4-6 are along them */
  int at_cp[2], at_cd[2]; /* line and column of the CP and CD fields (messages) */
  fbBdfLoc loc;
} fbBdfGrid;

/* A coordinate system, CORD1R/C/S (three grids) or CORD2R/C/S (three points in system RID),
 * resolved to the basic frame (QRG: A the origin, B on the z axis, C in the xz plane). */
typedef struct fbBdfCoord {
  int id;            /* CID > 0 */
  char type;         /* 'R' rectangular, 'C' cylindrical (R, theta deg, Z), 'S' spherical
                        (R, theta deg from z, phi deg) */
  int form;          /* 1: CORD1 (grids g), 2: CORD2 (points abc in system rid) */
  int rid;           /* CORD2 reference system, 0 basic */
  int g[3];          /* CORD1 grids G1 G2 G3 */
  double abc[3][3];  /* CORD2 points A, B, C in system rid */
  int at[3][2];      /* line and column of RID (at[0]) or of G1..G3 (messages) */
  double origin[3];  /* origin in basic (resolved) */
  double axes[3][3]; /* rows: unit x, y, z axes in basic (resolved) */
  int resolved;      /* 1 once origin and axes are known */
  int col;           /* column of the card name */
  fbBdfLoc loc;
} fbBdfCoord;

/* A beam section, as PBAR / PBEAM give it or as derived from PBARL / PBEAML dimensions. */
typedef struct fbBdfBeamProp {
  int id, mid;     /* property id, material id */
  int is_beam;     /* 1: PBEAM/PBEAML (CBEAM defaults), 0: PBAR/PBARL */
  double A;        /* area [length^2] */
  double I1, I2;   /* area moments about element z (plane 1) and y (plane 2) [length^4] */
  double I12;      /* product of area [length^4] (beams are turned to principal axes) */
  double J;        /* torsion constant [length^4] */
  double nsm;      /* non-structural mass per length [mass/length] */
  double nsi;      /* non-structural mass moment of inertia per length (PBEAM) [mass length] */
  double K1, K2;   /* shear area factors in planes 1 and 2; 0: no shear flexibility */
  char section[9]; /* PBARL/PBEAML type ("ROD", ...) or "" */
  int ndim;        /* PBARL/PBEAML: number of DIMs (0: PBAR/PBEAM) */
  double dim[8];   /* PBARL/PBEAML dimensions DIM1..DIMn [length] (ndim) */
  fbBdfLoc loc;
} fbBdfBeamProp;

typedef struct fbBdfMat {
  int id;
  double E, G, nu; /* Young's and shear moduli [force/length^2], Poisson's ratio [-] */
  double rho;      /* density [mass/length^3] */
  fbBdfLoc loc;
} fbBdfMat;

typedef struct fbBdfBeam {
  int id, pid;         /* element and property id */
  int ga, gb;          /* end grids */
  int is_beam;         /* 1: CBEAM, 0: CBAR */
  int g0;              /* orientation grid (0: use v) */
  double v[3];         /* orientation vector in the basic frame (when g0 == 0; read in GA's CD) */
  double wa[3], wb[3]; /* end offsets in the basic frame (OFFT GGG; read in GA's, GB's CD) */
  int v_basic;         /* OFFT BGG: v was given in basic (else in GA's CD frame) */
  int group;           /* index into fbBdfDeck.groups, -1 none */
  fbBdfLoc loc;
} fbBdfBeam;

typedef struct fbBdfConm2 {
  int id, grid;
  int cid;           /* system of X and I as read (-1: X the basic centre of mass) */
  double m;          /* mass [mass] */
  double off[3];     /* offset of the centre of mass from the grid, basic frame [length] */
  double inertia[6]; /* I11 I21 I22 I31 I32 I33 about the centre of mass, basic axes
                        [mass length^2] */
  int group;
  fbBdfLoc loc;
} fbBdfConm2;

/* A 6x6 mass matrix at a grid (CONM1), in the basic frame. */
typedef struct fbBdfConm1 {
  int id, grid;
  double m[6][6]; /* symmetric mass [mass, mass length, mass length^2] (from M11..M66) */
  fbBdfLoc loc;
} fbBdfConm1;

/* A scalar spring (CELAS1 resolved through PELAS, or CELAS2). g2 == 0: grounded. */
typedef struct fbBdfSpring {
  int id;
  int g1, c1, g2, c2; /* grids and DOF components 1..6 */
  double k;           /* stiffness [force/length or moment/rad] */
  int pid;            /* PELAS id for CELAS1 (0 for CELAS2) */
  int group;
  fbBdfLoc loc;
} fbBdfSpring;

typedef struct fbBdfRbe2 {
  int id, gn; /* element id, independent grid */
  int cm;     /* dependent DOF digits (e.g. 123456) */
  int ndep;   /* number of dependent grids */
  int *dep;   /* dependent grids (ndep) */
  fbBdfLoc loc;
} fbBdfRbe2;

/* RBE3: the reference grid's REFC DOFs follow the weighted least-squares rigid motion of the
 * independent grids' components. */
typedef struct fbBdfRbe3 {
  int id, refgrid; /* element id, reference (dependent) grid */
  int refc;        /* dependent DOF digits of the reference grid */
  int nind;        /* independent grids, one entry per grid of each weight group */
  int *grid;       /* independent grid ids (nind) */
  int *comp;       /* their component digits Ci (nind) */
  double *wt;      /* their weights WTi > 0 (nind) */
  fbBdfLoc loc;
} fbBdfRbe3;

typedef struct fbBdfSpc {
  int sid, grid, dofs; /* set id, grid (the first of a THRU range), DOFs */
  int grid_thru;       /* last grid of a THRU range (its absent ids skipped), 0 none */
  double value;        /* enforced value (must be 0 for modes) */
  fbBdfLoc loc;
} fbBdfSpc;

typedef struct fbBdfEigrl {
  int sid;
  double v1, v2; /* frequency range [Hz], 0 blank */
  int nd;        /* number of roots wanted, 0 blank */
} fbBdfEigrl;

typedef struct fbBdfPelas {
  int id;
  double k;
  fbBdfLoc loc;
} fbBdfPelas;

/* A CBUSH: six uncoupled springs along and about the element axes, from GA to GB (0:
 * grounded) at the point S of the way from GA to GB, rigidly tied to both grids. */
typedef struct fbBdfBush {
  int id, pid;       /* element and PBUSH id */
  int ga, gb;        /* grids, gb 0: grounded */
  int g0;            /* orientation grid (0: use v) */
  int has_v;         /* 1: X1-X3 given (v, read in GA's CD frame) */
  double v[3];       /* orientation vector (basic once resolved) */
  int cid;           /* element system, -1 blank (axes from GA->GB and v) */
  double s;          /* spring-damper location along GA->GB [-] (default 0.5) */
  double axes[3][3]; /* rows: element x, y, z in basic (resolved) */
  double at[3];      /* the spring-damper point in basic [length] (resolved) */
  double k[6];       /* K1..K6 from the PBUSH (resolved) [force/length, moment/rad] */
  int at_pid[2];     /* line and column of PID (messages) */
  int col;           /* column of the card name (messages) */
  fbBdfLoc loc;
} fbBdfBush;

/* A PBUSH: nominal stiffness and damping along the element axes. */
typedef struct fbBdfPbush {
  int id;
  double k[6];  /* K1..K6 [force/length, moment/rad] */
  double b[6];  /* B1..B6 viscous damping [force s/length, moment s/rad] (recorded) */
  double ge[6]; /* GE1..GE6 structural damping [-] (recorded; GE1 alone: all six) */
  fbBdfLoc loc;
} fbBdfPbush;

/* A PSHELL: the shell section (QRG field order PID MID1 T MID2 12I/T**3 MID3 TS/T NSM / Z1 Z2
 * MID4). A blank MID is 0; MID4 (membrane-bending coupling) is refused. */
typedef struct fbBdfPshell {
  int id;
  int mid1;          /* membrane material (0: no membrane stiffness) */
  int mid2;          /* bending material (0: membrane only) */
  int mid3;          /* transverse shear material (0 with MID2: shear-rigid, a thin plate) */
  double t;          /* membrane thickness [length], 0 blank (then every element gives T1-T4) */
  double bend_ratio; /* 12I/T**3: bending inertia over that of a solid plate of thickness T [-] */
  double ts_ratio;   /* TS/T: transverse shear thickness over T [-] (default 0.833333) */
  double nsm;        /* non-structural mass per area [mass/length^2] */
  double z1, z2;     /* stress fibre distances [length] (recorded; no effect on K or M) */
  int at_mid[3][2];  /* line and column of MID1, MID2, MID3 (messages) */
  fbBdfLoc loc;
} fbBdfPshell;

/* A CQUAD4 (nn 4) or CTRIA3 (nn 3): grids, PSHELL, material orientation (recorded: with MAT1
 * it changes neither K nor M), corner thicknesses. */
typedef struct fbBdfShell {
  int id, pid;    /* element and PSHELL id */
  int nn;         /* grids: 4 CQUAD4, 3 CTRIA3 */
  int g[4];       /* grids G1..Gnn, in order around the element */
  int mcid;       /* material system MCID, -1: THETA given (or blank) */
  double theta;   /* material orientation angle [deg] (recorded) */
  int tflag;      /* TFLAG: 0 T1-T4 are thicknesses, 1 fractions of the PSHELL T */
  double tc[4];   /* T1..Tnn as read, -1 blank */
  double t[4];    /* corner thicknesses [length] (resolved: PSHELL T where Ti blank) */
  int group;      /* index into fbBdfDeck.groups, -1 none */
  int at_pid[2];  /* line and column of PID (messages) */
  int at_g[4][2]; /* line and column of each grid field (messages) */
  int col;        /* column of the card name */
  fbBdfLoc loc;
} fbBdfShell;

/* A named element group, from "$GROUP NAME" ... "$END GROUP" comment lines. */
typedef struct fbBdfGroup {
  char name[64];
} fbBdfGroup;

typedef struct fbBdfDeck {
  size_t ngrid, nbeam, nprop, nmat, nconm2, nspring, nrbe2, nspc, neigrl, npelas, ngroup;
  size_t ncoord;      /* coordinate systems */
  fbBdfCoord *coords; /* sorted by id after reading (ncoord) */
  size_t nconm1;
  fbBdfConm1 *conm1s;
  fbBdfGrid *grids;
  fbBdfBeam *beams;
  fbBdfBeamProp *props;
  fbBdfMat *mats;
  fbBdfConm2 *conm2s;
  fbBdfSpring *springs;
  fbBdfRbe2 *rbe2s;
  size_t nrbe3;
  fbBdfRbe3 *rbe3s;
  fbBdfSpc *spcs;
  fbBdfEigrl *eigrls;
  fbBdfPelas *pelas;
  fbBdfGroup *groups;
  int case_spc;              /* SPC set selected in case control, 0 none */
  int case_method;           /* METHOD set selected in case control, 0 none */
  fbBdfLoc case_spc_at;      /* the case control line that selects the SPC set */
  fbBdfLoc case_method_at;   /* the case control line that selects the METHOD */
  int sol;                   /* SOL of the executive control (103, ...), 0 none */
  int coupmass;              /* PARAM,COUPMASS > 0: consistent beam mass */
  double wtmass;             /* PARAM,WTMASS (default 1) */
  int autospc;               /* PARAM,AUTOSPC (default 1: YES) */
  double k6rot;              /* PARAM,K6ROT (default 100): recorded; acts on shells only */
  int grdpnt;                /* PARAM,GRDPNT reference grid of the weight output (-1 none) */
  fbBdfLoc grdpnt_at;        /* the PARAM,GRDPNT card */
  char ignored_params[256];  /* output-only PARAMs met, "PRTMAXIM, POST" ("" none) */
  char ignored_control[256]; /* output requests and other case control not used, likewise */
  uint64_t checksum;         /* FNV-1a 64 of the bytes of every file read, in reading order */
  size_t nfiles;             /* file names kept for locations */
  char **files;
  size_t nbush, npbush; /* CBUSH elements and PBUSH properties */
  fbBdfBush *bushes;
  fbBdfPbush *pbushes;
  size_t nshell, npshell; /* CQUAD4/CTRIA3 elements and PSHELL properties */
  fbBdfShell *shells;
  fbBdfPshell *pshells;
} fbBdfDeck;

/* Read a deck from a file (INCLUDE paths relative to the including file). */
fbStatus fb_bdf_load(const char *path, fbBdfDeck **deck, fbError *err);
/* Read a deck from memory; name is used in messages, INCLUDE relative to base_dir (or cwd). */
fbStatus fb_bdf_read_string(const char *text, const char *name, const char *base_dir,
                            fbBdfDeck **deck, fbError *err);
void fb_bdf_free(fbBdfDeck *deck);

/* Lookups (index or -1). */
long fb_bdf_grid_index(const fbBdfDeck *deck, int id);
long fb_bdf_group_index(const fbBdfDeck *deck, const char *name);
long fb_bdf_coord_index(const fbBdfDeck *deck, int id);

/* Basic-frame position of the point with coordinates x in resolved system c. */
void fb_bdf_coord_to_basic(const fbBdfCoord *c, const double x[3], double out[3]);
/* Rows: the unit directions of system c's components 1, 2, 3 at the basic point xb (for a
 * cylindrical or spherical system those at xb; on its axis, those of theta = phi = 0). */
void fb_bdf_coord_axes_at(const fbBdfCoord *c, const double xb[3], double axes[3][3]);

/* FNV-1a 64-bit hash, continued from h (start with FB_FNV1A_INIT). */
#define FB_FNV1A_INIT 0xcbf29ce484222325ULL
uint64_t fb_fnv1a(uint64_t h, const void *data, size_t n);

#ifdef __cplusplus
}
#endif
#endif
