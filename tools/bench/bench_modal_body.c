/* bench_modal_body: microseconds per step of the modal body's two integrators on the sedan body
 * (vehicles/sedan_body.bdf): 20 free-free elastic modes plus the residual modes of the four
 * strut-top mounts (9001-9004), each held by a 6-DOF top-mount bushing (4 MN/m, 2 kN s/m),
 * outputs at the four seat and steering nodes, h = 0.25 ms, strut tops moving on smooth curves.
 * Prints the median of several runs per integrator, the one-off time of the exact method's
 * transition matrices and how far CVODE lies from the exact result; then the exact method on
 * demand (what the vehicle runs: q, q' and the attachments' motion each step), with the dense
 * H and in the eigen-coordinates, and how far the two lie apart.
 * usage: bench_modal_body [runs] [deck] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench.h"
#include "flexbody/bdf.h"
#include "flexbody/fb_math.h"
#include "flexbody/fe.h"
#include "flexbody/frf.h"
#include "flexbody/modal_body.h"
#include "flexbody/modes.h"

#define H 2.5e-4
#define NSTEP_EXACT 8000 /* 2 s */
#define NSTEP_CVODE 200  /* 0.05 s */

static const int mounts[4] = {9001, 9002, 9003, 9004};
static const int outputs[4] = {9101, 9102, 9103, 9104};

/* 20 elastic modes of the deck and the residual modes of the four mounts. */
static fbModal *sedan_modes(const char *path, fbError *err) {
  fbBdfDeck *d = NULL;
  fbFeModel *fe = NULL;
  fbModal *m = NULL, *mr = NULL;
  if (fb_bdf_load(path, &d, err) || fb_fe_build(d, NULL, &fe, err)) goto done;
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = 20;
  if (fb_modes_solve(fe, &o, &m, err)) goto done;
  fbFrfPoint pts[24];
  for (int k = 0; k < 24; k++)
    pts[k] = (fbFrfPoint){mounts[k / 6], k % 6};
  fb_modal_residual_modes(fe, m, pts, 24, 1, &mr, NULL, err);
done:
  fb_modal_free(m);
  fb_fe_free(fe);
  fb_bdf_free(d);
  return mr;
}

/* Other ends of step i at its start (e = 0) or end (e = 1). */
static void input(int i, int e, double *r, double *v) {
  double t = (i + e) * H;
  for (int c = 0; c < 24; c++) {
    double om = FB_TWO_PI * (2.0 + 1.5 * c), amp = c % 6 < 3 ? 2e-3 : 2e-4;
    r[c] = amp * sin(om * t + c);
    v[c] = amp * om * cos(om * t + c);
  }
}

/* od: 0 every output each step, 1 on demand with the dense H, 2 on demand in blocks. */
static fbModalBody *make_od(const fbModal *m, fbModalBodyMethod method, int od, fbError *err) {
  fbModalAttach a[4];
  memset(a, 0, sizeof a);
  for (int k = 0; k < 4; k++) {
    a[k].node = mounts[k];
    for (int i = 0; i < 6; i++) {
      a[k].K[i][i] = i < 3 ? 4e6 : 2e3;
      a[k].C[i][i] = i < 3 ? 2e3 : 1.0;
    }
  }
  fbModalBodyOptions o = fb_modal_body_options_default();
  o.damping = FB_MODAL_BODY_ZETA_DEFAULT;
  o.attach = a;
  o.nattach = 4;
  o.output_ids = outputs;
  o.noutput = 4;
  o.method = method;
  o.on_demand = od > 0, o.dense_step = od == 1;
  fbModalBody *b = NULL;
  fb_modal_body_make(m, &o, &b, err);
  return b;
}

static fbModalBody *make(const fbModal *m, fbModalBodyMethod method, fbError *err) {
  return make_od(m, method, 0, err);
}

/* The on-demand step (od 1 dense, 2 blocks; 0: the inputs alone) with the attachments' motion
 * read each step: the median seconds per step over runs, less the inputs' own time (od > 0);
 * the attachments' motion at the end into u (48). */
static double run_od(const fbModal *m, int od, int runs, double *u, fbError *err) {
  double r0[24], v0[24], r1[24], v1[24], t[100], t_in = od ? run_od(m, 0, runs, u, err) : 0.0;
  for (int r = 0; r < runs; r++) {
    if (!od) {
      double t0 = fr_now();
      for (int i = 1; i < NSTEP_EXACT; i++)
        input(i, 0, r0, v0), input(i, 1, r1, v1), u[i % 48] = r0[0] + v1[0];
      t[r] = (fr_now() - t0) / (NSTEP_EXACT - 1);
      continue;
    }
    fbModalBody *b = make_od(m, FB_MODAL_BODY_EXACT, od, err);
    fbModalBodyInput in = {r0, v0, r1, v1, NULL, NULL};
    input(0, 0, r0, v0), input(0, 1, r1, v1);
    if (!b || fb_modal_body_step(b, 0, H, &in, err)) return -1; /* builds the matrices */
    double t0 = fr_now();
    for (int i = 1; i < NSTEP_EXACT; i++) {
      input(i, 0, r0, v0), input(i, 1, r1, v1);
      if (fb_modal_body_step(b, i * H, H, &in, err)) return -1;
      fb_modal_body_attach_motion(b, u, u + 24);
    }
    t[r] = (fr_now() - t0) / (NSTEP_EXACT - 1);
    fb_modal_body_free(b);
  }
  qsort(t, (size_t)runs, sizeof *t, fr_cmp);
  return t[runs / 2] - t_in;
}

