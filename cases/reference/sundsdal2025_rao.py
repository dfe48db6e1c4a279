#!/usr/bin/env python3
"""Heave and roll response of a floating 2D ship section in regular beam-sea waves.

Reference data for an SPH validation case, derived from the public experimental
data set of

    Sundsdal, K.R., Greco, M., Hanssen, F.-C. & Lugni, C. (2025), "An experimental
    investigation of drift forces and coupled-motion effects for a 2D ship
    cross-section in regular waves", Ocean Engineering.
    Data: github.com/KRSundsdal1/2D-ship-cross-section-in-regular-waves (CC0 1.0)

Usage
    python3 sundsdal2025_rao.py MIRROR [--outdir DIR] [--details FILE] [--check NAME ...]

MIRROR is a git clone of that repository (a bare mirror is fine: files are read
with `git show HEAD:<path>`, so no work tree is needed).  The two tables
sundsdal2025_rao_sway_fixed.csv (series 6: sway restricted, heave and roll free)
and sundsdal2025_rao_free.csv (series 3: sway, heave and roll free, soft sway
springs) are written to DIR (default: the directory of this script).  --details
writes one line per run with all intermediate numbers; --check prints, for the
named runs (e.g. 6061_1), a period-by-period envelope with the window marked.
Only python3 and numpy are needed.  All code here is written for this project.

Set-up (docs/experimental_setup.md of the data set): flume 13.63 m long, water
depth 1.0 m, flap wavemaker; model beam 0.40 m, draught 0.20 m, centred 7.0 m from
the wavemaker; wave probes WP_1, 2, 3, 4, 6 at 3.00, 4.95, 5.20, 5.50, 8.50 m
(WP_5 at 7.0 m was removed for the model tests).  Sampling 200 Hz.  File name
XPPH_Rep.csv: X series, PP period index (table below), H height index
(1: H = 0.024 m, 2: H = 0.04 m).  Each run has a linear ramp-up of 5 periods.

Method
1. Start of wave generation t0: the first-harmonic amplitude of WM_Position is
   tracked with one-period least-squares fits; the linear part of the ramp
   (20 % to 80 % of the steady stroke) is fitted with a straight line and
   extrapolated to zero amplitude.  (The ramp duration found this way is 4.8-5.0
   periods in every run, as documented.)
2. Steady-state window at the model (x = 7.0 m).  The READMEs' "reflection time"
   T_refl (12 m / c_g, deep-water c_g of the table) is a duration counted from
   the arrival of the wave at the model, not from t0: counted from t0 it would
   end before the ramp has even reached the model.  Hence
       t_arr  = t0 + 7.0 m / c_g               (wave front, group speed, at model)
       t_ramp = t_arr + 5 T                     (end of the ramp passes the model)
       t_end  = min(t_arr + T_refl, t0 + 21 m / c_g,fd, t_stop + 7.0 m / c_g)
   where the second bound is the return of the model-radiated wave after
   reflection at the wavemaker (7 + 7 + 7 m) with the finite-depth group speed
   (it only matters for the longest period, T = 1.516 s, h/lambda = 0.28, for
   which the deep-water c_g of the table is 11 % too slow), and the third the
   arrival of the end of the wave train (t_stop: the wavemaker stroke starts to
   decrease; the wavemaker runs only 19-31 s in the model tests; never binding).
   The analysis window is the last N whole periods before t_end, N = floor((t_end - t_ramp)/T - 3),
   i.e. at least three periods are left after the ramp for the start-up
   transient of the body to decay (heave and roll are lightly damped near their
   natural periods); N = 1 when less room is left (T >= 1.27 s).
   These time bounds were checked against the signals: the 50 % point of the
   ramp arrives at every probe at t0 + x/c_g + 2.5 T (calibration runs), and the
   wave reflected by the model and re-reflected by the wavemaker is seen at
   WP_1 at about t0 + 17 m/c_g (e.g. 6061_1), i.e. it reaches the model only
   after t_end.
3. Amplitudes.  In each whole period of the window a mean plus a sinusoid at
   the wave frequency omega (table value) is fitted by least squares; the
   first-harmonic amplitude is the average of these per-period amplitudes and
   the mean is the plain average of the signal over the window.  Nothing else
   (no trend, no filter) is removed.  Per-period fits are used because the
   camera motions (Sway/Heave/Roll) have a known timing error: their phase
   drifts against the accelerometers by up to 0.1 rad per period (a clock-rate
   error of up to about 2 %), which biases a single fit over many periods low by up
   to 5 %.  The single fit over the whole window is also computed and written
   to the details file.
   Quality: runs whose per-period heave or roll amplitudes scatter by more than
   20 % (std/mean) are not tabulated (camera resolution is about 0.9 mm per
   pixel; this removes only 3142_1, heave 0.5 mm).  The change of amplitude
   between the first and second half of the window is written as a note when it
   exceeds 5 % (start-up transient or beating not yet gone).  The longest gap
   between camera frames inside the window is recorded (the camera channels are
   linearly interpolated between frames, about 15 frames per second).
4. Incident wave amplitude zeta_a at the model position.  No probe at 7.0 m
   exists in the published calibration files (1PPH has WP_1,2,3,4,6 only; the
   last column is at 8.5 m, confirmed by arrival time and phase), so zeta_a is
   taken from the calibration runs without model (series 1, same PP and H, and
   a wavemaker stroke within 1 % of the model run's; 1PPH.csv from before and
   1PPH_1.csv from after the model tests, averaged when both qualify) as the mean of the
   amplitudes at WP_4 (5.5 m) and WP_6 (8.5 m), i.e. linear interpolation to
   7.0 m; each probe is analysed in the model window shifted by the travel
   time (x_probe - 7.0 m)/c_g.  As a check, the amplitude at WP_1 (3.0 m) in
   the model run itself before the wave reflected by the model returns to it
   (t0 + 3/c_g + 5T .. t0 + 11/c_g) is compared with the same window of the
   calibration runs (written to the details file).
5. Non-dimensional responses: heave_amp/zeta_a and roll_amp/(k zeta_a), with
   k = omega^2/g from the table (deep-water wave number, k B/2 = xi_B).
   Repetitions (_1, _2, ...) are averaged; the spread is half the range of the
   repetitions (0 when only one run is available).
"""

