//! `hysing-bubble`: Hysing et al. (2009) test case 1 (the paper's problem 2). The bubble's
//! centre of mass y_c(t), rise velocity v_c(t) (mass-weighted mean vertical velocity) and
//! circularity against the MooNMD reference (`cases/reference/hysing2009_case1_moonmd.csv`).

use super::phases::{interp, run_with_phase_stats};
use super::{Bound, Ctx, Outcome, Plot};
use anyhow::Result;
use sph_cli::plot::{Series, Style};

/// The MAE of the centre of mass against the reference (checked at --full).
const MAE_Y: Bound = Bound::at_most("MAE(y_c)", 0.01, "");
/// The largest rise velocity (checked at --full).
const U_MAX: Bound = Bound::relative("u_max", 0.2417, 3.0);
/// The time of the largest rise velocity (checked at --full).
const T_U_MAX: Bound = Bound::relative("t(u_max)", 0.924, 10.0);
/// The smallest circularity (checked at --full).
const C_MIN: Bound = Bound::relative("c_min", 0.9013, 2.0);
/// The centre of mass at t = 3 (checked at the coarse resolution).
const Y_END: Bound = Bound::relative("y_c(3)", 1.0817, 10.0);
/// The time of the smallest circularity in the reference (reported, not checked).
const T_C_MIN: f64 = 1.9;

/// Time series of the bubble: time, circularity, centre of mass and rise velocity (of the run
/// or of the reference).
struct Curves {
    t: Vec<f64>,
    circ: Vec<f64>,
    yc: Vec<f64>,
    vc: Vec<f64>,
}

/// What is compared with the reference.
struct Figures {
    mae_y: f64,
    mae_v: f64,
    umax: f64,
    t_umax: f64,
    cmin: f64,
    t_cmin: f64,
    y_end: f64,
}

/// Mean |sim(t_ref) − ref| over the reference times the run covers.
fn mae(t: &[f64], sim: &[f64], rt: &[f64], refv: &[f64]) -> f64 {
    let mut s = 0.0;
    let mut n = 0;
    for (k, &tr) in rt.iter().enumerate() {
        if let Some(v) = interp(t, sim, tr) {
            s += (v - refv[k]).abs();
            n += 1;
        }
    }
    s / n.max(1) as f64
}

fn figures(sim: &Curves, reference: &Curves) -> Figures {
    let (t, vc, circ) = (&sim.t, &sim.vc, &sim.circ);
    let (kmax, &umax) =
        vc.iter().enumerate().fold(
            (0, &f64::NEG_INFINITY),
            |a, b| if *b.1 > *a.1 { b } else { a },
        );
    // the first sample's contour is the initial disc (circularity ≈ 1); skip t = 0
    let (kmin, &cmin) = circ
        .iter()
        .enumerate()
        .skip(1)
        .fold((0, &f64::INFINITY), |a, b| if *b.1 < *a.1 { b } else { a });
    Figures {
        mae_y: mae(t, &sim.yc, &reference.t, &reference.yc),
        mae_v: mae(t, vc, &reference.t, &reference.vc),
        umax,
        t_umax: t.get(kmax).copied().unwrap_or(f64::NAN),
        cmin,
        t_cmin: t.get(kmin).copied().unwrap_or(f64::NAN),
        y_end: *sim.yc.last().unwrap_or(&f64::NAN),
    }
}

fn metrics(f: &Figures, out: &mut Outcome) {
    out.metric(
        "mae_centre_of_mass",
        f.mae_y,
        "",
        4,
        &format!("{} at --full; the paper: 0.09", MAE_Y.limit()),
    )
    .against(0.0);
    out.metric("mae_rise_velocity", f.mae_v, "", 4, "reported")
        .against(0.0);
    let at_full = |b: &Bound| format!("{} at --full", b.plus_minus());
    out.metric("u_max", f.umax, "", 4, &at_full(&U_MAX))
        .against(U_MAX.target);
    out.metric("t_u_max", f.t_umax, "", 3, &at_full(&T_U_MAX))
        .against(T_U_MAX.target);
    out.metric("c_min", f.cmin, "", 4, &at_full(&C_MIN))
        .against(C_MIN.target);
    out.metric(
        "t_c_min",
        f.t_cmin,
        "",
        3,
        &format!("reported ({T_C_MIN} in the reference)"),
    )
    .against(T_C_MIN);
    out.metric(
        "y_c_at_3",
        f.y_end,
        "",
        4,
        &format!("{} (CI coarse: ± {} %)", Y_END.target, Y_END.tolerance),
    )
    .against(Y_END.target);
}

/// The checks of this resolution: the reference's figures at --full, the end of the rise
/// coarse.
fn checks(full: bool, f: &Figures, out: &mut Outcome) {
    let checked: &[(&Bound, f64, usize)] = if full {
        &[
            (&MAE_Y, f.mae_y, 4),
            (&U_MAX, f.umax, 4),
            (&T_U_MAX, f.t_umax, 3),
            (&C_MIN, f.cmin, 4),
        ]
    } else {
        &[(&Y_END, f.y_end, 4)]
    };
    for &(b, v, decimals) in checked {
        out.check(format!("{}: {v:.decimals$}", b.describe()), b.check(v));
    }
}

/// The run's curve and the reference's in one plot.
fn plot(
    ctx: &Ctx,
    out: &mut Outcome,
    what: &str,
    y: &str,
    sim: (&[f64], &[f64]),
    reference: (&[f64], &[f64]),
) -> Result<()> {
    let series = [
        Series {
            label: format!("SPH, dx = {}", ctx.case.fluid.dx),
            points: sim.0.iter().copied().zip(sim.1.iter().copied()).collect(),
            style: Style::Line,
        },
        Series {
            label: "Hysing et al. (2009), MooNMD".into(),
            points: reference
                .0
                .iter()
                .copied()
                .zip(reference.1.iter().copied())
                .collect(),
            style: Style::Dashed,
        },
    ];
    let file = format!("{}.png", what.replace(' ', "_"));
    let mut caption = format!("{what} against the reference");
    caption[..1].make_ascii_uppercase();
    let title = format!("Rising bubble: {what}");
    let plot = Plot {
        file: &file,
        caption: &caption,
        title: &title,
        x: "t",
        y,
    };
    out.plot(ctx, plot, &series)
}

/// Runs `hysing-bubble` (the case of `ctx`) and returns its outcome.
pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let (report, stats) = run_with_phase_stats(case, &ctx.dir.join("run"), ctx.threads, 1)?;
    let rows = ctx.read_reference("hysing2009_case1_moonmd.csv")?;
    let column = |k: usize| rows.iter().map(|r| r[k]).collect::<Vec<f64>>();
    let reference = Curves {
        t: column(0),
        circ: column(1),
        yc: column(2),
        vc: column(3),
    };
    let sim = Curves {
        t: stats.iter().map(|s| s.t).collect(),
        circ: stats.iter().map(|s| s.circularity).collect(),
        yc: stats.iter().map(|s| s.z_centre).collect(),
        vc: stats.iter().map(|s| s.rise_velocity).collect(),
    };
    let f = figures(&sim, &reference);
    let mut out = Outcome::new(report.summary);
    metrics(&f, &mut out);
    checks(ctx.full, &f, &mut out);
    for (what, y, s, r) in [
        ("centre of mass", "y_c", &sim.yc, &reference.yc),
        ("rise velocity", "v_c", &sim.vc, &reference.vc),
        ("circularity", "circularity", &sim.circ, &reference.circ),
    ] {
        plot(ctx, &mut out, what, y, (&sim.t, s), (&reference.t, r))?;
    }
    Ok(out)
}
