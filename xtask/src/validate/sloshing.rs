//! `sloshing-tank`: the first standing mode of a closed rectangular tank (length L, still
//! depth d), free to oscillate and decay. Three figures come from the free-surface gauges near
//! the walls:
//!
//! - the mode's angular frequency ω against linear theory, ω² = g k tanh(k d) with k = π/L
//!   (the standing wave of the first mode; Lamb, *Hydrodynamics*, §257; Ibrahim, *Liquid
//!   Sloshing Dynamics*, 2005, eq. 2.20);
//! - its amplitude decay rate γ (1/s) against the bulk viscous decay of a standing wave,
//!   γ_ν = 2 ν k² (Lamb §348–349; Landau & Lifshitz, *Fluid Mechanics*, §25, problem 2). The
//!   dissipation of the irrotational flow φ ∝ cosh k(z + d) cos kx gives 2νk² at any depth, and
//!   that flow has no shear stress on the bed and end walls of a rectangular tank, so with
//!   free-slip walls (the case file's) it is the whole leading-order physical damping. ν is the
//!   case's effective kinematic viscosity: μ/ρ0 for the laminar term; α h c0 / 8 for Monaghan's
//!   artificial viscosity in 2-D (Monaghan 2005, *Rep. Prog. Phys.* 68, 1703, §4.2: ν =
//!   α h c / (2(d + 2)) in d dimensions). That equivalence is nominal: the term acts only on
//!   approaching pairs, and its continuum limit is then not a linear viscosity, so γ/γ_ν is a
//!   diagnostic of numerical damping (γ/γ_ν ≫ 1: damping the viscosity does not explain), not a
//!   target;
//! - the wall position it implies: k_eff solving ω² = g k tanh(k d) for the measured ω (d taken
//!   as exact), L_eff = π/k_eff, reported as (L_eff − L)/h.
//!
//! The fit: the gauge records over t ∈ [[`FIT_START`], end] are fitted together by least
//! squares with η_r(t) = c_r + c′_r (t − t_m) + Σ_m e^{−γ_m (t − t_0)} (A_rm cos ω_m t +
//! B_rm sin ω_m t): modes m = 1 and 3 (the case's initial tilt holds the odd modes, the third
//! with a ninth of the first's amplitude), their ω_m and γ_m shared by the gauges, an offset
//! and a linear drift of the level for each gauge r. The model is linear in the c, A, B and
//! nonlinear in the ω, γ, so these are fitted by variable projection: for given (ω, γ) the
//! linear coefficients are the least-squares solution, and the remaining sum of squares is
//! minimised over (ω, γ) by Nelder–Mead, started from the peak of the records' periodogram
//! (mode 1; the residual's periodogram above 1.3 ω₁ for mode 3) with γ = 0. The theory is not
//! used to start or to bound the fit. The same fit over each half of the window tells whether
//! the decay is exponential (the two halves' γ are reported).

use super::{Bound, ByResolution, Ctx, Outcome, Plot};
use anyhow::{anyhow, Result};
use sph_case::{Case, ViscosityModel, Wall};
use sph_cli::plot::{Series, Style};
use std::f64::consts::PI;

/// The fit starts here (s): after the acoustic transient of the start (c0 crosses the tank in
/// 0.05 s), and about half a period in.
const FIT_START: f64 = 0.5;

/// The gauges, near the walls.
const GAUGES: [&str; 2] = ["left", "right"];

/// The modes fitted together: the first and the third.
const MODES: usize = 2;

/// The first mode's frequency error against linear theory (%).
const FREQUENCY: ByResolution = ByResolution {
    full: Bound::within("first-mode frequency error", 0.0, 1.0, "%"),
    coarse: Bound::within("first-mode frequency error", 0.0, 3.0, "%"),
};

/// The decay rate's sane upper bound (1/s): the amplitude may fall at most by e in 1 s. The
/// rate must also be positive.
const DECAY: Bound = Bound::below("first-mode decay rate", 1.0, "1/s");

/// The fit's residual rms against the first mode's amplitude at the gauges by theory.
const RESIDUAL: Bound = Bound::at_most("fit residual rms / a", 0.3, "");

