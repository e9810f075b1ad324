/* flexride modes: normal modes of a flexible body from its NASTRAN deck, free-free or
 * Craig-Bampton; writes modes.csv (with a shape-based description), the modal file body.fbm
 * (the shapes at the nodes a vehicle needs) and, when asked, the mode shapes at every node as
 * a legacy VTK file for ParaView. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "body_cli.h"
#include "cli.h"
#include "flexbody/frf.h"
#include "flexbody/modes.h"
#include "flexride/output.h"
#include "flexride/vehicle.h"

static const char fr_modes_help[] =
    "BODY.bdf [--out DIR] [--modes N] [--method free|cb] [--interface ID,ID,...] [--punch PCH]\n"
    "         [--nodes ID,ID,... | --all-nodes | --vehicle V.yaml] [--vtk FILE]\n"
    "         [--scale GROUP=FACTOR]...\n"
    "         [--constrained | --free] [--write-punch] [--residual-vector [--blocks B]]\n"
    "         [--solver auto|dense|sparse] [--export-mtx DIR]\n\n"
    "Normal modes of a flexible body from a NASTRAN bulk-data deck. Free-free unless the case\n"
    "control selects an SPC set (below): the six rigid-body modes are found (an error if not\n"
    "six) and listed first. --modes N: elastic\n"
    "modes (free; default the EIGRL ND that METHOD selects, else 20) or fixed-interface\n"
    "modes (cb, default 40). --method cb:\n"
    "Craig-Bampton with the interface nodes (default the strut mounts: --vehicle's\n"
    "body.mounts, else with a warning the deck's nodes 9001-9004), all\n"
    "reduced-model modes kept. --scale multiplies E and G of the beams of a $GROUP (e.g.\n"
    "STRUT_FL=1.5). A deck whose case control selects an SPC set (SPC = n) is constrained\n"
    "as NASTRAN constrains it (the set and GRID PS; no rigid modes expected); --free asks for\n"
    "the free-free body of such a deck; --constrained keeps GRID PS on a deck that selects\n"
    "no set. --method cb and --residual-vector use the free body.\n"
    "Writes DIR/modes.csv (mode,frequency[Hz],zeta[-],description) and DIR/body.fbm: the\n"
    "shapes at the interface nodes and nodes 9000-9999 (the mounts, seats and other points a\n"
    "vehicle names), or --nodes, or the nodes vehicle V.yaml couples or measures at (its\n"
    "mounts, points and attachments; its body must be this deck), or every node with\n"
    "--all-nodes; each mode's description,\n"
    "made from the shapes at every node, is kept in it. --vtk FILE: the mesh and the mode\n"
    "shapes at every node as a legacy VTK file for ParaView (one vector field per mode). With\n"
    "--write-punch also\n"
    "DIR/modes.pch (NASTRAN punch, every node). --punch FILE.pch takes the modes\n"
    "from NASTRAN SOL 103 punch output instead (coordinates and mass properties from BODY,\n"
    "shapes re-normalised to unit modal mass when every grid is punched).\n"
    "--residual-vector (free modes) appends residual modes for unit loads x, y, z at the\n"
    "interface nodes (default the strut mounts, as for cb): B blocks (default 2) of Krylov\n"
    "vectors of the dropped modes' flexibility, reduced in each band of uniform default\n"
    "damping (see flexride frf).\n"
    "--solver: dense (LAPACKE, models up to 10000 DOFs), sparse (SLEPc Krylov-Schur, shift-\n"
    "and-invert on a CHOLMOD factor, MUMPS under MPI; the rigid modes exact from the geometry;\n"
    "also as mpirun -n N flexride modes ..., rank 0 writes) or auto (default: dense up to 10000\n"
    "DOFs, else sparse).\n"
    "--export-mtx DIR writes K and M over the analysis DOFs as DIR/K.mtx and DIR/M.mtx\n"
    "(Matrix Market, symmetric) for another solver (tools/bench/bench_modes_scipy.py).\n";

/* Orthogonality residuals above which punched modes are not those of the deck. */
#define FR_MODES_PUNCH_ORTHO 1e-3

