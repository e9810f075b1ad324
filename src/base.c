/* flexride base: status strings and exit codes, errors, the log handler, version checks. */
#include "flexride/flexride.h"

#include <jansson.h>
#include <libfyaml.h>
#include <ode/ode.h>
#include <stdarg.h>
#include <stdio.h>
#include <sundials/sundials_version.h>
#include <time.h>

static const char *const fr_status_msgs[] = {
#define FR_X_MSG(name, code, msg) msg,
    FR_STATUS_LIST(FR_X_MSG)
#undef FR_X_MSG
};
static const int fr_status_codes[] = {
#define FR_X_CODE(name, code, msg) code,
    FR_STATUS_LIST(FR_X_CODE)
#undef FR_X_CODE
};

const char *fr_status_str(frStatus s) {
  if ((int)s < 0 || s >= FR_STATUS_COUNT) return "unknown status";
  return fr_status_msgs[s];
}

int fr_status_exit_code(frStatus s) {
  if ((int)s < 0 || s >= FR_STATUS_COUNT) return 1;
  return fr_status_codes[s];
}

frStatus fr_error_set(frError *err, frStatus status, const char *fmt, ...) {
  if (err) {
    va_list ap;
    va_start(ap, fmt);
    err->status = status;
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
  }
  return status;
}

void fr_error_clear(frError *err) {
  if (err) {
    err->status = FR_OK;
    err->msg[0] = '\0';
  }
}

frStatus fr_error_from_fb(frError *err, const fbError *fb) {
  static const frStatus map[FB_STATUS_COUNT] = {
      [FB_OK] = FR_OK,
      [FB_ERR_INPUT] = FR_ERR_INPUT,
      [FB_ERR_IO] = FR_ERR_IO,
      [FB_ERR_NOMEM] = FR_ERR_NOMEM,
      [FB_ERR_NUMERIC] = FR_ERR_NUMERIC,
      [FB_ERR_SOLVER] = FR_ERR_SOLVER,
      [FB_ERR_INTERNAL] = FR_ERR_INTERNAL,
  };
  frStatus s =
      (fb->status >= 0 && fb->status < FB_STATUS_COUNT) ? map[fb->status] : FR_ERR_INTERNAL;
  if (err) {
    err->status = s;
    snprintf(err->msg, sizeof err->msg, "%s", fb->msg);
  }
  return s;
}

/* Process configuration set once by the host, not run state. */
static frLogHandler fr_log_handler = NULL;
static void *fr_log_user = NULL;

static void fr_log_from_fb(fbLogLevel level, const char *msg, void *user) {
  (void)user;
  if (fr_log_handler) fr_log_handler((frLogLevel)level, msg, fr_log_user);
}

void fr_log_set_handler(frLogHandler handler, void *user) {
  fr_log_handler = handler;
  fr_log_user = user;
  fb_log_set_handler(handler ? fr_log_from_fb : NULL, NULL);
}

void fr_log(frLogLevel level, const char *fmt, ...) {
  if (!fr_log_handler) return;
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  fr_log_handler(level, buf, fr_log_user);
}

const char *fr_version(void) { return FLEXRIDE_VERSION_STRING; }

frStatus fr_check_ode(frError *err) {
  if (!dCheckConfiguration("ODE_double_precision") || sizeof(dReal) != sizeof(double))
    return fr_error_set(err, FR_ERR_ODE, "the ODE library in use is not double precision");
  return FR_OK;
}

void fr_library_versions(char *buf, size_t size) {
  char sund[64] = "";
  SUNDIALSGetVersion(sund, (int)sizeof sund);
  snprintf(buf, size, "flexride=%s ode=%s sundials=%s libfyaml=%s jansson=%s",
           FLEXRIDE_VERSION_STRING, FLEXRIDE_ODE_VERSION, sund, fy_library_version(),
           JANSSON_VERSION);
}

double fr_clock_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
