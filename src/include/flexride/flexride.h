/* flexride public API: status codes, errors, logging and version. Every other public header
 * of the plugin includes this one. The library never prints or exits: it reports through
 * frError records and a replaceable log handler. */
#ifndef FLEXRIDE_FLEXRIDE_H
#define FLEXRIDE_FLEXRIDE_H

#include <stddef.h>

#include "flexbody/fb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FLEXRIDE_VERSION_MAJOR 0
#define FLEXRIDE_VERSION_MINOR 1
#define FLEXRIDE_VERSION_PATCH 0
#define FLEXRIDE_VERSION_STRING "0.1.0"

/* Gravity of every run, K&C rig and static solve, along -z [m/s^2]: the 9.81 the bundled
 * results are computed with (standard gravity is 9.80665); a host that builds the vehicle
 * into its own world sets the same to get the same results. */
#define FR_GRAVITY 9.81

/* Status codes, one list (X-macro): name, process exit code, message.
 * Exit codes: 0 ok, 1 the run failed (numerics, solver, I/O), 2 bad input or usage. */
#define FR_STATUS_LIST(X)                                                                          \
  X(FR_OK, 0, "ok")                                                                                \
  X(FR_ERR_INPUT, 2, "bad input")                                                                  \
  X(FR_ERR_USAGE, 2, "bad command-line usage")                                                     \
  X(FR_ERR_IO, 1, "file could not be read or written")                                             \
  X(FR_ERR_NOMEM, 1, "out of memory")                                                              \
  X(FR_ERR_NUMERIC, 1, "numerical failure")                                                        \
  X(FR_ERR_DIVERGED, 1, "simulation diverged")                                                     \
  X(FR_ERR_SOLVER, 1, "solver failure")                                                            \
  X(FR_ERR_ODE, 1, "ODE configuration error")                                                      \
  X(FR_ERR_INTERNAL, 1, "internal error")

typedef enum frStatus {
#define FR_X_ENUM(name, code, msg) name,
  FR_STATUS_LIST(FR_X_ENUM)
#undef FR_X_ENUM
      FR_STATUS_COUNT
} frStatus;

const char *fr_status_str(frStatus s);
/* The process exit code for a status (0, 1 or 2). */
int fr_status_exit_code(frStatus s);

/* An error: status and a message naming file:line:col and key, or element and time. */
typedef struct frError {
  frStatus status; /* FR_OK when no error */
  char msg[1024];  /* human-readable message, '\0'-terminated */
} frError;

frStatus fr_error_set(frError *err, frStatus status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
void fr_error_clear(frError *err);
/* Copy a flexbody error into a flexride error, mapping the status; returns the new status. */
frStatus fr_error_from_fb(frError *err, const fbError *fb);

/* Log levels and a replaceable log handler (default: discard). Setting the flexride handler
 * also routes flexbody's log through it. */
typedef enum frLogLevel { FR_LOG_DEBUG, FR_LOG_INFO, FR_LOG_WARNING, FR_LOG_ERROR } frLogLevel;
typedef void (*frLogHandler)(frLogLevel level, const char *msg, void *user);
void fr_log_set_handler(frLogHandler handler, void *user);
void fr_log(frLogLevel level, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Library version string, and a check that the ODE linked at run time is double precision
 * (FR_ERR_ODE otherwise). Call once before building anything on ODE. */
const char *fr_version(void);
/* The monotonic clock [s] (CLOCK_MONOTONIC), for timings. */
double fr_clock_seconds(void);
frStatus fr_check_ode(frError *err);
/* Versions of the libraries flexride was built with and runs on, for reports: writes
 * "ode=…, sundials=…, …" into buf. */
void fr_library_versions(char *buf, size_t size);

#ifdef __cplusplus
}
#endif
#endif