import argparse
import io
import math
import os
import subprocess
import sys

import numpy as np

G = 9.81
X_MODEL = 7.0
PROBE_X = {"WP_1": 3.00, "WP_2": 4.95, "WP_3": 5.20, "WP_4": 5.50, "WP_6": 8.50}
H_NOMINAL = {1: 0.024, 2: 0.04}
SETTLE_PERIODS = 3          # periods left after the ramp before the window
CV_MAX = 0.2                # largest scatter (std/mean) of the per-period amplitudes accepted
Y_ACC = 0.12995             # horizontal offset of the two heave accelerometers
Z_ACC_SWAY = 0.0502         # sway accelerometer below the roll axis (CoG)
DT = 0.005

# Wave table of the data set's READMEs:
# index: (xi_B, omega [rad/s], T [s], k [rad/m], c_g [m/s], reflection time [s])
WAVES = {
    1: (0.350, 4.143, 1.516, 1.750, 1.184, 10.137),
    2: (0.500, 4.952, 1.269, 2.500, 0.990, 12.116),
    3: (0.525, 5.075, 1.238, 2.625, 0.967, 12.415),
    4: (0.550, 5.194, 1.210, 2.750, 0.944, 12.707),
    5: (0.575, 5.311, 1.183, 2.875, 0.924, 12.993),
    6: (0.600, 5.425, 1.158, 3.000, 0.904, 13.272),
    7: (0.650, 5.646, 1.113, 3.250, 0.869, 13.814),
    8: (0.700, 5.860, 1.072, 3.500, 0.837, 14.335),
    9: (0.750, 6.065, 1.036, 3.750, 0.809, 14.839),
    10: (1.000, 7.004, 0.897, 5.000, 0.700, 17.134),
    11: (1.250, 7.830, 0.802, 6.250, 0.626, 19.157),
    12: (1.500, 8.578, 0.733, 7.500, 0.572, 20.985),
    13: (1.750, 9.265, 0.678, 8.750, 0.529, 22.666),
    14: (2.000, 9.905, 0.634, 10.000, 0.495, 24.231),
}

