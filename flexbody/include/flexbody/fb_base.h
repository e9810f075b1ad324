/* flexbody base: status codes, the error record and the log hook shared by every flexbody
 * module. flexbody never prints or exits; callers read fbError or install a log handler. */
#ifndef FLEXBODY_FB_BASE_H
#define FLEXBODY_FB_BASE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Status codes, one list (X-macro): name, message. */
#define FB_STATUS_LIST(X)                                                                          \
  X(FB_OK, "ok")                                                                                   \
  X(FB_ERR_INPUT, "bad input")                                                                     \
  X(FB_ERR_IO, "file could not be read or written")                                                \
  X(FB_ERR_NOMEM, "out of memory")                                                                 \
  X(FB_ERR_NUMERIC, "numerical failure")                                                           \
  X(FB_ERR_SOLVER, "solver failure")                                                               \
  X(FB_ERR_INTERNAL, "internal error")

typedef enum fbStatus {
#define FB_X_ENUM(name, msg) name,
  FB_STATUS_LIST(FB_X_ENUM)
#undef FB_X_ENUM
      FB_STATUS_COUNT
} fbStatus;

/* The static message of a status code. */
const char *fb_status_str(fbStatus s);

/* An error: the status and a message naming where (file:line:col, element, time) and what. */
typedef struct fbError {
  fbStatus status; /* FB_OK when no error */
  char msg[1024];  /* human-readable message, '\0'-terminated */
} fbError;

/* Set err (if not NULL) to status with a printf-style message; returns status. */
fbStatus fb_error_set(fbError *err, fbStatus status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Clear err to FB_OK. */
void fb_error_clear(fbError *err);

/* Log levels and a replaceable log handler (default: discard). */
typedef enum fbLogLevel { FB_LOG_DEBUG, FB_LOG_INFO, FB_LOG_WARNING, FB_LOG_ERROR } fbLogLevel;
typedef void (*fbLogHandler)(fbLogLevel level, const char *msg, void *user);
void fb_log_set_handler(fbLogHandler handler, void *user);
void fb_log(fbLogLevel level, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Whether an inertia tensor [kg m^2] (3x3, about the centre of mass) is that of a real body:
 * finite and symmetric (to 1e-9 of its trace), principal moments >= 0 and each no larger than
 * the sum of the other two (the triangle inequality), both to rel_tol of the trace. Returns
 * NULL if so, else a static phrase saying what is broken. */
const char *fb_inertia_check(const double inertia[3][3], double rel_tol);

/* Checked allocation helpers: NULL on failure, sets err to FB_ERR_NOMEM. */
void *fb_calloc(size_t n, size_t size, fbError *err);

/* Largest input files read [bytes]: a NASTRAN deck (and each INCLUDE), a modal file (.fbm),
 * a punch file. */
#define FB_READ_MAX_DECK ((size_t)256 << 20)
#define FB_READ_MAX_MODAL ((size_t)512 << 20)
/* Read the whole file at path into a new NUL-terminated buffer (*len bytes before the NUL,
 * NUL bytes of the file kept; the caller frees it). A file of more than max bytes is refused
 * before it is read (or when reading passes max, for a pipe or device) with FB_ERR_INPUT
 * "PATH: expected WHAT of at most N MiB, found ..."; one that cannot be opened or read is
 * FB_ERR_IO. */
char *fb_file_load(const char *path, size_t max, const char *what, size_t *len, fbError *err);

/* Same input, same output on any machine: OpenBLAS's threaded kernels may split sums
 * differently with the thread count, so flexbody runs BLAS/LAPACK on one thread. Call before
 * an eigen solve or factorisation; cheap and idempotent (sets OpenBLAS to 1 thread). */
void fb_lapack_deterministic(void);
/* What else sets the last bits of a result on this machine, as text: the kernel OpenBLAS chose
 * for the CPU (or OPENBLAS_CORETYPE), its build, the C library's version and the CPU features
 * by which its libm picks a variant. A cache of computed results is keyed on it. */
void fb_numeric_platform(char *buf, size_t size);

/* Dense LU of the n x n row-major matrix A in place, with row pivots piv[n] (LAPACK dgetrf's
 * factors and pivots, written in plain C so that every CPU gives the same bits): 0, the
 * 1-based column of the first zero pivot (a singular matrix), or -1 for a NaN met. */
int fb_lu_factor(size_t n, double *A, int *piv);
/* Solve A x = b with the factors of fb_lu_factor, b[n] overwritten by x (dgetrs). */
void fb_lu_solve(size_t n, const double *A, const int *piv, double *b);

/* Assertion for broken internal invariants: on in release builds too. */
void fb_assert_fail(const char *expr, const char *file, int line);
#define FB_ASSERT(e) ((e) ? (void)0 : fb_assert_fail(#e, __FILE__, __LINE__))

#ifdef __cplusplus
}
#endif
#endif
