#!/usr/bin/python3
"""SciPy curve_fit timings on the data files written by fitting_bench.

Usage: /usr/bin/python3 bench/scipy_curve_fit.py DIR
DIR holds quadratic_<n>.csv and exp-decay_<n>.csv (header "x,y"). Prints one
line per file: "<model> <n> <s per fit, analytic jac> <s per fit, default
finite differences> <p...>". Uses Debian's python3-scipy (curve_fit, method
'lm' = MINPACK). SciPy gets the plain p0 below (curve_fit has no automatic
starting values).
"""
import glob
import os
import sys
import time

import numpy as np
from scipy.optimize import curve_fit


def quadratic(x, p1, p2, p3):
    return (p1 * x + p2) * x + p3


def quadratic_jac(x, p1, p2, p3):
    return np.stack([x * x, x, np.ones_like(x)], axis=1)


def exp_decay(x, a0, a1, a2):
    return a0 * np.exp(-x / a1) + a2


def exp_decay_jac(x, a0, a1, a2):
    e = np.exp(-x / a1)
    return np.stack([e, a0 * e * x / (a1 * a1), np.ones_like(x)], axis=1)


MODELS = {
    "quadratic": (quadratic, quadratic_jac, [0.0, 0.0, 1.0]),
    "exp-decay": (exp_decay, exp_decay_jac, [100.0, 1.0, 0.0]),
}


def main():
    directory = sys.argv[1]
    for path in sorted(glob.glob(os.path.join(directory, "*.csv"))):
        name = os.path.basename(path)[:-4]
        model, n = name.rsplit("_", 1)
        f, jac, p0 = MODELS[model]
        data = np.loadtxt(path, delimiter=",", skiprows=1)
        x, y = data[:, 0].copy(), data[:, 1].copy()
        p, _ = curve_fit(f, x, y, p0=p0, jac=jac)  # warm-up
        reps = max(3, min(200, int(2e6 / len(x))))
        times = []
        for _ in range(reps):
            t = time.process_time()
            p, cov = curve_fit(f, x, y, p0=p0, jac=jac)
            times.append(time.process_time() - t)
        times_fd = []
        for _ in range(reps):
            t = time.process_time()
            curve_fit(f, x, y, p0=p0)
            times_fd.append(time.process_time() - t)
        print(model, len(x), float(np.median(times)), float(np.median(times_fd)), *p)


if __name__ == "__main__":
    main()
