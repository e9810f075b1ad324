/* flexbody base: status strings, error records, log handler, checked allocation, bounded
 * whole-file reading, the single-thread BLAS setting that keeps LAPACK results
 * machine-independent. */
#include "flexbody/fb_base.h"

#include <errno.h>
#include <gnu/libc-version.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char *const fb_status_msgs[] = {
#define FB_X_MSG(name, msg) msg,
    FB_STATUS_LIST(FB_X_MSG)
#undef FB_X_MSG
};

const char *fb_status_str(fbStatus s) {
  if ((int)s < 0 || s >= FB_STATUS_COUNT) return "unknown status";
  return fb_status_msgs[s];
}

fbStatus fb_error_set(fbError *err, fbStatus status, const char *fmt, ...) {
  if (err) {
    va_list ap;
    va_start(ap, fmt);
    err->status = status;
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
  }
  return status;
}

void fb_error_clear(fbError *err) {
  if (err) {
    err->status = FB_OK;
    err->msg[0] = '\0';
  }
}

/* The log handler is process configuration set once by the host, not run state. */
static fbLogHandler fb_log_handler = NULL;
static void *fb_log_user = NULL;

void fb_log_set_handler(fbLogHandler handler, void *user) {
  fb_log_handler = handler;
  fb_log_user = user;
}

void fb_log(fbLogLevel level, const char *fmt, ...) {
  if (!fb_log_handler) return;
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  fb_log_handler(level, buf, fb_log_user);
}

void *fb_calloc(size_t n, size_t size, fbError *err) {
  void *p = calloc(n ? n : 1, size ? size : 1);
  if (!p) fb_error_set(err, FB_ERR_NOMEM, "out of memory allocating %zu x %zu bytes", n, size);
  return p;
}

/* Eigenvalues of a symmetric 3x3 matrix, ascending (the trigonometric closed form). */
static void fb_sym3_eig(const double A[3][3], double e[3]) {
  double p1 = A[0][1] * A[0][1] + A[0][2] * A[0][2] + A[1][2] * A[1][2];
  double q = (A[0][0] + A[1][1] + A[2][2]) / 3.0;
  double p2 = pow(A[0][0] - q, 2) + pow(A[1][1] - q, 2) + pow(A[2][2] - q, 2) + 2.0 * p1;
  double p = sqrt(p2 / 6.0);
  if (!(p > 0)) {
    e[0] = e[1] = e[2] = q;
    return;
  }
  double B[3][3];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      B[i][j] = (A[i][j] - (i == j ? q : 0.0)) / p;
  double r = (B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1]) -
              B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0]) +
              B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0])) /
             2.0;
  double phi = acos(r <= -1.0 ? -1.0 : r >= 1.0 ? 1.0 : r) / 3.0;
  e[2] = q + 2.0 * p * cos(phi);
  e[0] = q + 2.0 * p * cos(phi + 2.0943951023931954923);
  e[1] = 3.0 * q - e[0] - e[2];
}

const char *fb_inertia_check(const double I[3][3], double rel_tol) {
  double tr = I[0][0] + I[1][1] + I[2][2];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      if (!isfinite(I[i][j])) return "a finite inertia tensor";
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < i; j++)
      if (fabs(I[i][j] - I[j][i]) > 1e-9 * fabs(tr)) return "a symmetric inertia tensor";
  double e[3];
  fb_sym3_eig(I, e);
  double tol = rel_tol * fabs(tr);
  if (e[0] < -tol) return "principal moments of inertia >= 0";
  if (e[2] > e[0] + e[1] + tol)
    return "principal moments of inertia that satisfy the triangle inequality "
           "(each <= the sum of the other two)";
  return NULL;
}

static fbStatus fb_file_too_large(const char *path, size_t max, const char *what, double size,
                                  fbError *err) {
  double mib = (double)max / (1 << 20);
  if (size > 0)
    return fb_error_set(err, FB_ERR_INPUT, "%s: expected %s of at most %g MiB, found %.1f MiB",
                        path, what, mib, size / (1 << 20));
  return fb_error_set(err, FB_ERR_INPUT,
                      "%s: expected %s of at most %g MiB, found more (reading stopped there)", path,
                      what, mib);
}

char *fb_file_load(const char *path, size_t max, const char *what, size_t *len, fbError *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    fb_error_set(err, FB_ERR_INPUT, "%s: cannot open: %s", path, strerror(errno));
    return NULL;
  }
  struct stat st;
  if (fstat(fileno(fp), &st) == 0 && S_ISREG(st.st_mode) && (double)st.st_size > (double)max) {
    fclose(fp);
    fb_file_too_large(path, max, what, (double)st.st_size, err);
    return NULL;
  }
  size_t cap = 65536, n = 0;
  char *buf = malloc(cap);
  while (buf) { /* keep one byte for the NUL; stop once past max */
    n += fread(buf + n, 1, cap - n - 1, fp);
    if (n < cap - 1 || n > max) break;
    char *nb = realloc(buf, cap * 2);
    if (!nb) free(buf);
    buf = nb;
    cap *= 2;
  }
  int bad = ferror(fp), code = errno, over = buf && n > max;
  fclose(fp);
  if (!buf || bad || over) {
    free(buf);
    if (over)
      fb_file_too_large(path, max, what, 0, err);
    else if (bad)
      fb_error_set(err, FB_ERR_INPUT, "%s: cannot read: %s", path, strerror(code));
    else
      fb_error_set(err, FB_ERR_NOMEM, "%s: out of memory reading the file", path);
    return NULL;
  }
  buf[n] = '\0';
  *len = n;
  return buf;
}

void fb_assert_fail(const char *expr, const char *file, int line) {
  fprintf(stderr, "%s:%d: internal invariant failed: %s\n", file, line, expr);
  abort();
}

/* OpenBLAS's own entry point (cblas.h of OpenBLAS; a no-op in its serial build). */
extern void openblas_set_num_threads(int num_threads);

void fb_lapack_deterministic(void) { openblas_set_num_threads(1); }

/* OpenBLAS's names of the kernel it runs on this CPU and of its build (cblas.h of OpenBLAS). */
extern char *openblas_get_corename(void);
extern char *openblas_get_config(void);

void fb_numeric_platform(char *buf, size_t size) {
  /* glibc's libm picks its exp/log/pow/sin variants by the CPU's FMA and AVX2 */
  __builtin_cpu_init();
  snprintf(buf, size, "OpenBLAS %s (%s); glibc %s; fma %d avx2 %d", openblas_get_corename(),
           openblas_get_config(), gnu_get_libc_version(), __builtin_cpu_supports("fma") != 0,
           __builtin_cpu_supports("avx2") != 0);
}