typedef struct frModesCli {
  frBodyCli body;
  const char *out;
  char outbuf[1024]; /* the default output folder */
  size_t nmodes;
  const char *punch;   /* --punch: NASTRAN SOL 103 punch modes instead of solving */
  const char *vtk;     /* --vtk: the legacy VTK file of the mesh and shapes, or NULL */
  const char *vehicle; /* --vehicle: the modal file's nodes those of this vehicle, or NULL */
  int cb, all_nodes, write_punch, residual;
  size_t blocks; /* --blocks (residual modes) */
  int ifc[FR_BODY_MAX_IDS], nodes[FR_BODY_MAX_IDS];
  size_t nifc, nnodes;
  fbModesSolver solver;   /* --solver */
  const char *export_mtx; /* --export-mtx DIR */
} frModesCli;

static int fr_modes_args_check(frModesCli *r);

/* 0 if the folder of path exists and takes new files (errno set otherwise). */
static int fr_modes_vtk_dir_ok(const char *path) {
  char dir[4096];
  if (!path[0] || path[strlen(path) - 1] == '/') {
    errno = EISDIR;
    return -1;
  }
  snprintf(dir, sizeof dir, "%s", path);
  char *slash = strrchr(dir, '/');
  if (!slash)
    snprintf(dir, sizeof dir, ".");
  else if (slash == dir)
    dir[1] = '\0';
  else
    *slash = '\0';
  return access(dir, W_OK | X_OK);
}

static int fr_modes_args(int argc, char **argv, frModesCli *r) {
  for (int i = 1; i < argc; i++) {
    const char *o = argv[i];
    int used = fr_body_cli_option("modes", argc, argv, &i, &r->body);
    if (used < 0) return 2;
    if (used || !strcmp(o, "--quiet") || !strcmp(o, "-q")) continue;
    if (!strcmp(o, "--free")) {
      r->body.free = 1;
      continue;
    }
    if (!strcmp(o, "--all-nodes") || !strcmp(o, "--write-punch") ||
        !strcmp(o, "--residual-vector")) {
      if (!strcmp(o, "--all-nodes"))
        r->all_nodes = 1;
      else if (!strcmp(o, "--residual-vector"))
        r->residual = 1;
      else
        r->write_punch = 1;
      continue;
    }
    if (o[0] == '-' && strcmp(o, "--out") && strcmp(o, "--modes") && strcmp(o, "--method") &&
        strcmp(o, "--interface") && strcmp(o, "--nodes") && strcmp(o, "--punch") &&
        strcmp(o, "--blocks") && strcmp(o, "--vtk") && strcmp(o, "--vehicle") &&
        strcmp(o, "--solver") && strcmp(o, "--export-mtx"))
      return fr_cli_usage("modes", "unknown option '%s'", o);
    if (o[0] != '-') {
      if (r->body.path) return fr_cli_usage("modes", "unexpected argument '%s'", o);
      r->body.path = o;
      continue;
    }
    if (i + 1 >= argc) return fr_cli_usage("modes", "%s: expected a value", o);
    const char *v = argv[++i];
    if (!strcmp(o, "--out")) {
      r->out = v;
    } else if (!strcmp(o, "--export-mtx")) {
      r->export_mtx = v;
    } else if (!strcmp(o, "--solver")) {
      static const char *const names[] = {"auto", "dense", "sparse"};
      int k = 0;
      while (k < 3 && strcmp(v, names[k]))
        k++;
      if (k == 3)
        return fr_cli_usage("modes", "--solver: expected auto, dense or sparse, found '%s'", v);
      r->solver = (fbModesSolver)k;
    } else if (!strcmp(o, "--punch")) {
      r->punch = v;
    } else if (!strcmp(o, "--vtk")) {
      r->vtk = v;
    } else if (!strcmp(o, "--vehicle")) {
      r->vehicle = v;
    } else if (!strcmp(o, "--modes") || !strcmp(o, "--blocks")) {
      int modes = !strcmp(o, "--modes");
      if (fr_cli_count("modes", o, v, 1, modes ? 2000 : 20, modes ? &r->nmodes : &r->blocks))
        return 2;
    } else if (!strcmp(o, "--method")) {
      if (strcmp(v, "free") && strcmp(v, "cb"))
        return fr_cli_usage("modes", "--method: expected free or cb, found '%s'", v);
      r->cb = !strcmp(v, "cb");
    } else if (!fr_body_cli_ids("modes", o, v, !strcmp(o, "--nodes") ? r->nodes : r->ifc,
                                !strcmp(o, "--nodes") ? &r->nnodes : &r->nifc)) {
      return 2;
    }
  }
  return fr_modes_args_check(r);
}

