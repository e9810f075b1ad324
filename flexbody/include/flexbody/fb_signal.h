/* flexbody signal helpers shared by the library and the flexride metrics: the paper's RMSI
 * (running RMS over a centred window, its Eq. 10). One implementation for the whole program. */
#ifndef FLEXBODY_FB_SIGNAL_H
#define FLEXBODY_FB_SIGNAL_H

#include <stddef.h>

#include "flexbody/fb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* RMSI (paper Eq. 10): RMSI(t) = [(1/dT) integral_{t-dT/2}^{t+dT/2} a^2]^(1/2) of the
 * samples a[k * stride] (k < n) at fs [Hz], window dT = window_s [s], into rmsi[n]
 * (contiguous). a^2 is interpolated between samples by cubic Hermite pieces; near the record
 * ends the window is cut to the part inside [0, (n-1)/fs]. FB_ERR_INPUT for fs or window not
 * > 0 or n < 2, FB_ERR_NOMEM. */
fbStatus fb_rmsi(const double *a, size_t n, size_t stride, double fs, double window_s, double *rmsi,
                 fbError *err);

/* Peak and mean of an RMSI series rmsi[n] (from fb_rmsi at fs, window_s) over the samples whose
 * whole window lies inside the record (t from dT/2 to T - dT/2), so that the cut windows at the
 * record ends do not bias them (a steady sine gives its RMS); over all samples when cut_ends is
 * 1 or the record is shorter than one window. Returns the number of samples used. */
size_t fb_rmsi_stats(const double *rmsi, size_t n, double fs, double window_s, int cut_ends,
                     double *peak, double *mean);

#ifdef __cplusplus
}
#endif
#endif