CITATION = ('Sundsdal, K.R., Greco, M., Hanssen, F.-C. & Lugni, C. (2025), "An experimental '
            'investigation of drift forces and coupled-motion effects for a 2D ship '
            'cross-section in regular waves", Ocean Engineering.')
REPO = "github.com/KRSundsdal1/2D-ship-cross-section-in-regular-waves"


# ----------------------------------------------------------------------------
# reading the mirror

def git(mirror, *args, binary=False):
    env = dict(os.environ, GIT_NO_LAZY_FETCH="1")
    r = subprocess.run(["git", "-C", mirror] + list(args), capture_output=True, env=env)
    if r.returncode != 0:
        return None
    return r.stdout if binary else r.stdout.decode()


def list_runs(mirror):
    """{series: {name: path}} for every csv listed in the tree (present or not)."""
    out = {}
    for line in git(mirror, "ls-tree", "-r", "--name-only", "HEAD", "data").split("\n"):
        if not line.endswith(".csv"):
            continue
        name = os.path.basename(line)[:-4]
        out.setdefault(name[0], {})[name] = line
    return out


def read_run(mirror, path):
    """Return (t, {column: array}) or None if the file's content is absent."""
    raw = git(mirror, "show", "HEAD:" + path, binary=True)
    if raw is None:
        return None
    text = raw.decode()
    header = text.split("\n", 1)[0].strip().split(",")
    data = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1, ndmin=2)
    if header[0] == "":             # series 1 files start with a row-index column
        header, data = header[1:], data[:, 1:]
    cols = {}
    for j, h in enumerate(header):
        cols[h.split(" ")[0].upper()] = data[:, j]
    return cols["TIME"], cols


# ----------------------------------------------------------------------------
# signal analysis

def harmonic_fit(t, y, omega):
    """Least-squares fit y = m + a cos(omega t) + b sin(omega t); returns (m, a - i b)."""
    basis = np.column_stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)])
    (m, a, b), *_ = np.linalg.lstsq(basis, y, rcond=None)
    return m, complex(a, -b)


def period_fits(t, y, omega, T, t_start, n):
    """Complex first-harmonic amplitudes of n consecutive whole periods from t_start."""
    i0 = int(round((t_start - t[0]) / DT))
    npp = int(round(T / DT))
    amps = []
    for i in range(n):
        a = i0 + int(round(i * T / DT))
        s = slice(a, a + npp)
        if a < 0 or a + npp > len(t):
            break
        amps.append(harmonic_fit(t[s], y[s], omega)[1])
    return np.array(amps)


def window_stats(t, y, omega, T, t_start, n):
    """Per-period-averaged amplitude, window mean, single-fit amplitude, per-period phases."""
    c = period_fits(t, y, omega, T, t_start, n)
    s = (t >= t_start) & (t < t_start + n * T)
    mean, single = harmonic_fit(t[s], y[s], omega)
    return float(np.mean(np.abs(c))), float(np.mean(y[s])), abs(single), c


def ramp_start(t, wm, omega, T):
    """Start time of the wavemaker ramp and the steady stroke amplitude."""
    y = wm - np.mean(wm[: int(0.5 / DT)])
    step = T / 8
    centres = np.arange(t[0] + T / 2, t[-1] - T / 2, step)
    env = np.abs(np.array([period_fits(t, y, omega, T, tc - T / 2, 1)[0] for tc in centres]))
    amp = float(np.median(env[env > 0.5 * env.max()]))
    i80 = int(np.argmax(env > 0.8 * amp))
    i20 = int(np.nonzero(env[:i80] < 0.2 * amp)[0][-1])
    p = np.polyfit(centres[i20:i80 + 1], env[i20:i80 + 1], 1)
    t_down = float(centres[np.nonzero(env >= 0.98 * amp)[0][-1]])   # wavemaker starts to stop
    return -p[1] / p[0], amp, amp / p[0], t_down