/* The options together: a deck, an output folder, no exclusive pair. */
static int fr_modes_args_check(frModesCli *r) {
  if (!r->body.path) return fr_cli_usage("modes", "expected a BODY deck");
  if (!r->out &&
      !(r->out = fr_cli_default_out("modes", r->body.path, "", r->outbuf, sizeof r->outbuf)))
    return 2;
  if (!r->out[0]) return fr_cli_usage("modes", "--out: expected a folder");
  if (r->vtk && fr_modes_vtk_dir_ok(r->vtk) != 0)
    return fr_cli_usage("modes", "--vtk: expected a file in an existing folder, found '%s' (%s)",
                        r->vtk, strerror(errno));
  if (r->punch && (r->cb || r->nmodes))
    return fr_cli_usage("modes", "--punch imports the punched modes: no --method cb or --modes");
  if (r->body.free && r->body.constrained)
    return fr_cli_usage("modes", "--free and --constrained exclude each other");
  r->body.case_spc = !r->cb && !r->residual; /* those are of the free body */
  if (r->cb && r->body.constrained)
    return fr_cli_usage("modes", "--constrained and --method cb exclude each other");
  if (r->vehicle && (r->nnodes || r->all_nodes))
    return fr_cli_usage("modes", "--vehicle, --nodes and --all-nodes exclude each other");
  if (r->blocks && !r->residual)
    return fr_cli_usage("modes", "--blocks: only with --residual-vector");
  if (r->solver && (r->cb || r->punch))
    return fr_cli_usage("modes", "--solver: the free or constrained modes of the deck only (not "
                                 "with --method cb or --punch)");
  if (r->export_mtx && !r->export_mtx[0])
    return fr_cli_usage("modes", "--export-mtx: expected a folder");
  if (r->residual && (r->cb || r->punch || r->body.constrained))
    return fr_cli_usage("modes", "--residual-vector: free-free modes of the deck only (not with "
                                 "--method cb, --punch or --constrained)");
  return -1;
}

static frStatus fr_modes_csv(const char *dir, const fbModal *m, frError *err) {
  char path[4096];
  frOutFile f;
  frStatus st = fr_path_join(path, sizeof path, dir, "modes.csv", err);
  if (st == FR_OK) st = fr_outfile_open(&f, path, err);
  if (st != FR_OK) return st;
  fprintf(f.fp, "mode,frequency[Hz],zeta[-],description\n");
  for (size_t j = 0; j < m->nrigid + m->nmode; j++) {
    char d[64];
    fb_modal_describe(m, j, d, sizeof d);
    fprintf(f.fp, "%zu,%.17g,%.17g,%s\n", j + 1, m->freq_hz[j], m->zeta[j], d);
  }
  return fr_outfile_commit(&f, err);
}

/* Each mode's description from its shape at every node, mass-weighted by the deck's masses. */
static frStatus fr_modes_describe(const fbFeModel *fe, fbModal *m, frError *err) {
  fbError fe_err;
  fb_error_clear(&fe_err);
  if (fb_modal_describe_keep_fe(m, fe, &fe_err) != FB_OK) return fr_error_from_fb(err, &fe_err);
  return FR_OK;
}

/* Legacy VTK polydata (VTK file formats, "Simple Legacy Formats"): grids as points, elements
 * as lines, the grid ids and one vector field per mode as point data. */