/// Non-finite gauge samples in the fit window.
const GAPS: Bound = Bound::equal("non-finite gauge samples", 0.0);

// ---------------------------------------------------------------------------------------------
// Linear theory

/// The angular frequency (rad/s) of a linear wave of wave number k (1/m) in depth d (m).
pub fn linear_omega(g: f64, k: f64, d: f64) -> f64 {
    (g * k * (k * d).tanh()).sqrt()
}

/// The wave number k (1/m) with ω² = g k tanh(k d), by bisection (the right side increases
/// with k).
pub fn wave_number(g: f64, omega: f64, d: f64) -> f64 {
    let f = |k: f64| g * k * (k * d).tanh() - omega * omega;
    let (mut lo, mut hi) = (0.0, omega * omega / g + omega / (g * d).sqrt());
    while f(hi) < 0.0 {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

// ---------------------------------------------------------------------------------------------
// The damped-cosine fit

/// A record: sample times (s) and values.
pub type Record = (Vec<f64>, Vec<f64>);

/// One damped cosine: e^{−γ t} cos(ω t + φ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode {
    /// ω (rad/s).
    pub omega: f64,
    /// γ (1/s).
    pub gamma: f64,
}

/// A least-squares fit of damped cosines with shared (ω, γ) to several records.
#[derive(Clone, Debug)]
pub struct DampedFit {
    /// The modes, by increasing ω.
    pub modes: Vec<Mode>,
    /// Per record: [c, c′, A_1, B_1, A_2, B_2, …].
    pub coefficients: Vec<Vec<f64>>,
    /// The time the decays are referred to (s): the earliest sample.
    pub t0: f64,
    /// The time the drift is referred to (s): the middle of the samples.
    pub tm: f64,
    /// Residual rms over all samples.
    pub rms: f64,
    /// Samples fitted.
    pub samples: usize,
}

impl DampedFit {
    /// The fitted model of record `r` at `t`.
    pub fn eval(&self, r: usize, t: f64) -> f64 {
        let b = basis(t, &self.modes, self.t0, self.tm);
        b.iter()
            .zip(&self.coefficients[r])
            .map(|(b, c)| b * c)
            .sum()
    }

    /// The amplitude of mode `m` in record `r`, extrapolated to t = 0.
    pub fn amplitude(&self, r: usize, m: usize) -> f64 {
        let c = &self.coefficients[r];
        c[2 + 2 * m].hypot(c[3 + 2 * m]) * (self.modes[m].gamma * self.t0).exp()
    }
}

/// The model's columns at t: 1, t − tm, then e^{−γ(t − t0)} cos ωt and sin ωt for each mode.
fn basis(t: f64, modes: &[Mode], t0: f64, tm: f64) -> Vec<f64> {
    let mut b = Vec::with_capacity(2 + 2 * modes.len());
    b.push(1.0);
    b.push(t - tm);
    for m in modes {
        let e = (-m.gamma * (t - t0)).exp();
        b.push(e * (m.omega * t).cos());
        b.push(e * (m.omega * t).sin());
    }
    b
}

/// Solves the symmetric system a x = y (n × n, row-major) by Gaussian elimination with
/// partial pivoting; None if it is singular.
fn solve(mut a: Vec<f64>, mut y: Vec<f64>) -> Option<Vec<f64>> {
    let n = y.len();
    let scale = (0..n).map(|i| a[i * n + i].abs()).fold(0.0, f64::max);
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i * n + c].abs().total_cmp(&a[j * n + c].abs()))?;
        let pivot = a[p * n + c].abs();
        if pivot.is_nan() || pivot <= 1e-13 * scale {
            return None;
        }
        if p != c {
            for k in 0..n {
                a.swap(c * n + k, p * n + k);
            }
            y.swap(c, p);
        }
        for i in c + 1..n {
            let f = a[i * n + c] / a[c * n + c];
            for k in c..n {
                a[i * n + k] -= f * a[c * n + k];
            }
            y[i] -= f * y[c];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|k| a[i * n + k] * x[k]).sum();
        x[i] = (y[i] - s) / a[i * n + i];
    }
    Some(x)
}

