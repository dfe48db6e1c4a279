//! `hysing-bubble`: Hysing et al. (2009) test case 1 (the paper's problem 2). The bubble's
//! centre of mass y_c(t), rise velocity v_c(t) (mass-weighted mean vertical velocity) and
//! circularity against the MooNMD reference (`cases/reference/hysing2009_case1_moonmd.csv`).

use super::phases::{interp, run_with_phase_stats};
use super::{Check, Ctx, Metric, Outcome};
use anyhow::{Context, Result};
use sph_cli::plot::{line_plot, Series, Style};
use sph_sim::output::csv::read_csv;

pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let (report, stats) = run_with_phase_stats(case, &ctx.dir.join("run"), ctx.threads, 1)?;
    let path = ctx.reference("hysing2009_case1_moonmd.csv");
    let (_, rows) = read_csv(&path).with_context(|| format!("reading {}", path.display()))?;
    let (rt, rc, ry, rv): (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) = (
        rows.iter().map(|r| r[0]).collect(),
        rows.iter().map(|r| r[1]).collect(),
        rows.iter().map(|r| r[2]).collect(),
        rows.iter().map(|r| r[3]).collect(),
    );
    let t: Vec<f64> = stats.iter().map(|s| s.t).collect();
    let yc: Vec<f64> = stats.iter().map(|s| s.z_centre).collect();
    let vc: Vec<f64> = stats.iter().map(|s| s.rise_velocity).collect();
    let circ: Vec<f64> = stats.iter().map(|s| s.circularity).collect();
    let mae = |sim: &[f64], refv: &[f64]| {
        let mut s = 0.0;
        let mut n = 0;
        for (k, &tr) in rt.iter().enumerate() {
            if let Some(v) = interp(&t, sim, tr) {
                s += (v - refv[k]).abs();
                n += 1;
            }
        }
        s / n.max(1) as f64
    };
    let mae_y = mae(&yc, &ry);
    let mae_v = mae(&vc, &rv);
    let (kmax, &umax) =
        vc.iter().enumerate().fold(
            (0, &f64::NEG_INFINITY),
            |a, b| if *b.1 > *a.1 { b } else { a },
        );
    let t_umax = t.get(kmax).copied().unwrap_or(f64::NAN);
    // the first sample's contour is the initial disc (circularity ≈ 1); skip t = 0
    let (kmin, &cmin) = circ
        .iter()
        .enumerate()
        .skip(1)
        .fold((0, &f64::INFINITY), |a, b| if *b.1 < *a.1 { b } else { a });
    let t_cmin = t.get(kmin).copied().unwrap_or(f64::NAN);
    let y_end = *yc.last().unwrap_or(&f64::NAN);
    let mut out = Outcome {
        summary: Some(report.summary),
        ..Default::default()
    };
    let m = &mut out.metrics;
    m.push(Metric::new(
        "mae_centre_of_mass",
        mae_y,
        "",
        4,
        "≤ 0.01 at --full; the paper: 0.09",
    ));
    m.push(Metric::new("mae_rise_velocity", mae_v, "", 4, "reported"));
    m.push(Metric::new("u_max", umax, "", 4, "0.2417 ± 3 % at --full"));
    m.push(Metric::new(
        "t_u_max",
        t_umax,
        "",
        3,
        "0.924 ± 10 % at --full",
    ));
    m.push(Metric::new("c_min", cmin, "", 4, "0.9013 ± 2 % at --full"));
    m.push(Metric::new(
        "t_c_min",
        t_cmin,
        "",
        3,
        "reported (1.9 in the reference)",
    ));
    m.push(Metric::new(
        "y_c_at_3",
        y_end,
        "",
        4,
        "1.0817 (CI coarse: ± 10 %)",
    ));
    if ctx.full {
        out.checks.push(Check::new(
            format!("MAE(y_c) ≤ 0.01: {mae_y:.4}"),
            mae_y <= 0.01,
        ));
        out.checks.push(Check::new(
            format!("u_max within 3 % of 0.2417: {umax:.4}"),
            (umax / 0.2417 - 1.0).abs() <= 0.03,
        ));
        out.checks.push(Check::new(
            format!("t(u_max) within 10 % of 0.924: {t_umax:.3}"),
            (t_umax / 0.924 - 1.0).abs() <= 0.10,
        ));
        out.checks.push(Check::new(
            format!("c_min within 2 % of 0.9013: {cmin:.4}"),
            (cmin / 0.9013 - 1.0).abs() <= 0.02,
        ));
    } else {
        out.checks.push(Check::new(
            format!("y_c(3) within 10 % of 1.0817: {y_end:.4}"),
            (y_end / 1.0817 - 1.0).abs() <= 0.10,
        ));
    }
    let plot = |file: &str, title: &str, ylab: &str, sim: &[f64], refv: &[f64]| {
        line_plot(
            &ctx.dir.join(file),
            title,
            "t",
            ylab,
            &[
                Series {
                    label: format!("SPH, dx = {}", case.fluid.dx),
                    points: t.iter().copied().zip(sim.iter().copied()).collect(),
                    style: Style::Line,
                },
                Series {
                    label: "Hysing et al. (2009), MooNMD".into(),
                    points: rt.iter().copied().zip(refv.iter().copied()).collect(),
                    style: Style::Dashed,
                },
            ],
        )
    };
    plot(
        "centre_of_mass.png",
        "Rising bubble: centre of mass",
        "y_c",
        &yc,
        &ry,
    )?;
    plot(
        "rise_velocity.png",
        "Rising bubble: rise velocity",
        "v_c",
        &vc,
        &rv,
    )?;
    plot(
        "circularity.png",
        "Rising bubble: circularity",
        "circularity",
        &circ,
        &rc,
    )?;
    for (c, f) in [
        ("Centre of mass against the reference", "centre_of_mass.png"),
        ("Rise velocity against the reference", "rise_velocity.png"),
        ("Circularity against the reference", "circularity.png"),
    ] {
        out.plots.push((c.into(), f.into()));
    }
    Ok(out)
}
