#!/usr/bin/env python3
"""The regular-waves-flume's loss of height along the flume beyond the linear transient
(docs/validation.md, "Where the flume's height goes, term by term").

    python3 docs/scripts/flume_loss.py [--depth D] [--gauges NAME=X,...] RUN_DIR [RUN_DIR ...]

RUN_DIR is the output folder of `sph run cases/regular-waves-flume.ron --set time.end=14 ...`.
For each window it prints the least-squares slope of ln(H_sph / H_linear) against x, in % per
metre (positive: the SPH wave loses height along the flume), where H is the first-harmonic
height (twice the amplitude of eta's Fourier component at the paddle's period) and H_linear is
linear theory's for the run's own paddle motion (bodies.csv, paddle_x): each Fourier component
of the stroke carried to the gauge with Biesel's piston transfer H/S = 4 sinh^2 kd /
(2kd + sinh 2kd) and the dispersion relation w^2 = g k tanh kd, the evanescent modes left out.
`--depth` (m, default the case file's 0.5) and `--gauges` (default the case file's eight
gauges g05L-g35L) serve runs of the flume changed with `--set` (a deeper flume, other gauges).
Needs numpy.
"""
import csv
import math
import sys

import numpy as np

G, DEPTH, PERIOD, XP = 9.81, 0.5, 1.2, 0.2
GAUGES = {"g05L": 1.224, "g1L": 2.248, "g15L": 3.272, "g175L": 3.785,
          "g2L": 4.297, "g25L": 5.321, "g3L": 6.345, "g35L": 7.369}
WINDOWS = [(9.78, 12.18), (9.2, 14.0), (11.6, 14.0)]


def first_harmonic_height(t, eta, t0, t1):
    m = (t >= t0) & (t < t1)
    ts, e = t[m], eta[m] - eta[m].mean()
    w = 2 * math.pi / PERIOD
    return 4 / len(ts) * math.hypot((e * np.cos(w * ts)).sum(), (e * np.sin(w * ts)).sum())


def options(args):
    """Takes --depth and --gauges off the front of `args`; returns the run folders."""
    global DEPTH, GAUGES
    while args and args[0].startswith("--"):
        flag, value, args = args[0], args[1], args[2:]
        if flag == "--depth":
            DEPTH = float(value)
        elif flag == "--gauges":
            GAUGES = {n: float(x) for n, x in (g.split("=") for g in value.split(","))}
        else:
            sys.exit(f"unknown option {flag}")
    return args


def wavenumber(w):
    if w == 0:
        return 0.0
    k = max(w * w / G, w / math.sqrt(G * DEPTH))
    for _ in range(60):
        th = math.tanh(k * DEPTH)
        k -= (G * k * th - w * w) / (G * th + G * k * DEPTH * (1 - th * th))
    return k


def linear_gauges(run, dt=0.005, n=2**18):
    rows = list(csv.DictReader(open(f"{run}/bodies.csv")))
    t = np.array([float(r["t"]) for r in rows])
    x = np.array([float(r["paddle_x"]) for r in rows])
    tu = np.arange(0.0, t[-1], dt)
    stroke = np.zeros(n)
    stroke[: len(tu)] = np.interp(tu, t, x)
    f = np.fft.rfft(stroke)
    w = 2 * math.pi * np.fft.rfftfreq(n, dt)
    k = np.array([wavenumber(v) for v in w])
    kd = np.minimum(k * DEPTH, 30.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        transfer = np.where(k > 0, 4 * np.sinh(kd) ** 2 / (2 * kd + np.sinh(2 * kd)), 0.0)
    return tu, {g: np.fft.irfft(f * transfer * np.exp(-1j * k * (xg - XP)) * -1j, n)[: len(tu)]
                for g, xg in GAUGES.items()}


def main():
    for run in options(sys.argv[1:]):
        rows = list(csv.reader(open(f"{run}/gauges.csv")))
        head = rows[0]
        data = np.array([[float(v) if v not in ("", "nan", "NaN") else np.nan for v in r]
                         for r in rows[1:]])
        t = data[:, 0]
        tl, lin = linear_gauges(run)
        out = []
        for t0, t1 in WINDOWS:
            if t[-1] < t1 - 0.01:
                out.append("—")
                continue
            xs, ys = [], []
            for g, xg in GAUGES.items():
                h = first_harmonic_height(t, data[:, head.index(f"{g}_eta")], t0, t1)
                hl = first_harmonic_height(tl, lin[g], t0, t1)
                xs.append(xg)
                ys.append(math.log(h / hl))
            out.append(f"{-100 * np.polyfit(xs, ys, 1)[0]:.2f}")
        print(f"{run}: loss beyond the linear transient (% per metre) over "
              + ", ".join(f"[{a}, {b}]" for a, b in WINDOWS) + ": " + " / ".join(out))


if __name__ == "__main__":
    main()