static frStatus fr_modes_vtk(const char *path, const fbFeModel *fe, const fbModal *m,
                             frError *err) {
  frOutFile f;
  frStatus st = fr_outfile_open(&f, path, err);
  if (st != FR_OK) return st;
  FILE *fp = f.fp;
  fprintf(fp,
          "# vtk DataFile Version 3.0\nflexride mode shapes (mass-normalised)\nASCII\n"
          "DATASET POLYDATA\nPOINTS %zu double\n",
          fe->ngrid);
  for (size_t g = 0; g < fe->ngrid; g++)
    fprintf(fp, "%.9g %.9g %.9g\n", fe->xyz[3 * g], fe->xyz[3 * g + 1], fe->xyz[3 * g + 2]);
  fprintf(fp, "LINES %zu %zu\n", fe->nline, 3 * fe->nline);
  for (size_t e = 0; e < fe->nline; e++)
    fprintf(fp, "2 %d %d\n", fe->lines[e][0], fe->lines[e][1]);
  fprintf(fp, "POINT_DATA %zu\nSCALARS grid_id int 1\nLOOKUP_TABLE default\n", fe->ngrid);
  for (size_t g = 0; g < fe->ngrid; g++)
    fprintf(fp, "%d\n", fe->grid_id[g]);
  for (size_t j = m->nrigid; j < m->nrigid + m->nmode; j++) {
    fprintf(fp, "VECTORS mode_%03zu_%.2fHz double\n", j + 1, m->freq_hz[j]);
    for (size_t g = 0; g < fe->ngrid; g++) { /* grids without a shape (a partial punch): 0 */
      long k = g < m->nnode && m->node_id[g] == fe->grid_id[g]
                   ? (long)g
                   : fb_modal_node_index(m, fe->grid_id[g]);
      double u[3] = {0, 0, 0};
      for (int d = 0; k >= 0 && d < 3; d++)
        u[d] = fb_modal_phi(m, j, (size_t)k, d);
      fprintf(fp, "%.9g %.9g %.9g\n", u[0], u[1], u[2]);
    }
  }
  return fr_outfile_commit(&f, err);
}

/* The modal file with the chosen nodes. */
static frStatus fr_modes_fbm(const char *dir, const frModesCli *r, const fbModal *m, frError *err) {
  int *ids = malloc((m->nnode + 2 * FR_BODY_MAX_IDS + 1) * sizeof *ids);
  if (!ids) return fr_error_set(err, FR_ERR_NOMEM, "modes: out of memory");
  size_t n = 0;
  if (r->nnodes) {
    memcpy(ids, r->nodes, r->nnodes * sizeof *ids);
    n = r->nnodes;
  } else if (!r->all_nodes) {
    for (size_t k = 0; k < m->nnode; k++) {
      int id = m->node_id[k], keep = id >= 9000 && id <= 9999;
      for (size_t q = 0; q < r->nifc; q++)
        keep |= id == r->ifc[q];
      if (keep) ids[n++] = id;
    }
  }
  if (n == 0) /* --all-nodes, or a body without such nodes */
    for (size_t k = 0; k < m->nnode; k++)
      ids[n++] = m->node_id[k];
  fbModal *s = NULL;
  fbError fe_err;
  char path[4096];
  frStatus st = fr_path_join(path, sizeof path, dir, "body.fbm", err);
  if (st == FR_OK && (fb_modal_subset(m, ids, n, &s, &fe_err) != FB_OK ||
                      fb_modal_file_write(path, s, &fe_err) != FB_OK))
    st = fr_error_from_fb(err, &fe_err);
  fb_modal_free(s);
  free(ids);
  return st;
}

