/* Shared command-line handling of a flexible body (flexride modes, flexride frf): read the
 * NASTRAN deck, apply group stiffness scalings, assemble the free-free FE model. */
#ifndef FLEXRIDE_TOOLS_BODY_CLI_H
#define FLEXRIDE_TOOLS_BODY_CLI_H

#include "flexbody/bdf.h"
#include "flexbody/fe.h"
#include "flexride/flexride.h"
#include "flexride/vehicle.h"

#define FR_BODY_MAX_SCALE 16
#define FR_BODY_MAX_IDS 256

/* Options common to the body commands. */
typedef struct frBodyCli {
  const char *path; /* BODY deck */
  int constrained;  /* 1: apply the deck's SPCs (no rigid modes) */
  int free;         /* 1: --free, the free-free body (no SPC set, no GRID PS) */
  int case_spc;  /* 1: a deck whose case control selects an SPC set is constrained (unless free) */
  size_t nscale; /* --scale GROUP=F count */
  const char *scale_group[FR_BODY_MAX_SCALE]; /* group names */
  double scale_E[FR_BODY_MAX_SCALE];          /* factors on E [-] */
  char scale_buf[FR_BODY_MAX_SCALE][64];      /* storage for the names */
} frBodyCli;

/* Consume a body option at argv[*i] (--scale, --constrained); 1 if consumed, 0 if not, -1 on
 * a usage error (message printed). */
int fr_body_cli_option(const char *cmd, int argc, char **argv, int *i, frBodyCli *b);
/* Parse "ID,ID,..." into ids (at most FR_BODY_MAX_IDS); 0 on a usage error (printed). */
int fr_body_cli_ids(const char *cmd, const char *opt, const char *s, int *ids, size_t *n);
/* Read the deck and assemble the model; with case_spc and without free, a deck whose case
 * control selects an SPC set sets b->constrained, as NASTRAN constrains it. */
frStatus fr_body_cli_load(frBodyCli *b, fbBdfDeck **deck, fbFeModel **fe, frError *err);

/* Option values checked against the loaded model before any work (FR_ERR_USAGE, exit 2, the
 * option named): every id a grid of the body. */
frStatus fr_body_cli_check_ids(const char *cmd, const char *opt, const frBodyCli *b,
                               const fbFeModel *fe, const int *ids, size_t n, frError *err);
/* nmodes (what: the option or deck entry that gave it) modes plus nrigid rigid-body modes fit
 * the model's DOFs with mass (off the nifc interface grids ifc, Craig-Bampton). */
frStatus fr_body_cli_check_modes(const char *cmd, const char *what, const frBodyCli *b,
                                 const fbFeModel *fe, size_t nmodes, size_t nrigid, const int *ifc,
                                 size_t nifc, frError *err);

/* The nodes vehicle (a vehicle file whose body model is this deck, else FR_ERR_USAGE) couples
 * or measures at (fr_vehicle_model_body_nodes: mounts, points, attachments) into nodes
 * (nnode of them), its body.mounts FL FR RL RR first. */
frStatus fr_body_cli_vehicle(const char *cmd, const char *vehicle, const frBodyCli *b,
                             const fbFeModel *fe, int nodes[FR_BODY_NODE_MAX], size_t *nnode,
                             frError *err);
/* The strut mounts of a body without a vehicle file: the deck's nodes 9001-9004 (the bundled
 * decks' numbering of FL FR RL RR), those it has, into ids; a warning names them as a
 * fallback (what: the option that needs them). 0 where the deck has none of them. */
size_t fr_body_cli_deck_mounts(const char *cmd, const char *what, const fbFeModel *fe,
                               int ids[FR_MOUNT_COUNT]);

#endif
