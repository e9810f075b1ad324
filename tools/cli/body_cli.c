/* Shared command-line handling of a flexible body: the --scale and --constrained options,
 * node id lists, loading deck -> free-free FE model, and the body's mount nodes (from a
 * vehicle file, else the deck's default numbering). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "body_cli.h"
#include "cli.h"

int fr_body_cli_option(const char *cmd, int argc, char **argv, int *i, frBodyCli *b) {
  const char *o = argv[*i];
  if (!strcmp(o, "--constrained")) {
    b->constrained = 1;
    return 1;
  }
  if (strcmp(o, "--scale")) return 0;
  if (*i + 1 >= argc) return fr_cli_usage(cmd, "--scale: expected GROUP=FACTOR"), -1;
  const char *v = argv[++*i], *eq = strchr(v, '=');
  char *end = NULL;
  double f = eq ? strtod(eq + 1, &end) : 0.0;
  if (!eq || eq == v || (size_t)(eq - v) >= sizeof b->scale_buf[0] || !end || *end || !(f > 0))
    return fr_cli_usage(cmd, "--scale: expected GROUP=FACTOR with FACTOR > 0, found '%s'", v), -1;
  if (b->nscale == FR_BODY_MAX_SCALE)
    return fr_cli_usage(cmd, "--scale: at most %d", FR_BODY_MAX_SCALE), -1;
  snprintf(b->scale_buf[b->nscale], sizeof b->scale_buf[0], "%.*s", (int)(eq - v), v);
  b->scale_group[b->nscale] = b->scale_buf[b->nscale];
  b->scale_E[b->nscale++] = f;
  return 1;
}

int fr_body_cli_ids(const char *cmd, const char *opt, const char *s, int *ids, size_t *n) {
  *n = 0;
  const char *p = s;
  while (*p) {
    char *end;
    long v = strtol(p, &end, 10);
    if (end == p || v <= 0 || v > 2147483647L || (*end && *end != ',') || *n == FR_BODY_MAX_IDS) {
      fr_cli_usage(cmd, "%s: expected node ids ID,ID,... (at most %d), found '%s'", opt,
                   FR_BODY_MAX_IDS, s);
      return 0;
    }
    ids[(*n)++] = (int)v;
    p = *end ? end + 1 : end;
  }
  if (*n == 0) {
    fr_cli_usage(cmd, "%s: expected node ids", opt);
    return 0;
  }
  return 1;
}

frStatus fr_body_cli_load(frBodyCli *b, fbBdfDeck **deck, fbFeModel **fe, frError *err) {
  fbError fe_err;
  *deck = NULL;
  *fe = NULL;
  if (fb_bdf_load(b->path, deck, &fe_err) != FB_OK) return fr_error_from_fb(err, &fe_err);
  if (b->case_spc && !b->free && (*deck)->case_spc > 0) b->constrained = 1;
  fbFeOptions o = fb_fe_options_default();
  if (!b->constrained) {
    o.spc_set = 0;
    o.ignore_ps = 1;
  }
  o.nscale = b->nscale;
  o.scale_group = b->scale_group;
  o.scale_E = b->scale_E;
  if (fb_fe_build(*deck, &o, fe, &fe_err) != FB_OK) {
    fb_bdf_free(*deck);
    *deck = NULL;
    fr_error_from_fb(err, &fe_err);
    if (err->status == FR_ERR_INPUT && !strncmp(err->msg, "stiffness scaling", 17))
      fr_error_set(err, FR_ERR_USAGE, "--scale: %.900s in %.100s", fe_err.msg, b->path);
    else if (err->status == FR_ERR_INPUT && !strchr(err->msg, ':'))
      fr_error_set(err, FR_ERR_INPUT, "%.200s: %.800s", b->path, fe_err.msg);
    return err->status;
  }
  return FR_OK;
}

frStatus fr_body_cli_check_ids(const char *cmd, const char *opt, const frBodyCli *b,
                               const fbFeModel *fe, const int *ids, size_t n, frError *err) {
  for (size_t k = 0; k < n; k++)
    for (size_t q = 0; q < k; q++)
      if (ids[q] == ids[k])
        return fr_error_set(err, FR_ERR_USAGE, "%s: %s: expected distinct node ids, found %d twice",
                            cmd, opt, ids[k]);
  for (size_t k = 0; k < n; k++)
    if (fb_fe_grid_index(fe, ids[k]) < 0)
      return fr_error_set(err, FR_ERR_USAGE,
                          "%s: %s: expected grids of %s, found node %d (not a grid)", cmd, opt,
                          b->path, ids[k]);
  return FR_OK;
}

frStatus fr_body_cli_check_modes(const char *cmd, const char *what, const frBodyCli *b,
                                 const fbFeModel *fe, size_t nmodes, size_t nrigid, const int *ifc,
                                 size_t nifc, frError *err) {
  /* a mode needs mass: at most as many modes as DOFs with mass; Craig-Bampton's reduced model
     (the interface DOFs and the fixed-interface modes) has at most the model's DOFs with mass */
  size_t nmass = 0, noff = 0, nb = 0;
  for (size_t i = 0; i < fe->n; i++) {
    int at_ifc = 0;
    for (size_t k = 0; k < nifc; k++)
      at_ifc |= fe->grid_id[fe->dof_grid[i]] == ifc[k];
    nb += at_ifc;
    int has_mass = fb_fe_diag(fe, i, 1) > 0;
    nmass += has_mass;
    noff += !at_ifc && has_mass;
  }
  size_t most = nmass, room = nmass > nb ? nmass - nb : 0; /* room: beside the interface */
  if (nifc) most = noff < room ? noff : room;
  most = most > nrigid ? most - nrigid : 0;
  if (nmodes <= most) return FR_OK;
  char ifc_note[160] = "";
  if (nifc)
    snprintf(ifc_note, sizeof ifc_note,
             ", %zu off the interface; the reduced model holds the %zu interface DOFs", noff, nb);
  return fr_error_set(err, FR_ERR_USAGE,
                      "%s: %s: expected at most %zu modes (%s has %zu DOF, %zu with mass%s, %zu "
                      "rigid-body modes), found %zu",
                      cmd, what, most, b->path, fe->n, nmass, ifc_note, nrigid, nmodes);
}

