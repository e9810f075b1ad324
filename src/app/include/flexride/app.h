/* flexride_app: what the command line adds to the plugin library. The host operations of the
 * library (flexride/run.h frHostOps) as the command line fills them: threads (pthreads), the
 * deck bodies' modes cached on disk ($FLEXRIDE_CACHE, else $XDG_CACHE_HOME/flexride, else
 * ~/.cache/flexride) and PNG plots by gnuplot; and the writers of the commands' files. */
#ifndef FLEXRIDE_APP_H
#define FLEXRIDE_APP_H

#include "flexride/kc.h"
#include "flexride/output.h"
#include "flexride/run.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The command line's host operations (static, shared by every caller). */
const frHostOps *fr_app_host(void);
/* fr_case_load with fr_app_host(). */
frStatus fr_app_case_load(const char *scenario_path, const char *const *overrides, frCase **out,
                          frError *err);
/* kc.csv, summary.json and (plots) the PNG rig report into dir (made if needed). */
frStatus fr_kc_write(const frKcResult *r, const char *dir, int plots, frError *err);

#ifdef __cplusplus
}
#endif
#endif