/// The least-squares coefficients of each record for these modes and the total sum of
/// squares left; None if a system is singular (two modes at the same ω).
fn project(records: &[Record], modes: &[Mode], t0: f64, tm: f64) -> Option<(Vec<Vec<f64>>, f64)> {
    let n = 2 + 2 * modes.len();
    let mut coefficients = Vec::with_capacity(records.len());
    let mut ss = 0.0;
    for (t, y) in records {
        let rows: Vec<Vec<f64>> = t.iter().map(|&t| basis(t, modes, t0, tm)).collect();
        let mut ata = vec![0.0; n * n];
        let mut aty = vec![0.0; n];
        for (b, &v) in rows.iter().zip(y) {
            for i in 0..n {
                aty[i] += b[i] * v;
                for j in 0..n {
                    ata[i * n + j] += b[i] * b[j];
                }
            }
        }
        let c = solve(ata, aty)?;
        ss += rows
            .iter()
            .zip(y)
            .map(|(b, &v)| {
                let m: f64 = b.iter().zip(&c).map(|(b, c)| b * c).sum();
                (v - m).powi(2)
            })
            .sum::<f64>();
        coefficients.push(c);
    }
    Some((coefficients, ss))
}

/// The parameters [ω_1, γ_1, ω_2, γ_2, …] as modes.
fn modes_of(p: &[f64]) -> Vec<Mode> {
    p.chunks(2)
        .map(|c| Mode {
            omega: c[0],
            gamma: c[1],
        })
        .collect()
}

/// Minimises `f` from `x0` by Nelder–Mead with initial steps `step`, restarted from its
/// result until a restart no longer improves it.
fn nelder_mead(f: &dyn Fn(&[f64]) -> f64, x0: &[f64], step: &[f64]) -> Vec<f64> {
    let mut best = x0.to_vec();
    let mut f_best = f(&best);
    for _restart in 0..5 {
        let x = nelder_mead_once(f, &best, step);
        let fx = f(&x);
        let improved = fx < f_best * (1.0 - 1e-12);
        if fx <= f_best {
            best = x;
            f_best = fx;
        }
        if !improved {
            break;
        }
    }
    best
}

