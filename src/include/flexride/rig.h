/* The four-poster rig: a scenario with a rig: section runs the vehicle at rest on four
 * posts (a plate under each tire, its height prescribed: sine sweep, sine dwell, random or a
 * drive file; phased heave, roll, pitch or warp), from its static equilibrium; the record as
 * a run's, and the H1 transmissibility from each post to each measurement point. */
#ifndef FLEXRIDE_RIG_H
#define FLEXRIDE_RIG_H

#include "flexride/run.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FR_RIG_POSTS 4 /* FL, FR, RL, RR */
/* rig.phasing: the posts' signs (FL, FR, RL, RR) on the one input signal */
typedef enum frRigPhasing {
  FR_RIG_HEAVE, /* + + + + */
  FR_RIG_ROLL,  /* + - + - */
  FR_RIG_PITCH, /* + + - - */
  FR_RIG_WARP   /* + - - + */
} frRigPhasing;

/* 1 if the case's scenario has a rig: section (a case for fr_rig_go, not fr_run_go). */
int fr_case_rig(const frCase *c);
/* The rig run of a case with a rig: section: the settle to static equilibrium, then every
 * step with each post at its drive (progress as fr_run_go's). */
frStatus fr_rig_go(frRun *r, frRunProgress progress, void *user, frError *err);
/* The H1 estimate of the finished record (before fr_run_results takes it) into
 * out_dir/transmissibility.csv: per measurement
 * point (its vertical acceleration) and post, |H|, phase [deg] and coherence over f, H the
 * point's acceleration over the post's (the displacement transmissibility). */
frStatus fr_rig_write(const frRun *r, const char *out_dir, frError *err);

#ifdef __cplusplus
}
#endif
#endif
