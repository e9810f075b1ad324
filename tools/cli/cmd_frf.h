/* flexride frf: the command's options and its output stage (cmd_frf.c, cmd_frf_out.c). */
#ifndef FLEXRIDE_TOOLS_CMD_FRF_H
#define FLEXRIDE_TOOLS_CMD_FRF_H

#include "body_cli.h"
#include "cli.h"
#include "flexbody/frf.h"

#define FR_FRF_MAX_PAIRS 16

typedef struct frFrfCli {
  frBodyCli body;
  const char *outdir; /* --out; then its staging folder, where the outputs are written */
  char outbuf[1024];  /* the default output folder */
  fbFrfPoint input;   /* --input */
  int has_input;
  const char *preset;         /* --preset name, NULL if none */
  size_t preset_at;           /* the pairs given before --preset (its pairs follow them) */
  const char *vehicle;        /* --vehicle: the mounts its body.mounts, or NULL */
  int mounts[FR_MOUNT_COUNT]; /* strut mounts FL FR RL RR (presets, Craig-Bampton) */
  size_t nmount;              /* mounts known (0 until the body is loaded) */
  size_t npair;               /* (input, output) pairs */
  fbFrfPoint in[FR_FRF_MAX_PAIRS], out[FR_FRF_MAX_PAIRS];
  double f0, f1, df;           /* frequency range and step [Hz] */
  size_t nmodes;               /* --modes */
  int modes_given;             /* --modes given (else the default 40) */
  int cb, direct, convergence; /* --method cb, --direct, --convergence */
  int residual;                /* 0 --no-residual; 1 --residual: static correction;
                                  2 --residual-vector: residual modes (the default, free) */
  size_t blocks;               /* --residual-vector blocks per point */
  const fbFeModel *fe;         /* the body's FE model (for --residual) */
  size_t nf;                   /* number of frequencies */
  double *f;                   /* frequencies [Hz] (nf) */
} frFrfCli;

/* Modal model: free (n elastic modes) or Craig-Bampton at the mounts (n fixed-interface); free
 * with r->residual 2: plus the residual modes of every input and output point. */
frStatus fr_frf_modal_model(const frFrfCli *r, const fbFeModel *fe, int cb, size_t n, fbModal **m,
                            frError *err);
/* FRFs of every pair, from m or (m NULL) from the direct solve d: re, im (nf x npair). */
frStatus fr_frf_eval(const frFrfCli *r, const fbModal *m, const fbFrfDirect *d, double *re,
                     double *im, frError *err);
/* Compute, write frf.csv / frf.png (and convergence.csv), print the tables. */
frStatus fr_frf_run(const frFrfCli *r, const frCli *cli, const fbFeModel *fe, frError *err);

#endif