static void fr_modes_print(const frModesCli *r, const fbBdfDeck *deck, const fbFeModel *fe,
                           const fbModal *m, double cutoff) {
  const fbMassProps *p = &fe->mass;
  printf("body %s: %zu grids, %zu DOF (%zu removed by AUTOSPC)\n", r->body.path, fe->ngrid, fe->n,
         fe->nautospc);
  printf("mass %.6g kg, centre of mass (%.4f, %.4f, %.4f) m\n", p->mass, p->cg[0], p->cg[1],
         p->cg[2]);
  printf("inertia about the centre of mass: Ixx %.6g  Iyy %.6g  Izz %.6g  Ixy %.4g  Ixz %.4g  "
         "Iyz %.4g kg m^2\n",
         p->I_cg[0][0], p->I_cg[1][1], p->I_cg[2][2], 0.0 - p->I_cg[0][1], 0.0 - p->I_cg[0][2],
         0.0 - p->I_cg[1][2]);
  if (r->body.constrained)
    printf(deck->case_spc ? "constrained: SPC set %d of the case control and GRID PS\n"
                          : "constrained: GRID PS only (the case control selects no SPC set)\n",
           deck->case_spc);
  if (r->cb)
    printf("Craig-Bampton: %zu interface nodes, %zu fixed-interface modes up to %.2f Hz\n", r->nifc,
           r->nmodes, cutoff);
  printf("%5s %12s %8s  %s\n", "mode", "frequency", "zeta", "description");
  printf("%5s %12s %8s\n", "", "[Hz]", "[-]");
  for (size_t j = 0; j < m->nrigid + m->nmode; j++) {
    char d[64];
    fb_modal_describe(m, j, d, sizeof d);
    printf("%5zu %12.4f %8.4f  %s\n", j + 1, m->freq_hz[j], m->zeta[j], d);
  }
  /* NaN: not known (a punch without every grid; rigid coupling of a constrained model) */
  char q[3][32];
  const double qv[3] = {m->ortho_mass, m->ortho_stiff, m->rigid_coupling};
  for (int k = 0; k < 3; k++)
    snprintf(q[k], sizeof q[k], isnan(qv[k]) ? "n/a" : "%.2e", qv[k]);
  printf("orthogonality: max |Phi'M Phi - I| = %s, max |Phi'K Phi - W^2|/max W^2 = %s, "
         "rigid coupling max |D'M phi| = %s\n",
         q[0], q[1], q[2]);
}

/* Solve the modes of the loaded model as the options ask (the interface nodes known). */
static frStatus fr_modes_solve(frModesCli *r, const fbFeModel *fe, fbModal **m, double *cutoff,
                               frError *err) {
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = r->nmodes;
  o.free_free = !r->body.constrained;
  o.solver = r->solver;
  fbError fe_err;
  fbStatus s;
  if (r->cb) {
    o.interface_ids = r->ifc;
    o.ninterface = r->nifc;
    s = fb_modes_craig_bampton(fe, &o, m, cutoff, &fe_err);
  } else {
    fbFrfPoint pts[3 * FR_BODY_MAX_IDS];
    size_t npt = fb_frf_points_xyz(r->ifc, r->nifc, pts);
    size_t nblock = !r->residual ? 0 : r->blocks ? r->blocks : 2;
    s = fb_modes_solve_residual(fe, &o, pts, npt, nblock, m, NULL, &fe_err);
  }
  return s == FB_OK ? FR_OK : fr_error_from_fb(err, &fe_err);
}

/* Modes from a NASTRAN punch file, with the deck's coordinates and mass properties; shapes
 * re-normalised to unit modal mass when the punch has every grid. */
static frStatus fr_modes_import(const frModesCli *r, const fbFeModel *fe, fbModal **m,
                                frError *err) {
  fbError fe_err;
  if (fb_punch_load(r->punch, 0.5, m, &fe_err) != FB_OK) return fr_error_from_fb(err, &fe_err);
  if (fb_modal_attach_model(*m, fe, 1, &fe_err) == FB_OK) return FR_OK;
  fr_log(FR_LOG_WARNING, "modes: %s; shapes kept as punched", fe_err.msg);
  if (fb_modal_attach_model(*m, fe, 0, &fe_err) != FB_OK) return fr_error_from_fb(err, &fe_err);
  return FR_OK;
}

/* --vehicle: the nodes the vehicle couples or measures at (fr_vehicle_model_body_nodes),
 * its body model this deck; its body.mounts the interface unless --interface is given. */
