/* Internal interface between the bulk-data lexer (bdf_lex.c), which turns lines into cards of
 * fields, and the card interpreter (bdf_cards.c), which fills the deck. Not installed. */
#ifndef FLEXBODY_BDF_INTERNAL_H
#define FLEXBODY_BDF_INTERNAL_H

#include "flexbody/bdf.h"

/* Tolerance of the CONM2 inertia check, relative to the trace: the rounding of 8-column fields
 * (about 5 significant digits) on a body at the triangle-inequality limit (a lamina). */
#define FB_BDF_INERTIA_TOL 1e-4

/* One card: its fields in NASTRAN order (f[0] the name, f[1..8] fields 2-9 of the first line,
 * f[9..16] fields 2-9 of the first continuation, ...), each with its line and column. */
typedef struct fbBdfCard {
  char name[17];    /* card name, upper case, without a large-field '*' */
  size_t nf, cap;   /* fields used and allocated */
  char (*f)[17];    /* field text, trimmed (nf) */
  int *line, *col;  /* 1-based line and column of each field (nf) */
  const char *file; /* file the card is in */
  int line0;        /* line of the card name */
  int group;        /* named group open at the card's first line, -1 none */
} fbBdfCard;

/* Parsing state shared by the lexer and the interpreter. */
typedef struct fbBdfParse {
  fbBdfDeck *deck;
  size_t cap_grid, cap_beam, cap_prop, cap_mat, cap_conm2, cap_spring, cap_rbe2, cap_spc, cap_eigrl,
      cap_pelas, cap_group, cap_coord, cap_conm1, cap_rbe3; /* allocated sizes of the deck arrays */
  size_t cap_bush, cap_pbush;                               /* likewise, CBUSH and PBUSH */
  size_t cap_shell, cap_pshell;                             /* CQUAD4/CTRIA3 and PSHELL */
  int group;                                                /* open group, -1 none */
  int depth;                                                /* INCLUDE depth */
  int in_bulk, in_case; /* the section being read (kept across INCLUDEs): bulk data; case
                           control (else executive control) */
  int done;             /* ENDDATA seen */
  int ctl_cont;         /* the previous control line ended with ',' (continued) */
  int ctl_plot;         /* inside an OUTPUT(PLOT/XYPLOT/...) section */
  int nsubcase;         /* SUBCASEs met */
  int sub_id, sub_line; /* the open SUBCASE and its line */
  int g_spc, g_method;  /* global (above the first SUBCASE) selections, 0 none */
  int s_spc, s_method;  /* the open SUBCASE's own selections, -1 none */
  fbBdfLoc g_spc_at, g_method_at, s_spc_at, s_method_at;
} fbBdfParse;

/* One executive or case control line (bdf_control.c); in_case 0: executive, 1: case control.
 * Sets *is_param for a case control PARAM, which the caller reads as a bulk PARAM card. */
fbStatus fb_bdf_control_line(fbBdfParse *p, const char *line, const char *file, int lineno,
                             int in_case, int *is_param, fbError *err);
/* End of the case control (BEGIN BULK): the SUBCASEs' selections resolved into the deck. */
fbStatus fb_bdf_control_end(fbBdfParse *p, const char *file, fbError *err);
/* Append name to a ", "-separated list of size bytes, once. */
void fb_bdf_note(char *list, size_t size, const char *name);

/* Interpret one card into the deck (bdf_cards.c). */
fbStatus fb_bdf_card(fbBdfParse *p, const fbBdfCard *c, fbError *err);
/* Resolve derived data after all cards: PELAS into CELAS1, checks of references. */
fbStatus fb_bdf_finish(fbBdfParse *p, fbError *err);

/* Coordinate systems (bdf_coord.c): the CORD1R/C/S and CORD2R/C/S cards, and their resolution
 * after all cards (grids sorted): systems, GRID CP positions, CD frames, CBAR/CBEAM vectors and
 * offsets, CONM2 CID, all turned to the basic frame. */
fbStatus fb_bdf_card_cord(fbBdfParse *p, const fbBdfCard *c, fbError *err);
fbStatus fb_bdf_coord_finish(fbBdfDeck *d, fbError *err);

/* CBUSH and PBUSH (bdf_bush.c); their resolution after the coordinate systems: PBUSH
 * stiffness, grids, element axes and the spring-damper point in basic. */
fbStatus fb_bdf_card_cbush(fbBdfParse *p, const fbBdfCard *c, fbError *err);
fbStatus fb_bdf_card_pbush(fbBdfParse *p, const fbBdfCard *c, fbError *err);
fbStatus fb_bdf_bush_finish(fbBdfDeck *d, fbError *err);

/* PSHELL, CQUAD4 and CTRIA3 (bdf_shell.c); their resolution after the coordinate systems:
 * grids, PSHELL and its MAT1s, MCID, corner thicknesses. */
fbStatus fb_bdf_card_pshell(fbBdfParse *p, const fbBdfCard *c, fbError *err);
fbStatus fb_bdf_card_cquad4(fbBdfParse *p, const fbBdfCard *c, fbError *err);
fbStatus fb_bdf_card_ctria3(fbBdfParse *p, const fbBdfCard *c, fbError *err);
fbStatus fb_bdf_shell_finish(fbBdfDeck *d, fbError *err);

/* Grow *arr (element size sz) so that n+1 elements fit; 0 on failure (err set). */
int fb_bdf_grow(void **arr, size_t *cap, size_t n, size_t sz, fbError *err);

/* Field accessors: blank fields take the default when has_def, else are an error. */
fbStatus fb_bdf_int(const fbBdfCard *c, size_t i, const char *what, int has_def, int def, int *out,
                    fbError *err);
fbStatus fb_bdf_real(const fbBdfCard *c, size_t i, const char *what, int has_def, double def,
                     double *out, fbError *err);
/* 1 if field i is blank or absent. */
int fb_bdf_blank(const fbBdfCard *c, size_t i);
/* 1 if field i holds an integer. */
int fb_bdf_is_int(const fbBdfCard *c, size_t i);
/* Parse NASTRAN real text ("1.0", "2.59-3", "1.D+3", ".5"); 0 on failure. */
int fb_bdf_parse_real(const char *s, double *v);
/* Where field i of c is (absent: just after the card's last field). */
fbBdfAt fb_bdf_at(const fbBdfCard *c, size_t i);
/* The error of a field referring to a card that is not in the deck:
 * "file:line:col: CARD EID field N (WHAT): expected a defined KIND, found ID". */
fbStatus fb_bdf_undefined(const char *file, fbBdfAt at, const char *card, int eid, const char *what,
                          const char *kind, int id, fbError *err);
/* Set an input error located at field i of c. */
fbStatus fb_bdf_field_error(const fbBdfCard *c, size_t i, const char *what, const char *expected,
                            fbError *err);

/* A DOF component list such as 123456 (bdf_cards.c). */
fbStatus fb_bdf_dofs(const fbBdfCard *c, size_t i, const char *what, int zero_ok, int *out,
                     fbError *err);
/* The RBE3 card and the check of its grids after all cards (bdf_rbe3.c). */
fbStatus fb_bdf_card_rbe3(fbBdfParse *p, const fbBdfCard *c, fbError *err);
fbStatus fb_bdf_rbe3_finish(const fbBdfDeck *d, fbError *err);
/* The RBAR card, read as the RBE2 it equals (bdf_rbar.c). */
fbStatus fb_bdf_card_rbar(fbBdfParse *p, const fbBdfCard *c, fbError *err);
#endif