def group_speed_finite_depth(omega, h=1.0):
    k = omega ** 2 / G
    for _ in range(100):
        k = omega ** 2 / (G * math.tanh(k * h))
    kh = k * h
    return 0.5 * (1 + 2 * kh / math.sinh(2 * kh)) * omega / k


def model_window(t0, t_down, pp):
    """(t_start, N, t_end, t_ramp, t_arr) of the steady window at the model, or None."""
    _, omega, T, _, cg, t_refl = WAVES[pp]
    t_arr = t0 + X_MODEL / cg
    t_ramp = t_arr + 5 * T
    t_end = min(t_arr + t_refl, t0 + 3 * X_MODEL / group_speed_finite_depth(omega),
                t_down + X_MODEL / cg)
    room = t_end - t_ramp
    if room < T:
        return None
    n = max(1, int(math.floor(room / T - SETTLE_PERIODS)))
    return t_end - n * T, n, t_end, t_ramp, t_arr


def upstream_window(t0, pp):
    """Whole-period window at WP_1 before the wave reflected by the model returns."""
    _, omega, T, _, cg, _ = WAVES[pp]
    x1 = PROBE_X["WP_1"]
    t_a = t0 + x1 / cg + 5 * T
    t_b = t0 + (2 * X_MODEL - x1) / cg
    n = int(math.floor((t_b - t_a) / T))
    return (t_b - n * T, n) if n >= 1 else None


def clock_drift(t, cam, acc, omega, T, t_start, n):
    """Relative clock-rate error of a camera channel from its phase drift against an accelerometer."""
    if n < 3:
        return float("nan")
    c1 = period_fits(t, cam, omega, T, t_start, n)
    c2 = period_fits(t, acc, omega, T, t_start, n)
    ph = np.unwrap(np.angle(c1 / c2))
    tc = t_start + T * (np.arange(len(ph)) + 0.5)
    return float(np.polyfit(tc, ph, 1)[0] / omega)


# ----------------------------------------------------------------------------

def analyse_calibrations(mirror, runs1, pp, h, wm_amp, rel_window):
    """zeta_a at 7.0 m from the matching calibration runs and WP_1 in the upstream window."""
    _, omega, T, _, cg, _ = WAVES[pp]
    (dt_start, n), up = rel_window
    zetas, wp1, used = [], [], []
    for name in sorted(runs1):
        if int(name[1:3]) != pp or int(name[3]) != h:
            continue
        got = read_run(mirror, runs1[name])
        if got is None:
            continue
        t, cols = got
        t0, amp, _, _ = ramp_start(t, cols["WM_POSITION"], omega, T)
        if abs(amp / wm_amp - 1) > 0.01:
            continue
        a = {}
        for p in ("WP_4", "WP_6"):
            shift = (PROBE_X[p] - X_MODEL) / cg
            a[p] = window_stats(t, cols[p], omega, T, t0 + dt_start + shift, n)[0]
        zetas.append(0.5 * (a["WP_4"] + a["WP_6"]))
        if up is not None:
            wp1.append(window_stats(t, cols["WP_1"], omega, T, t0 + up[0], up[1])[0])
        used.append((name, a["WP_4"], a["WP_6"]))
    return zetas, wp1, used