static frStatus fr_modes_vehicle_nodes(frModesCli *r, const fbFeModel *fe, frError *err) {
  frStatus st = fr_body_cli_vehicle("modes", r->vehicle, &r->body, fe, r->nodes, &r->nnodes, err);
  if (st == FR_OK && (r->cb || r->residual) && !r->nifc) {
    memcpy(r->ifc, r->nodes, FR_MOUNT_COUNT * sizeof *r->ifc); /* body.mounts come first */
    r->nifc = FR_MOUNT_COUNT;
  }
  return st;
}

/* The options against the loaded body, before any work: node ids are grids, the mode count
 * fits the DOFs. */
static frStatus fr_modes_check(frModesCli *r, const fbFeModel *fe, int given, int nd_from_deck,
                               frError *err) {
  frStatus st = r->vehicle ? fr_modes_vehicle_nodes(r, fe, err) : FR_OK;
  if (st == FR_OK)
    st = fr_body_cli_check_ids("modes", "--nodes", &r->body, fe, r->nodes, r->nnodes, err);
  if (st == FR_OK)
    st = fr_body_cli_check_ids("modes", "--interface", &r->body, fe, r->ifc, r->nifc, err);
  if (st != FR_OK) return st;
  const char *opt = r->cb ? "--method cb" : "--residual-vector";
  if ((r->cb || r->residual) && !r->nifc) /* the strut mounts, by the deck's numbering */
    r->nifc = fr_body_cli_deck_mounts("modes", opt, fe, r->ifc);
  if ((r->cb || r->residual) && !r->nifc)
    return fr_error_set(err, FR_ERR_USAGE,
                        "modes: %s needs --interface or --vehicle (the strut mounts: %s has no "
                        "nodes 9001-9004)",
                        opt, r->body.path);
  const char *what = given          ? "--modes"
                     : nd_from_deck ? "EIGRL ND of the case control's METHOD"
                     : r->cb        ? "--modes (default 40)"
                                    : "--modes (default 20)";
  if (!r->punch)
    st = fr_body_cli_check_modes("modes", what, &r->body, fe, r->nmodes,
                                 r->cb || r->body.constrained ? 0 : 6, r->ifc, r->cb ? r->nifc : 0,
                                 err);
  return st;
}

/* Punched modes: the rigid-body count of the body (6 free-free, 0 constrained), every
 * --nodes id punched, and (with every grid punched) orthogonal in the deck's M and K. */
static frStatus fr_modes_import_check(const frModesCli *r, const fbModal *m, frError *err) {
  size_t want = r->body.constrained ? 0 : 6;
  if (m->nrigid != want)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: expected %zu rigid-body modes (below 0.5 Hz) for the %s body, found "
                        "%zu",
                        r->punch, want, want ? "free-free" : "constrained", m->nrigid);
  for (size_t k = 0; k < r->nnodes; k++)
    if (fb_modal_node_index(m, r->nodes[k]) < 0)
      return fr_error_set(err, FR_ERR_USAGE, "modes: --nodes: node %d is not in %s", r->nodes[k],
                          r->punch);
  if (m->ortho_mass > FR_MODES_PUNCH_ORTHO || m->ortho_stiff > FR_MODES_PUNCH_ORTHO)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: expected the modes of %s (orthogonality residuals at most %.0e), "
                        "found max |Phi'M Phi - I| = %.2e, max |Phi'K Phi - W^2|/max W^2 = %.2e",
                        r->punch, r->body.path, FR_MODES_PUNCH_ORTHO, m->ortho_mass,
                        m->ortho_stiff);
  return FR_OK;
}

/* K and M in Matrix Market into the folder dir. */
static frStatus fr_modes_export(const char *dir, const fbFeModel *fe, frError *err) {
  char kp[4096], mp[4096];
  frStatus st = fr_mkdir_p(dir, err);
  if (st == FR_OK) st = fr_path_join(kp, sizeof kp, dir, "K.mtx", err);
  if (st == FR_OK) st = fr_path_join(mp, sizeof mp, dir, "M.mtx", err);
  fbError fe_err;
  if (st == FR_OK && fb_fe_write_mtx(fe, kp, mp, &fe_err) != FB_OK)
    st = fr_error_from_fb(err, &fe_err);
  return st;
}

