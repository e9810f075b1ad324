#!/usr/bin/env python3
"""The lowest modes of K x = lambda M x from the Matrix Market files flexride writes
(flexride modes BODY --export-mtx DIR: DIR/K.mtx, DIR/M.mtx), by scipy.sparse.linalg.eigsh in
shift-invert mode at the shift the project's solvers use (sigma = -(2 pi shift_hz)^2), for a
side-by-side check of frequencies and time. Prints 'time_s T' (the eigsh call: factor and
Lanczos) and 'freq_hz f1 f2 ...' (ascending; rigid-body modes as about 0).

usage: bench_modes_scipy.py DIR [--modes N] [--shift-hz S]
"""
import argparse
import math
import sys
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", help="folder with K.mtx and M.mtx")
    ap.add_argument("--modes", type=int, default=36, help="modes wanted, rigid ones included (36)")
    ap.add_argument("--shift-hz", type=float, default=10.0, help="spectral shift [Hz] (10)")
    a = ap.parse_args()
    try:
        import numpy as np
        import scipy.io
        import scipy.sparse.linalg as sla
    except ImportError as e:
        print(f"bench_modes_scipy: needs numpy and scipy ({e})", file=sys.stderr)
        return 2
    K = scipy.io.mmread(f"{a.dir}/K.mtx").tocsc()
    M = scipy.io.mmread(f"{a.dir}/M.mtx").tocsc()
    sigma = -(2.0 * math.pi * a.shift_hz) ** 2
    t0 = time.perf_counter()
    w, _ = sla.eigsh(K, k=a.modes, M=M, sigma=sigma, which="LM", tol=1e-12)
    t = time.perf_counter() - t0
    f = np.sqrt(np.clip(np.sort(w), 0.0, None)) / (2.0 * math.pi)
    print(f"scipy eigsh: {K.shape[0]} DOF, {a.modes} modes, shift-invert at {sigma:.6g}")
    print(f"time_s {t:.6f}")
    print("freq_hz " + " ".join(f"{x:.17g}" for x in f))
    return 0


if __name__ == "__main__":
    sys.exit(main())