def analyse_run(mirror, name, path, runs1, check=False):
    pp, h = int(name[1:3]), int(name[3])
    xi, omega, T, k, cg, t_refl = WAVES[pp]
    got = read_run(mirror, path)
    if got is None:
        return {"name": name, "status": "file content absent from the mirror"}
    t, cols = got
    t0, wm_amp, ramp, t_down = ramp_start(t, cols["WM_POSITION"], omega, T)
    win = model_window(t0, t_down, pp)
    rec = {"name": name, "pp": pp, "h": h, "T": T, "omega": omega, "k": k,
           "t0": t0, "ramp_s": ramp, "wm_amp": wm_amp}
    if win is None:
        rec["status"] = "no reflection-free steady window"
        return rec
    ts, n, te, tr, ta = win
    rec.update(t_start=ts, t_end=te, n_periods=n, t_ramp=tr, t_arr=ta)
    heave, roll = cols["HEAVE"], cols["ROLL"]
    if np.ptp(heave) == 0 or np.ptp(roll) == 0:
        rec["status"] = "camera motions constant (not recorded)"
        return rec
    for key, y in (("heave", heave), ("roll", roll)):
        amp, mean, single, c = window_stats(t, y, omega, T, ts, n)
        a = np.abs(c)
        rec[key + "_amp"], rec[key + "_mean"], rec[key + "_single"] = amp, mean, single
        rec[key + "_still_mean"] = float(np.mean(y[t < t0]))     # camera zero before the waves
        rec[key + "_cv"] = float(np.std(a) / np.mean(a))
        h2 = n // 2
        rec[key + "_trend"] = float(np.mean(a[n - h2:]) / np.mean(a[:h2]) - 1) if n >= 2 else float("nan")
    s = (t >= ts) & (t < te)
    d2 = np.abs(np.diff(heave[s], 2)) > 1e-12
    frames = t[s][1:-1][d2]
    rec["max_frame_gap"] = float(np.max(np.diff(frames))) if len(frames) > 1 else float("nan")
    # accelerometer cross-checks (DAQ clock, no camera timing error)
    sb, ps = cols["ACC_HEAVE_SB"], cols["ACC_HEAVE_PS"]
    rec["heave_acc"] = window_stats(t, 0.5 * (sb + ps), omega, T, ts, n)[0] / omega ** 2
    rec["roll_acc"] = window_stats(t, (sb - ps) / (2 * Y_ACC), omega, T, ts, n)[0] / omega ** 2
    if name[0] == "6":   # sway fixed: sway accelerometer sees (g - omega^2 z) * roll
        rec["roll_accsway"] = (window_stats(t, cols["ACC_SWAY"], omega, T, ts, n)[0]
                               / (G - omega ** 2 * Z_ACC_SWAY))
    # camera clock drift over a longer stretch (phase relation is unaffected by reflections)
    nd = int(math.floor((min(te + 15.0, t[-1] - T) - tr) / T))
    rec["clock_heave"] = clock_drift(t, heave, 0.5 * (sb + ps), omega, T, tr, nd)
    rec["clock_roll"] = clock_drift(t, roll, (sb - ps) / (2 * Y_ACC), omega, T, tr, nd)
    # incident wave
    up = upstream_window(t0, pp)
    zetas, wp1_cal, used = analyse_calibrations(mirror, runs1, pp, h, wm_amp,
                                                ((ts - t0, n), None if up is None else (up[0] - t0, up[1])))
    rec["cal_runs"] = used
    rec["zeta_a"] = float(np.mean(zetas)) if zetas else float("nan")
    if up is not None:
        rec["wp1_run"] = window_stats(t, cols["WP_1"], omega, T, up[0], up[1])[0]
        rec["wp1_cal"] = float(np.mean(wp1_cal)) if wp1_cal else float("nan")
        rec["wp1_periods"] = up[1]
    rec["status"] = "ok"
    if not zetas:
        rec["status"] = "no matching calibration run"
    elif max(rec["heave_cv"], rec["roll_cv"]) > CV_MAX:
        rec["status"] = (f"per-period amplitudes scatter too much (heave {100*rec['heave_cv']:.0f} %,"
                         f" roll {100*rec['roll_cv']:.0f} %; heave {1e3*rec['heave_amp']:.2f} mm is below the camera resolution)")
    elif rec["max_frame_gap"] > T / 4:
        rec["status"] = f"camera frame gap of {rec['max_frame_gap']:.2f} s in the window"
    if check:
        print_check(rec, t, cols)
    return rec