/* The command's own output files (a rerun removes those it does not write again). */
static const char *const fr_modes_outputs[] = {"modes.csv", "body.fbm", "modes.pch", NULL};

/* Write every output into dir (the staging folder). */
static frStatus fr_modes_write(const char *dir, const frModesCli *r, const fbFeModel *fe,
                               const fbModal *m, frError *err) {
  frStatus st = fr_modes_csv(dir, m, err);
  if (st == FR_OK) st = fr_modes_fbm(dir, r, m, err);
  if (st == FR_OK && r->vtk) st = fr_modes_vtk(r->vtk, fe, m, err);
  if (st == FR_OK && r->write_punch) {
    char path[4096];
    fbError fe_err;
    st = fr_path_join(path, sizeof path, dir, "modes.pch", err);
    if (st == FR_OK && fb_punch_write_model(path, m, fe, &fe_err) != FB_OK)
      st = fr_error_from_fb(err, &fe_err);
  }
  return st;
}

static int fr_modes_main(int argc, char **argv, const frCli *cli) {
  frModesCli r;
  memset(&r, 0, sizeof r);
  int rc = fr_modes_args(argc, argv, &r);
  if (rc >= 0) return rc;
  frError err;
  fr_error_clear(&err);
  fbBdfDeck *deck = NULL;
  fbFeModel *fe = NULL;
  fbModal *m = NULL;
  double cutoff = 0;
  frProgress pg;
  fr_progress_start(&pg, cli, "modes");
  frStatus st = fr_body_cli_load(&r.body, &deck, &fe, &err);
  int nd_from_deck = 0, given = r.nmodes > 0;
  for (size_t k = 0; st == FR_OK && !r.nmodes && !r.cb && k < deck->neigrl; k++)
    if (deck->eigrls[k].sid == deck->case_method && deck->eigrls[k].nd > 0) {
      r.nmodes = (size_t)deck->eigrls[k].nd; /* the case control's METHOD = EIGRL ND */
      nd_from_deck = 1;
    }
  if (!r.nmodes) r.nmodes = r.cb ? 40 : 20;
  if (st == FR_OK) st = fr_modes_check(&r, fe, given, nd_from_deck, &err);
  /* under mpirun every rank solves, rank 0 writes */
  int writer = fb_parallel_rank() == 0;
  if (st == FR_OK && r.export_mtx && writer) st = fr_modes_export(r.export_mtx, fe, &err);
  /* the output folder made and tested before the solve; the files go to its staging folder
     and appear together, or not at all */
  frOutStage stage;
  int staged = st == FR_OK && writer && (st = fr_cli_stage_begin(&stage, r.out, &err)) == FR_OK;
  fr_progress_update(&pg, 0.2);
  if (st == FR_OK)
    st = r.punch ? fr_modes_import(&r, fe, &m, &err) : fr_modes_solve(&r, fe, &m, &cutoff, &err);
  if (st == FR_OK && r.punch) st = fr_modes_import_check(&r, m, &err);
  fr_progress_update(&pg, 0.8);
  if (st == FR_OK) st = fr_modes_describe(fe, m, &err); /* every node, before the file's cut */
  if (st == FR_OK && staged) st = fr_modes_write(stage.stage, &r, fe, m, &err);
  if (st == FR_OK && staged)
    st = fr_cli_stage_publish(&stage, fr_modes_outputs, &err);
  else if (staged)
    fr_cli_stage_abort(&stage);
  fr_progress_end(&pg);
  if (st == FR_OK && !cli->quiet && writer) fr_modes_print(&r, deck, fe, m, cutoff);
  fb_modal_free(m);
  fb_fe_free(fe);
  fb_bdf_free(deck);
  return st == FR_OK ? 0 : fr_cli_fail(&err);
}

const frCommand fr_cmd_modes = {"modes",
                                "normal modes of a flexible body (free-free or "
                                "Craig-Bampton), modal file, VTK shapes",
                                fr_modes_help, fr_modes_main};