/* The on-demand rows of the report. */
static int report_od(const fbModal *m, int runs, fbError *err) {
  double ud[48], ub[48], dd = 0, sd = 0, cond = 0;
  double td = run_od(m, 1, runs, ud, err), tb = td < 0 ? -1 : run_od(m, 2, runs, ub, err);
  if (tb < 0) return fprintf(stderr, "bench_modal_body: %s\n", err->msg), 1;
  fbModalBody *b = make_od(m, FB_MODAL_BODY_EXACT, 2, err);
  size_t nb = 0;
  int blocks = b && fb_modal_body_step_blocks(b, &nb, &cond, NULL);
  fb_modal_body_free(b);
  for (int c = 0; c < 48; c++)
    dd = fmax(dd, fabs(ud[c] - ub[c])), sd = fmax(sd, fabs(ud[c]));
  printf("on demand, dense H:       %8.2f us/step (median of %d runs of %d steps)\n", 1e6 * td,
         runs, NSTEP_EXACT);
  printf("on demand, %s: %8.2f us/step (%zu blocks, cond(S) %.3g); attachments' motion "
         "%.3g of its largest apart from the dense H's\n",
         blocks ? "eigen-blocks" : "fallback H ", 1e6 * tb, nb, cond, sd > 0 ? dd / sd : 0.0);
  return 0;
}

/* Run nstep steps; the seconds per step, the final q into qout (nq). */
static double run(fbModalBody *b, int nstep, double *qout, fbError *err) {
  double r0[24], v0[24], r1[24], v1[24];
  if (fb_modal_body_set(b, 0, NULL, NULL, NULL, NULL, NULL, err)) return -1;
  double t0 = fr_now();
  for (int i = 0; i < nstep; i++) {
    input(i, 0, r0, v0);
    input(i, 1, r1, v1);
    fbModalBodyInput in = {r0, v0, r1, v1, NULL, NULL};
    if (fb_modal_body_step(b, i * H, H, &in, err)) return -1;
  }
  double dt = (fr_now() - t0) / nstep;
  memcpy(qout, fb_modal_body_q(b), fb_modal_body_nq(b) * sizeof *qout);
  return dt;
}

int main(int argc, char **argv) {
  int runs = argc > 1 ? atoi(argv[1]) : 5;
  if (runs < 1 || runs > 100) runs = 5;
  const char *path = argc > 2 ? argv[2] : FR_SOURCE_DIR "/vehicles/sedan_body.bdf";
  fbError err;
  double t0 = fr_now();
  fbModal *m = sedan_modes(path, &err);
  if (!m) return fprintf(stderr, "bench_modal_body: %s\n", err.msg), 1;
  double t_modes = fr_now() - t0;
  fbModalBody *be = make(m, FB_MODAL_BODY_EXACT, &err);
  fbModalBody *bc = be ? make(m, FB_MODAL_BODY_CVODE, &err) : NULL;
  if (!bc) return fprintf(stderr, "bench_modal_body: %s\n", err.msg), 1;
  size_t nq = fb_modal_body_nq(be);
  double *qe = calloc(nq, sizeof *qe), *qc = calloc(nq, sizeof *qc), te[100], tc[100], tp = 0;
  long cv_steps = 0;
  for (int r = 0; r < runs; r++) {
    fb_modal_body_free(be);
    be = make(m, FB_MODAL_BODY_EXACT, &err);
    double t1 = fr_now();
    fbModalBodyInput none = {0};
    if (!be || fb_modal_body_step(be, 0, H, &none, &err)) break; /* builds the matrices */
    tp = fr_now() - t1;
    te[r] = run(be, NSTEP_EXACT, qe, &err);
    tc[r] = run(bc, NSTEP_CVODE, qc, &err); /* from rest: CVODE's counts restart */
    cv_steps = fb_modal_body_cvode_steps(bc);
    if (te[r] < 0 || tc[r] < 0) return fprintf(stderr, "bench_modal_body: %s\n", err.msg), 1;
  }
  /* accuracy at the end of the CVODE run: the exact method over the same 800 steps */
  run(be, NSTEP_CVODE, qe, &err);
  double dq = 0, sq = 0;
  for (size_t k = 0; k < nq; k++)
    dq = fmax(dq, fabs(qe[k] - qc[k])), sq = fmax(sq, fabs(qe[k]));
  qsort(te, (size_t)runs, sizeof *te, fr_cmp);
  qsort(tc, (size_t)runs, sizeof *tc, fr_cmp);
  size_t nres = m->nresidual;
  printf("modal body: %s, %zu coordinates (20 elastic + %zu residual modes at 4 mounts, %.0f .. "
         "%.0f Hz), h = 0.25 ms; modes and residual modes %.2f s\n",
         path, nq, nres, m->freq_hz[m->nrigid], m->freq_hz[m->nrigid + m->nmode - 1], t_modes);
  printf("exact (first-order hold): %8.2f us/step (median of %d runs of %d steps); transition "
         "matrices once per h: %.1f ms\n",
         1e6 * te[runs / 2], runs, NSTEP_EXACT, 1e3 * tp);
  printf("CVODE BDF (rtol 1e-8):    %8.2f us/step (median of %d runs of %d steps), %.1f "
         "internal steps per step\n",
         1e6 * tc[runs / 2], runs, NSTEP_CVODE, (double)cv_steps / NSTEP_CVODE);
  printf("CVODE vs exact after %d steps: max |dq| %.3g of max |q| %.3g\n", NSTEP_CVODE, dq, sq);
  if (report_od(m, runs, &err)) return 1;
  free(qe), free(qc);
  fb_modal_body_free(be);
  fb_modal_body_free(bc);
  fb_modal_free(m);
  return 0;
}