fn nelder_mead_once(f: &dyn Fn(&[f64]) -> f64, x0: &[f64], step: &[f64]) -> Vec<f64> {
    let n = x0.len();
    let mut simplex: Vec<(Vec<f64>, f64)> = (0..=n)
        .map(|i| {
            let mut x = x0.to_vec();
            if i > 0 {
                x[i - 1] += step[i - 1];
            }
            let fx = f(&x);
            (x, fx)
        })
        .collect();
    let at = |c: &[f64], w: &[f64], s: f64| -> Vec<f64> {
        c.iter().zip(w).map(|(c, w)| c + s * (w - c)).collect()
    };
    for _ in 0..4000 {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let spread = (0..n)
            .map(|k| {
                let (lo, hi) = simplex
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |a, s| {
                        (a.0.min(s.0[k]), a.1.max(s.0[k]))
                    });
                (hi - lo) / (1.0 + simplex[0].0[k].abs())
            })
            .fold(0.0, f64::max);
        if spread < 1e-11 {
            break;
        }
        let centroid: Vec<f64> = (0..n)
            .map(|k| simplex[..n].iter().map(|s| s.0[k]).sum::<f64>() / n as f64)
            .collect();
        let worst = simplex[n].clone();
        let xr = at(&centroid, &worst.0, -1.0);
        let fr = f(&xr);
        if fr < simplex[0].1 {
            let xe = at(&centroid, &worst.0, -2.0);
            let fe = f(&xe);
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let (xc, fc) = if fr < worst.1 {
                let xc = at(&centroid, &xr, 0.5);
                let fc = f(&xc);
                (xc, fc)
            } else {
                let xc = at(&centroid, &worst.0, 0.5);
                let fc = f(&xc);
                (xc, fc)
            };
            if fc < worst.1.min(fr) {
                simplex[n] = (xc, fc);
            } else {
                let b = simplex[0].0.clone();
                for s in simplex.iter_mut().skip(1) {
                    s.0 = at(&b, &s.0, 0.5);
                    s.1 = f(&s.0);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    simplex.swap_remove(0).0
}

/// The ω in [lo, hi] (rad/s) of the largest summed periodogram of `records` minus
/// `model(r, t)`, on a grid of a twentieth of 2π/(record length).
fn periodogram_peak(
    records: &[Record],
    model: &dyn Fn(usize, f64) -> f64,
    lo: f64,
    hi: f64,
    span: f64,
) -> f64 {
    let dw = 2.0 * PI / span / 20.0;
    let n = ((hi - lo) / dw).ceil().max(1.0) as usize;
    let resid: Vec<Vec<f64>> = records
        .iter()
        .enumerate()
        .map(|(r, (t, y))| t.iter().zip(y).map(|(&t, &v)| v - model(r, t)).collect())
        .collect();
    let mut best = (f64::NEG_INFINITY, lo);
    for i in 0..=n {
        let w = lo + i as f64 * dw;
        let p: f64 = records
            .iter()
            .zip(&resid)
            .map(|((t, _), e)| {
                let (mut re, mut im) = (0.0, 0.0);
                for (&t, &e) in t.iter().zip(e) {
                    re += e * (w * t).cos();
                    im += e * (w * t).sin();
                }
                re * re + im * im
            })
            .sum();
        if p > best.0 {
            best = (p, w);
        }
    }
    best.1
}

/// Fits `n_modes` damped cosines with shared (ω, γ), plus an offset and a drift of each record,
/// to the records (t, η) (finite samples only). Each further mode is sought above 1.3 times the
/// previous one's ω.
pub fn fit_damped_cosines(records: &[Record], n_modes: usize) -> Result<DampedFit> {
    let samples: usize = records.iter().map(|r| r.0.len()).sum();
    if records.is_empty() || records.iter().any(|r| r.0.len() < 4 * (1 + n_modes)) {
        return Err(anyhow!("too few samples to fit {n_modes} modes"));
    }
    let t0 = records.iter().map(|r| r.0[0]).fold(f64::INFINITY, f64::min);
    let t1 = records
        .iter()
        .map(|r| r.0[r.0.len() - 1])
        .fold(f64::NEG_INFINITY, f64::max);
    let tm = 0.5 * (t0 + t1);
    let span = t1 - t0;
    // the highest frequency looked for: half of the sampling's Nyquist frequency
    let mut dts: Vec<f64> = records
        .iter()
        .flat_map(|(t, _)| t.windows(2).map(|w| w[1] - w[0]))
        .collect();
    dts.sort_by(f64::total_cmp);
    let w_max = 0.5 * PI / dts[dts.len() / 2];
    let ss = |p: &[f64]| project(records, &modes_of(p), t0, tm).map_or(f64::INFINITY, |(_, ss)| ss);
    let mut p: Vec<f64> = Vec::new();
    // at least two periods in the records
    let mut lo = 2.0 * (2.0 * PI / span);
    for _ in 0..n_modes {
        let modes = modes_of(&p);
        let fitted = project(records, &modes, t0, tm)
            .ok_or_else(|| anyhow!("singular fit"))?
            .0;
        let model = |r: usize, t: f64| -> f64 {
            basis(t, &modes, t0, tm)
                .iter()
                .zip(&fitted[r])
                .map(|(b, c)| b * c)
                .sum()
        };
        if lo >= w_max {
            return Err(anyhow!(
                "no room below the sampling limit for mode {}",
                p.len() / 2 + 1
            ));
        }
        let w = periodogram_peak(records, &model, lo, w_max, span);
        p.extend([w, 0.0]);
        let step: Vec<f64> = p.chunks(2).flat_map(|c| [0.01 * c[0], 0.05]).collect();
        p = nelder_mead(&ss, &p, &step);
        lo = 1.3 * p[p.len() - 2];
    }
    // by increasing ω
    let mut modes = modes_of(&p);
    modes.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    let (coefficients, ss) =
        project(records, &modes, t0, tm).ok_or_else(|| anyhow!("singular fit"))?;
    Ok(DampedFit {
        modes,
        coefficients,
        t0,
        tm,
        rms: (ss / samples as f64).sqrt(),
        samples,
    })
}

// ---------------------------------------------------------------------------------------------
// The case

/// The tank and the theory of its first mode, from the case.
#[derive(Clone, Debug)]
struct Tank {
    /// Length L (m), left wall x (m).
    length: f64,
    x0: f64,
    /// Still depth d (m).
    depth: f64,
    /// |g| (m/s²).
    g: f64,
    /// k = π/L (1/m).
    k: f64,
    /// Linear ω of modes 1 and 3 (rad/s).
    omega1: f64,
    omega3: f64,
    /// The first mode's amplitude of the initial state (m): 4 L tan θ / π² for gravity tilted
    /// by θ (the flat start's displacement from the tilted rest surface).
    a1: f64,
    /// Smoothing length (m), c0 (m/s).
    h: f64,
    c0: f64,
    /// Effective kinematic viscosity (m²/s) and how it was obtained.
    nu: f64,
    nu_rule: String,
}

impl Tank {
    fn of(case: &Case) -> Result<Self> {
        let (x0, z0, length) = case
            .geometry
            .walls
            .iter()
            .find_map(|w| match w {
                Wall::Tank { x0, z0, width, .. } => Some((*x0, *z0, *width)),
                _ => None,
            })
            .ok_or_else(|| anyhow!("the sloshing case needs a Tank wall"))?;
        let depth = case.blocks_top() - z0;
        let g = case.gravity_magnitude();
        let k = PI / length;
        let built = sph_sim::build(case);
        let (h, c0) = (built.params.h, built.c0);
        let (nu, nu_rule) = match case.fluid.viscosity.model {
            ViscosityModel::Artificial => {
                let alpha = case.fluid.viscosity.alpha;
                (
                    alpha * h * c0 / 8.0,
                    format!("α h c0 / 8 with α = {alpha}, h = {h} m, c0 = {c0:.3} m/s"),
                )
            }
            ViscosityModel::Laminar => {
                let p = &case.fluid.phases[0];
                (p.mu / p.rho0, format!("μ/ρ0 = {} / {}", p.mu, p.rho0))
            }
        };
        let tilt = case.gravity.0 / (-case.gravity.1);
        Ok(Tank {
            length,
            x0,
            depth,
            g,
            k,
            omega1: linear_omega(g, k, depth),
            omega3: linear_omega(g, 3.0 * k, depth),
            a1: 4.0 * length * tilt / (PI * PI),
            h,
            c0,
            nu,
            nu_rule,
        })
    }

    /// The viscous decay rate 2 ν k² of mode n (1/s).
    fn viscous_decay(&self, n: f64) -> f64 {
        2.0 * self.nu * (n * self.k).powi(2)
    }
}

/// The gauge records (t, η) over [FIT_START, end], finite samples only, and the count of
/// non-finite samples there.
fn records(
    ctx: &Ctx,
    gauges: &sph_sim::output::csv::CsvTable,
) -> Result<(Vec<Record>, Vec<f64>, usize)> {
    let t = gauges
        .column("t")
        .ok_or_else(|| anyhow!("no column `t` in gauges.csv"))?;
    let mut recs = Vec::new();
    let mut xs = Vec::new();
    let mut gaps = 0;
    for n in GAUGES {
        let x = ctx
            .case
            .output
            .gauges
            .iter()
            .find(|g| g.name == n)
            .map(|g| g.x)
            .ok_or_else(|| anyhow!("the case has no gauge `{n}`"))?;
        let eta = gauges
            .column(&format!("{n}_eta"))
            .ok_or_else(|| anyhow!("no column `{n}_eta` in gauges.csv"))?;
        let (mut tt, mut ee) = (Vec::new(), Vec::new());
        for (&ti, &ei) in t.iter().zip(&eta) {
            if ti < FIT_START {
                continue;
            }
            if ei.is_finite() {
                tt.push(ti);
                ee.push(ei);
            } else {
                gaps += 1;
            }
        }
        recs.push((tt, ee));
        xs.push(x);
    }
    Ok((recs, xs, gaps))
}

/// The records' samples before `t` (`after` false) or from `t` on (`after` true).
fn window_half(recs: &[Record], t: f64, after: bool) -> Vec<Record> {
    recs.iter()
        .map(|(tt, ee)| {
            tt.iter()
                .zip(ee)
                .filter(|(ti, _)| (**ti >= t) == after)
                .map(|(ti, ei)| (*ti, *ei))
                .unzip()
        })
        .collect()
}

/// `sloshing-tank`.
pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let tank = Tank::of(&ctx.case)?;
    let report = ctx.run_or_reuse(&ctx.case)?;
    let mut out = Outcome::new(report.summary.clone());
    let (recs, xs, gaps) = records(ctx, &report.gauges)?;
    let fit = fit_damped_cosines(&recs, MODES)?;
    let (m1, m3) = (fit.modes[0], fit.modes[MODES - 1]);

    let err = 100.0 * (m1.omega / tank.omega1 - 1.0);
    let bound = FREQUENCY.at(ctx.full);
    out.metric(
        "omega_first_mode",
        m1.omega,
        "rad/s",
        4,
        &format!("linear theory {:.4} rad/s", tank.omega1),
    );
    out.metric("omega_error", err, "%", 2, &FREQUENCY.targets(""));
    out.check(
        format!(
            "first mode: ω = {:.4} rad/s against g k tanh(kd) → {:.4} rad/s: {err:+.2} %, {}",
            m1.omega,
            tank.omega1,
            bound.limit()
        ),
        bound.check(err),
    );

    let gamma_nu = tank.viscous_decay(1.0);
    out.metric(
        "decay_rate",
        m1.gamma,
        "1/s",
        4,
        &format!("reported; {} and > 0", DECAY.limit()),
    );
    out.metric(
        "viscous_decay_rate",
        gamma_nu,
        "1/s",
        4,
        &format!("2 ν k², ν = {}", tank.nu_rule),
    );
    out.metric(
        "decay_over_viscous_theory",
        m1.gamma / gamma_nu,
        "",
        2,
        "reported: 1 if the viscosity is all the damping",
    );
    out.check(
        format!(
            "first-mode decay rate γ = {:.4} 1/s: > 0 and {}",
            m1.gamma,
            DECAY.limit()
        ),
        m1.gamma > 0.0 && DECAY.check(m1.gamma),
    );

    // the decay over each half of the window: whether it is exponential
    let t_half = 0.5 * (fit.t0 + report.summary.simulated_time_s);
    for (half, name) in [(false, "first"), (true, "second")] {
        let gamma = fit_damped_cosines(&window_half(&recs, t_half, half), MODES)
            .map_or(f64::NAN, |f| f.modes[0].gamma);
        out.metric(
            &format!("decay_rate_{name}_half"),
            gamma,
            "1/s",
            4,
            &format!(
                "reported: the same fit over t {} {t_half:.2} s",
                if half { "≥" } else { "<" }
            ),
        );
    }

    let k_eff = wave_number(tank.g, m1.omega, tank.depth);
    let l_eff = PI / k_eff;
    let wall = (l_eff - tank.length) / tank.h;
    out.metric(
        "effective_length_error_over_h",
        wall,
        "",
        2,
        &format!(
            "reported: (L_eff − L)/h, L = {} m, h = {} m",
            tank.length, tank.h
        ),
    );

    let amp_ratio: Vec<f64> = xs
        .iter()
        .enumerate()
        .map(|(r, &x)| fit.amplitude(r, 0) / (tank.a1 * (tank.k * (x - tank.x0)).cos()).abs())
        .collect();
    for (r, n) in GAUGES.iter().enumerate() {
        out.metric(
            &format!("{n}_amplitude_over_theory"),
            amp_ratio[r],
            "",
            2,
            "reported: the fitted first mode at t = 0 over a cos(k x)",
        );
    }
    out.metric(
        "omega_third_mode_error",
        100.0 * (m3.omega / tank.omega3 - 1.0),
        "%",
        1,
        &format!("reported; linear theory {:.4} rad/s", tank.omega3),
    );
    out.metric(
        "third_mode_decay_over_viscous_theory",
        m3.gamma / tank.viscous_decay(3.0),
        "",
        1,
        "reported",
    );
    let resid = fit.rms / tank.a1.abs();
    out.metric("fit_residual_over_a", resid, "", 3, &RESIDUAL.limit());
    out.check(
        format!(
            "fit residual rms {:.2e} m over a = {:.4} m: {resid:.3}, {}",
            fit.rms,
            tank.a1,
            RESIDUAL.limit()
        ),
        RESIDUAL.check(resid),
    );
    out.check(
        format!("{} in the fit window: {gaps}, {}", GAPS.name, GAPS.limit()),
        GAPS.check(gaps as f64),
    );

    notes(&tank, &fit, &recs, &mut out);
    out.notes.extend(crate::validate::noise::note(&report));
    plot(ctx, &report.gauges, &fit, &xs, &mut out)?;
    Ok(out)
}

/// The theory and the fit in words, with each gauge fitted alone.
fn notes(tank: &Tank, fit: &DampedFit, recs: &[Record], out: &mut Outcome) {
    out.notes.push(format!(
        "Linear theory: L = {} m, d = {} m, k = π/L = {:.4} 1/m, kd = {:.4}, |g| = {:.4} m/s²: ω₁ = {:.4} rad/s (T₁ = {:.4} s), ω₃ = {:.4} rad/s. Initial first-mode amplitude a = 4 L tan θ / π² = {:.4} m.",
        tank.length, tank.depth, tank.k, tank.k * tank.depth, tank.g, tank.omega1, 2.0 * PI / tank.omega1, tank.omega3, tank.a1
    ));
    out.notes.push(format!(
        "Viscous decay γ_ν = 2 ν k² = {:.4} 1/s (third mode {:.3} 1/s) with ν = {:.3e} m²/s ({}); c0 = {:.3} m/s, h = {} m.",
        tank.viscous_decay(1.0), tank.viscous_decay(3.0), tank.nu, tank.nu_rule, tank.c0, tank.h
    ));
    let [m1, m3] = [fit.modes[0], fit.modes[fit.modes.len() - 1]];
    out.notes.push(format!(
        "Fit (both gauges, modes 1 and 3, offset and drift per gauge) over t ∈ [{:.2}, {:.2}] s, {} samples: ω₁ = {:.5} rad/s, γ₁ = {:.5} 1/s; ω₃ = {:.4} rad/s, γ₃ = {:.4} 1/s; residual rms {:.2e} m.",
        fit.t0, recs.iter().map(|r| r.0[r.0.len() - 1]).fold(0.0, f64::max), fit.samples, m1.omega, m1.gamma, m3.omega, m3.gamma, fit.rms
    ));
    for (r, n) in GAUGES.iter().enumerate() {
        match fit_damped_cosines(&recs[r..=r], MODES) {
            Ok(f) => out.notes.push(format!(
                "Gauge `{n}` alone: ω₁ = {:.5} rad/s ({:+.2} %), γ₁ = {:.5} 1/s.",
                f.modes[0].omega,
                100.0 * (f.modes[0].omega / tank.omega1 - 1.0),
                f.modes[0].gamma
            )),
            Err(e) => out.notes.push(format!("Gauge `{n}` alone: no fit ({e}).")),
        }
    }
}

/// The gauges' records against the fitted model.
fn plot(
    ctx: &Ctx,
    gauges: &sph_sim::output::csv::CsvTable,
    fit: &DampedFit,
    xs: &[f64],
    out: &mut Outcome,
) -> Result<()> {
    let t = gauges.column("t").unwrap_or_default();
    let mut series = Vec::new();
    for (r, n) in GAUGES.iter().enumerate() {
        let eta = gauges.column(&format!("{n}_eta")).unwrap_or_default();
        series.push(Series::new(
            format!("{n}, x = {} m", xs[r]),
            t.iter().copied().zip(eta).collect(),
            Style::Line,
        ));
        series.push(Series::new(
            format!("{n}: fit"),
            t.iter()
                .copied()
                .filter(|&t| t >= fit.t0)
                .map(|t| (t, fit.eval(r, t)))
                .collect(),
            Style::Dashed,
        ));
    }
    let p = Plot {
        file: "gauges.png",
        caption: "Free surface at the gauges and the fitted damped cosines (modes 1 and 3)",
        title: "Sloshing tank: free surface near the walls",
        x: "t (s)",
        y: "η (m)",
    };
    out.plot(ctx, p, &series)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic normal deviate stream (xorshift + Box–Muller).
    struct Noise(u64);

    impl Noise {
        fn uniform(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn normal(&mut self) -> f64 {
            let (u, v) = (self.uniform().max(1e-300), self.uniform());
            (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
        }
    }

    /// Two records as the case makes them: modes 1 and 3, opposite at the two walls, an offset,
    /// a drift, noise of 5 % of the amplitude, slightly uneven sampling.
    fn synthetic(noise: f64, seed: u64) -> Vec<Record> {
        let mut rng = Noise(seed);
        let t: Vec<f64> = (0..920)
            .map(|i| 0.5 + 0.0104 * i as f64 + 0.0003 * (i as f64 * 0.37).sin())
            .collect();
        [(1.0, -0.011), (-1.0, 0.009)]
            .iter()
            .map(|&(s, c)| {
                let y = t
                    .iter()
                    .map(|&t| {
                        c + 2e-4 * t
                            + s * 0.0098 * (-0.03 * t).exp() * (5.3166 * t + 0.2).cos()
                            + s * 0.0011 * (-0.25 * t).exp() * (9.61 * t - 1.0).cos()
                            + noise * rng.normal()
                    })
                    .collect();
                (t.clone(), y)
            })
            .collect()
    }

    #[test]
    fn fit_recovers_a_damped_cosine_with_noise() {
        for seed in [1, 7, 42] {
            let fit = fit_damped_cosines(&synthetic(5e-4, seed), 2).unwrap();
            let (m1, m3) = (fit.modes[0], fit.modes[1]);
            assert!((m1.omega / 5.3166 - 1.0).abs() < 5e-4, "{fit:?}");
            assert!((m1.gamma - 0.03).abs() < 3e-3, "{fit:?}");
            assert!((m3.omega / 9.61 - 1.0).abs() < 5e-3, "{fit:?}");
            assert!((fit.amplitude(0, 0) - 0.0098).abs() < 3e-4, "{fit:?}");
            assert!((fit.rms - 5e-4).abs() < 1e-4, "{fit:?}");
        }
    }

    #[test]
    fn fit_is_exact_without_noise() {
        let fit = fit_damped_cosines(&synthetic(0.0, 1), 2).unwrap();
        assert!((fit.modes[0].omega - 5.3166).abs() < 1e-6, "{fit:?}");
        assert!((fit.modes[0].gamma - 0.03).abs() < 1e-6, "{fit:?}");
        assert!((fit.modes[1].omega - 9.61).abs() < 1e-5, "{fit:?}");
        assert!((fit.modes[1].gamma - 0.25).abs() < 1e-5, "{fit:?}");
        assert!(fit.rms < 1e-8, "{fit:?}");
    }

    #[test]
    fn one_mode_fit_of_one_record() {
        let t: Vec<f64> = (0..600).map(|i| 0.01 * i as f64).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| 0.3 + 2.0 * (-0.2 * t).exp() * (3.0 * t - 0.4).sin())
            .collect();
        let fit = fit_damped_cosines(&[(t.clone(), y.clone())], 1).unwrap();
        assert!((fit.modes[0].omega - 3.0).abs() < 1e-6, "{fit:?}");
        assert!((fit.modes[0].gamma - 0.2).abs() < 1e-6, "{fit:?}");
        assert!((fit.amplitude(0, 0) - 2.0).abs() < 1e-6, "{fit:?}");
        assert!((fit.eval(0, 2.5) - y[250]).abs() < 1e-8);
    }

    #[test]
    fn too_short_a_record_is_refused() {
        let t = vec![0.0, 0.1, 0.2];
        assert!(fit_damped_cosines(&[(t.clone(), t)], 1).is_err());
    }

    #[test]
    fn dispersion_relation_round_trip() {
        let (g, d) = (9.81, 0.5);
        let k = PI;
        let w = linear_omega(g, k, d);
        // T = 1.18 s for the case's tank
        assert!((2.0 * PI / w - 1.1815).abs() < 1e-3, "{w}");
        assert!((wave_number(g, w, d) - k).abs() < 1e-12);
        // deep and shallow limits
        assert!((wave_number(g, 10.0, 100.0) - 100.0 / g).abs() < 1e-9);
        let ws = 0.01 * (g * 0.1f64).sqrt();
        assert!((wave_number(g, ws, 0.1) / 0.01 - 1.0).abs() < 1e-4);
    }
}