def print_check(rec, t, cols):
    """Period-by-period amplitudes around the window (for checking the window choice)."""
    omega, T, t0 = rec["omega"], rec["T"], rec["t0"]
    print(f"\n--- {rec['name']}: T = {T} s, t0 = {t0:.2f} s, wave front at model t0+{rec['t_arr']-t0:.2f} s,"
          f" ramp passed t0+{rec['t_ramp']-t0:.2f} s, window t0+{rec['t_start']-t0:.2f} .. t0+{rec['t_end']-t0:.2f} s"
          f" ({rec['n_periods']} periods)")
    print("  t-t0[s]   WM[mm]  WP_1[mm] WP_4[mm] WP_6[mm] heave[mm] roll[deg] heave_acc[mm] ")
    start = rec["t_arr"] - 2 * T
    n = int((rec["t_end"] + 6 * T - start) / T)
    sb, ps = cols["ACC_HEAVE_SB"], cols["ACC_HEAVE_PS"]
    series = [cols["WM_POSITION"], cols["WP_1"], cols["WP_4"], cols["WP_6"], cols["HEAVE"], cols["ROLL"], 0.5 * (sb + ps)]
    amps = [np.abs(period_fits(t, y, omega, T, start, n)) for y in series]
    for i in range(min(len(a) for a in amps)):
        tc = start + (i + 0.5) * T
        inside = rec["t_start"] <= tc <= rec["t_end"]
        print(f"  {tc - t0:7.2f} {amps[0][i]*1e3:8.2f} {amps[1][i]*1e3:8.2f} {amps[2][i]*1e3:8.2f} {amps[3][i]*1e3:8.2f}"
              f" {amps[4][i]*1e3:9.2f} {math.degrees(amps[5][i]):9.2f} {amps[6][i]/omega**2*1e3:11.2f}"
              + ("   <- window" if inside else ""))


# ----------------------------------------------------------------------------
# tables

COLUMNS = ("T_s,H_nominal_m,zeta_a_m,heave_amp_m,roll_amp_deg,heave_rao,roll_rao_per_kzeta,"
           "repetitions,heave_rao_spread,roll_rao_spread")


def combine(recs):
    rows = []
    groups = {}
    for r in recs:
        if r.get("status") == "ok":
            groups.setdefault((r["pp"], r["h"]), []).append(r)
    for (pp, h), g in sorted(groups.items(), key=lambda x: (-WAVES[x[0][0]][2], x[0][1])):
        _, omega, T, k, _, _ = WAVES[pp]
        zeta = float(np.mean([r["zeta_a"] for r in g]))
        hr = np.array([r["heave_amp"] / r["zeta_a"] for r in g])
        rr = np.array([r["roll_amp"] / (k * r["zeta_a"]) for r in g])
        rows.append(dict(T=T, H=H_NOMINAL[h], zeta=zeta,
                         heave=float(np.mean([r["heave_amp"] for r in g])),
                         roll=math.degrees(float(np.mean([r["roll_amp"] for r in g]))),
                         hrao=float(hr.mean()), rrao=float(rr.mean()), n=len(g),
                         hs=float(np.ptp(hr) / 2), rs=float(np.ptp(rr) / 2),
                         names=[r["name"] for r in g], recs=g))
    return rows