frStatus fr_body_cli_vehicle(const char *cmd, const char *vehicle, const frBodyCli *b,
                             const fbFeModel *fe, int nodes[FR_BODY_NODE_MAX], size_t *nnode,
                             frError *err) {
  frVehicleModel *vm = NULL;
  *nnode = 0;
  frStatus st = fr_vehicle_model_load(vehicle, NULL, &vm, err);
  if (st != FR_OK) return st;
  uint64_t sum = fr_vehicle_model_body_checksum(vm);
  size_t n = fr_vehicle_model_body_nodes(vm, nodes);
  fr_vehicle_model_free(vm);
  if (sum != fe->checksum)
    return fr_error_set(err, FR_ERR_USAGE,
                        "%s: --vehicle: expected a vehicle whose body model is %s (deck "
                        "checksum %016llx), found %s with %s",
                        cmd, b->path, (unsigned long long)fe->checksum, vehicle,
                        sum ? "another body" : "no body section");
  *nnode = n;
  return FR_OK;
}

size_t fr_body_cli_deck_mounts(const char *cmd, const char *what, const fbFeModel *fe,
                               int ids[FR_MOUNT_COUNT]) {
  static const int deck[FR_MOUNT_COUNT] = {9001, 9002, 9003, 9004};
  size_t n = 0;
  for (int k = 0; k < FR_MOUNT_COUNT; k++)
    if (fb_fe_grid_index(fe, deck[k]) >= 0) ids[n++] = deck[k];
  if (n)
    fr_log(FR_LOG_WARNING,
           "%s: %s: the strut mounts taken as the deck's nodes 9001-9004 (%zu of them; the "
           "bundled decks' numbering); --vehicle V.yaml takes its body.mounts",
           cmd, what, n);
  return n;
}