def write_table(path, title, rows, skipped, commit, notes):
    with open(path, "w") as f:
        f.write(f"# {title}\n")
        f.write(f"# citation: {CITATION}\n")
        f.write(f"# source: {REPO} (CC0 1.0), commit {commit}; derived by sundsdal2025_rao.py\n")
        f.write("# method: per run, mean + sinusoid at the wave frequency fitted by least squares in each whole period of a\n")
        f.write("#   steady window (ramp passed the model + 3 periods .. reflection time after arrival at the model), amplitudes averaged;\n")
        f.write("#   zeta_a = incident amplitude at x = 7.0 m from the calibration runs without model (series 1; mean of WP_4 at 5.5 m and WP_6 at 8.5 m).\n")
        f.write("# columns: T_s wave period; H_nominal_m nominal wave height; zeta_a_m measured incident wave amplitude at the model;\n")
        f.write("#   heave_amp_m, roll_amp_deg first-harmonic amplitudes of the camera-tracked heave and roll (mean over repetitions);\n")
        f.write("#   heave_rao = heave_amp/zeta_a; roll_rao_per_kzeta = roll_amp[rad]/(k zeta_a), k = omega^2/g (xi_B = k B/2, B = 0.40 m);\n")
        f.write("#   repetitions = number of runs averaged; *_spread = half the range of the repetitions' ratios (0 for a single run).\n")
        for line in notes:
            f.write(f"# {line}\n")
        f.write("# runs per row, window (s after t0, the start of the wavemaker ramp in the file's time), and the window means of heave [mm]\n")
        f.write("#   and roll [deg] per run (raw camera values; their still-water values before the waves in brackets):\n")
        for row in rows:
            info = "; ".join(
                f"{r['name']} (t0 = {r['t0']:.2f} s) t0+{r['t_start'] - r['t0']:.2f}..{r['t_end'] - r['t0']:.2f} ({r['n_periods']} T)"
                f" mean heave {1e3 * r['heave_mean']:+.2f} ({1e3 * r['heave_still_mean']:+.2f})"
                f" roll {math.degrees(r['roll_mean']):+.2f} ({math.degrees(r['roll_still_mean']):+.2f})"
                for r in row["recs"])
            f.write(f"# T = {row['T']} s, H = {row['H']} m: {info}\n")
        for name, why in skipped:
            f.write(f"# not tabulated: {name}: {why}\n")
        f.write(COLUMNS + "\n")
        for r in rows:
            f.write(f"{r['T']:.3f},{r['H']:.3f},{r['zeta']:.5f},{r['heave']:.5f},{r['roll']:.3f},"
                    f"{r['hrao']:.4f},{r['rrao']:.4f},{r['n']:d},{r['hs']:.4f},{r['rs']:.4f}\n")


def write_details(path, recs):
    keys = ["name", "status", "T", "t0", "ramp_s", "wm_amp", "t_start", "t_end", "n_periods",
            "zeta_a", "heave_amp", "heave_single", "heave_mean", "heave_still_mean", "heave_cv", "heave_trend",
            "heave_acc", "roll_amp", "roll_single", "roll_mean", "roll_still_mean", "roll_cv", "roll_trend",
            "roll_acc", "roll_accsway", "clock_heave", "clock_roll", "max_frame_gap", "wp1_run", "wp1_cal",
            "wp1_periods", "cal_runs"]
    with open(path, "w") as f:
        f.write("# per-run details (SI units, roll in rad, times in s); see sundsdal2025_rao.py\n")
        f.write(",".join(keys) + "\n")
        for r in recs:
            vals = []
            for k in keys:
                v = r.get(k, "")
                if k == "cal_runs" and v:
                    v = " ".join(f"{n}(WP4={a*1e3:.2f}mm;WP6={b*1e3:.2f}mm)" for n, a, b in v)
                elif isinstance(v, float):
                    v = f"{v:.6g}"
                vals.append(str(v).replace(",", ";"))
            f.write(",".join(vals) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mirror")
    ap.add_argument("--outdir", default=os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--details", default=None)
    ap.add_argument("--check", nargs="*", default=[])
    args = ap.parse_args()

    commit = git(args.mirror, "rev-parse", "HEAD").strip()
    runs = list_runs(args.mirror)
    results = {}
    for series in ("6", "3"):
        recs = []
        for name in sorted(runs.get(series, {})):
            if int(name[3]) not in H_NOMINAL:
                continue
            rec = analyse_run(args.mirror, name, runs[series][name], runs.get("1", {}),
                              check=name in args.check)
            recs.append(rec)
            print(f"{name}: {rec['status']}" + (
                f"; window {rec['t_start']-rec['t0']:.2f}..{rec['t_end']-rec['t0']:.2f} s after t0 ({rec['n_periods']} T),"
                f" zeta_a {rec['zeta_a']*1e3:.2f} mm, heave {rec['heave_amp']*1e3:.2f} mm, roll {math.degrees(rec['roll_amp']):.2f} deg"
                if rec["status"] == "ok" else ""), file=sys.stderr)
        results[series] = recs

    ok = [r for r in results["6"] + results["3"] if r["status"] == "ok"]
    drift = max(max(abs(r["clock_heave"]), abs(r["clock_roll"])) for r in ok
                if not math.isnan(r["clock_heave"]))
    qh = [r["heave_acc"] / r["heave_amp"] for r in ok]
    qr = [r["roll_acc"] / r["roll_amp"] for r in ok]
    qs = [r["roll_accsway"] / r["roll_amp"] for r in ok if "roll_accsway" in r and r["T"] > 1.1]
    def span(q):
        lo, hi = 100 * (min(q) - 1), 100 * (max(q) - 1)
        return f"{lo:+.0f} %" if round(lo) == round(hi) else f"{lo:+.0f} to {hi:+.0f} %"
    notes_common = [
        "camera motions have a documented timing error: their phase against the accelerometers drifts (clock-rate error up to",
        f"  {100*drift:.1f} %), hence the per-period fits; phases are not tabulated. Over the tabulated runs of both series,",
        f"  accelerometer-derived amplitudes differ from the camera values by {span(qh)} in heave and {span(qr)} in roll;",
        f"  roll from the sway accelerometer (gravity component; sway-fixed runs with T > 1.1 s) differs by {span(qs)}",
        "  (inconclusive at shorter periods, where 0.5-2 mm of residual sway matter). The tabulated values are the camera",
        "  (Heave/Roll columns) ones; the heave discrepancy between camera and accelerometers is unresolved.",
        "k is the deep-water wave number of the data set's table (finite-depth k is larger by 5 % at T = 1.516 s, 1 % at 1.269 s).",
    ]
    for series, fname, title in (
            ("6", "sundsdal2025_rao_sway_fixed.csv",
             "Heave and roll response of the 2D ship section in regular beam waves, sway restricted (series 6, heave and roll free)"),
            ("3", "sundsdal2025_rao_free.csv",
             "Heave and roll response of the 2D ship section in regular beam waves, free in sway (soft springs), heave and roll (series 3)")):
        recs = results[series]
        rows = combine(recs)
        skipped = [(r["name"], r["status"]) for r in recs if r["status"] != "ok"]
        notes = list(notes_common)
        for row in rows:
            for r in row["recs"]:
                if r["n_periods"] < 3:
                    notes.append(f"{r['name']}: only {r['n_periods']} period(s) in the reflection-free window after the ramp;"
                                 " start-up transient may remain")
                for key in ("heave", "roll"):
                    tr = r[key + "_trend"]
                    if not math.isnan(tr) and abs(tr) > 0.05:
                        notes.append(f"{r['name']}: {key} amplitude differs by {100*tr:+.0f} % between the second and the"
                                     " first half of the window (not fully steady)")
        write_table(os.path.join(args.outdir, fname), title, rows, skipped, commit, notes)
        print(f"\n{fname}", file=sys.stderr)
        print(COLUMNS, file=sys.stderr)
        for r in rows:
            print(f"{r['T']:.3f},{r['H']:.3f},{r['zeta']:.5f},{r['heave']:.5f},{r['roll']:.3f},"
                  f"{r['hrao']:.4f},{r['rrao']:.4f},{r['n']:d},{r['hs']:.4f},{r['rs']:.4f}", file=sys.stderr)
    if args.details:
        write_details(args.details, results["6"] + results["3"])


if __name__ == "__main__":
    main()
