//! `floating-waves` and `floating-waves-moored` (issue 16): the 2D ship section of Sundsdal,
//! Greco, Hanssen & Lugni (2025) in regular beam waves against the heave and roll responses of
//! their series 6, sway restrained (`cases/reference/sundsdal2025_rao_sway_fixed.csv`), or of
//! their series 3, free in sway on soft springs (`sundsdal2025_rao_free.csv`; both derived from
//! their CC0 data set with its citation by `sundsdal2025_rao.py`): the case's body picks the
//! series by whether its surge (sway in their axes) is free. The sway amplitude and the lines'
//! tensions are reported (the tables derived from the data set hold neither).
//!
//! The experiment's responses are amplitudes over the incident wave amplitude ζa measured
//! where the model stands in calibration runs without it: heave ζ3/ζa and roll ξ5/(k ζa),
//! k = ω²/g (the data set's deep-water wave number). Here the incident wave is measured in the
//! run itself, because the numerical flume loses height between its paddle and the section: the
//! two gauges `far` and `near` in front of the section are split into the wave travelling to
//! the section and the wave it reflects by the two-gauge method of Goda & Suzuki (1976, at the
//! linear wave number of the case's depth). The amplitudes are the first harmonics at the
//! paddle's frequency over whole periods of one window:
//!
//! - at the section, the window opens [`SETTLE_PERIODS`] periods after the first fully ramped wave can have
//!   reached it (the ramp, then the travel at the group velocity) and spans
//!   [`PERIODS`] periods; it must end before the wave the section reflects, reflected again by
//!   the paddle (a piston reflects all of it), comes back to the section;
//! - at the gauges, the same window earlier by the travel time from the `near` gauge to the
//!   section, so that the incident wave measured is the one that then meets the section.
//!
//! Both responses are compared with the experiment at the case's period and height.

use super::waves::{column, fourier, gauge_x, goda_suzuki, regular_paddle, RegularWave};
use super::{Bound, ByResolution, Ctx, Outcome, Plot};
use anyhow::{bail, Context, Result};
use sph_boundaries::wavemaker::LinearWave;
use sph_case::BodyMotionSpec;
use sph_cli::plot::{Series, Style};
use std::f64::consts::PI;

/// Whole wave periods in the measuring window.
const PERIODS: f64 = 3.0;

/// Periods after the first fully ramped wave reaches the section before the window opens: the
/// section's own transients must have died out. Its free decay in `floating-decay` at 10 and
/// 20 particles across the draught has logarithmic decrements of 0.76–0.86 in heave and
/// 0.68–1.07 in roll per period (damping ratios 0.11–0.17, time constants 1/(ζω) of 1.4–1.9 s
/// at this wave's ω), so five periods (5.8 s) leave 2–5 % of a start-up transient.
const SETTLE_PERIODS: f64 = 5.0;

/// The heave response against the experiment's (%): the 10 % at the full resolution.
/// The coarse run (Δx = 0.04 m) has the section only 5 h wide and 2.5 h deep, floating about
/// 10 mm high, and the wave 0.6 Δx high: it misses by about half (docs/validation.md), and its
/// bound only catches a section that does not respond or a wave that did not arrive.
const HEAVE: ByResolution = ByResolution {
    full: Bound::within("heave response error", 0.0, 10.0, "%"),
    coarse: Bound::within("heave response error", 0.0, 70.0, "%"),
};

/// The roll response against the experiment's (%).
const ROLL: ByResolution = ByResolution {
    full: Bound::within("roll response error", 0.0, 10.0, "%"),
    coarse: Bound::within("roll response error", 0.0, 70.0, "%"),
};

/// Slack of the comparison of window times (s): rounding only.
const TIME_SLACK: f64 = 1e-9;

/// A row of the experiment's table.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Measured {
    /// Wave period (s).
    period: f64,
    /// Nominal wave height (m).
    height: f64,
    /// Incident amplitude at the model (m).
    zeta: f64,
    /// Heave response ζ3/ζa.
    heave: f64,
    /// Roll response ξ5/(k ζa).
    roll: f64,
}

/// The row of `rows` (the columns of `sundsdal2025_rao_sway_fixed.csv`) at the period and
/// nominal height of the case (within 1 ms and 1 mm).
fn measured_at(rows: &[Vec<f64>], period: f64, height: f64) -> Option<Measured> {
    rows.iter().find_map(|r| match r.as_slice() {
        [t, h, zeta, _, _, heave, roll, ..]
            if (t - period).abs() < 1e-3 && (h - height).abs() < 1e-3 =>
        {
            Some(Measured {
                period: *t,
                height: *h,
                zeta: *zeta,
                heave: *heave,
                roll: *roll,
            })
        }
        _ => None,
    })
}

/// The amplitude of the first harmonic at ω of `v(t)` over [t0, t1], about the mean of its
/// samples there (so that a window a sample short of whole periods leaks nothing of the mean).
fn amplitude(t: &[f64], v: &[f64], omega: f64, t0: f64, t1: f64) -> f64 {
    let inside: Vec<f64> = t
        .iter()
        .zip(v)
        .filter(|(&t, v)| t >= t0 && t <= t1 && v.is_finite())
        .map(|(_, &v)| v)
        .collect();
    let mean = inside.iter().sum::<f64>() / inside.len().max(1) as f64;
    let about: Vec<f64> = v.iter().map(|v| v - mean).collect();
    let (re, im) = fourier(t, &about, omega, t0, t1);
    re.hypot(im)
}

/// The measuring windows of the case.
#[derive(Clone, Copy, Debug)]
struct Windows {
    /// At the section (s).
    start: f64,
    end: f64,
    /// When the wave the section reflects, reflected by the paddle, reaches the section (s).
    rereflected: f64,
    /// The shift of the gauges' window (s, earlier).
    lead: f64,
}

/// Runs `floating-waves` (the case of `ctx`) and returns its outcome.
pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let case = &ctx.case;
    let Some(body) = case.geometry.bodies.first() else {
        bail!("the case has no body in geometry.bodies");
    };
    let BodyMotionSpec::Floating(floating) = &body.motion else {
        bail!("body {} is not floating", body.name);
    };
    let (table, series) = if floating.surge {
        ("sundsdal2025_rao_free.csv", 3)
    } else {
        ("sundsdal2025_rao_sway_fixed.csv", 6)
    };
    let name = &body.name;
    let (
        paddle,
        RegularWave {
            height,
            period,
            ramp_periods,
        },
    ) = regular_paddle(case, "section's flume")?;
    let rows = ctx.read_reference(table)?;
    let Some(exp) = measured_at(&rows, period, height) else {
        bail!(
            "{table} has no row at T = {period} s, H = {height} m: the case's paddle must make \
             one of the experiment's waves (series {series})"
        );
    };
    let g = case.gravity_magnitude();
    let depth = case.paddle_depth(&paddle);
    let w = LinearWave::new(period, depth, g);
    let omega = 2.0 * PI / period;
    let (xb, _) = case.body_outline(body).centroid();
    let (x_far, x_near) = (gauge_x(case, "far")?, gauge_x(case, "near")?);
    let x_behind = gauge_x(case, "behind")?;
    let travel = (xb - paddle.x) / w.group_velocity;
    let start = (ramp_periods + SETTLE_PERIODS) * period + travel;
    let win = Windows {
        start,
        end: start + PERIODS * period,
        rereflected: 3.0 * travel,
        lead: (xb - x_near) / w.group_velocity,
    };

    let report = ctx.run_or_reuse(case)?;
    let end = report.summary.simulated_time_s;
    let col = |c: &str| {
        report
            .bodies
            .column(c)
            .with_context(|| format!("column {c} missing from bodies.csv"))
    };
    let t = col("t")?;
    let heave = col(&format!("{name}_z"))?;
    let roll = col(&format!("{name}_angle_deg"))?;
    let tg = column(&report.gauges, "t")?;
    let eta_far = column(&report.gauges, "far_eta")?;
    let eta_near = column(&report.gauges, "near_eta")?;
    let eta_behind = column(&report.gauges, "behind_eta")?;

    let mut out = Outcome::new(report.summary.clone());
    // the incident wave, split from the section's reflection
    let (g0, g1) = (win.start - win.lead, win.end - win.lead);
    let (k_r, h_inc, _) = goda_suzuki(&tg, &eta_far, &eta_near, x_far, x_near, w.k, omega, g0, g1);
    let zeta = 0.5 * h_inc;
    out.metric(
        "incident_amplitude",
        1000.0 * zeta,
        "mm",
        2,
        &format!(
            "reported: Goda & Suzuki at x = {x_far} and {x_near} m (the paddle's H/2 = {} mm; \
             the experiment's ζa = {} mm)",
            500.0 * height,
            1000.0 * exp.zeta
        ),
    )
    .against(500.0 * height);
    out.metric(
        "reflection_coefficient",
        k_r,
        "",
        2,
        "reported: the reflected over the incident amplitude in front of the section",
    );
    // over the section's window: the wave then at `behind` left the section a little earlier,
    // already in the steady state (the window opens periods after it could be)
    let a_behind = amplitude(&tg, &eta_behind, omega, win.start, win.end);
    out.metric(
        "transmission_coefficient",
        a_behind / zeta,
        "",
        2,
        &format!("reported: the first harmonic at x = {x_behind} m over the incident amplitude"),
    );

    let a_heave = amplitude(&t, &heave, omega, win.start, win.end);
    let a_roll = amplitude(&t, &roll, omega, win.start, win.end).to_radians();
    let k0 = omega * omega / g;
    let responses = [
        ("heave", a_heave / zeta, exp.heave, &HEAVE, "ζ3/ζa"),
        ("roll", a_roll / (k0 * zeta), exp.roll, &ROLL, "ξ5/(k ζa)"),
    ];
    out.metric(
        "heave_amplitude",
        1000.0 * a_heave,
        "mm",
        2,
        "reported: first harmonic",
    );
    out.metric(
        "roll_amplitude",
        a_roll.to_degrees(),
        "°",
        2,
        "reported: first harmonic",
    );
    // how steady the motions are: the last half of the window against the first
    let mid = 0.5 * (win.start + win.end);
    for (what, v) in [("heave", &heave), ("roll", &roll)] {
        let first = amplitude(&t, v, omega, win.start, mid);
        let last = amplitude(&t, v, omega, mid, win.end);
        out.metric(
            &format!("{what}_growth"),
            100.0 * (last / first - 1.0),
            "%",
            0,
            "reported: the amplitude over the window's second half against its first (0 when steady)",
        );
    }
    for (what, value, reference, bound, def) in responses {
        let err = 100.0 * (value / reference - 1.0);
        out.metric(
            &format!("{what}_response"),
            value,
            "",
            3,
            &format!("{def}; experiment: {reference}"),
        )
        .against(reference);
        out.metric(
            &format!("{what}_response_error"),
            err,
            "%",
            1,
            &bound.targets(&format!(
                "against series {series} of Sundsdal et al. (2025)"
            )),
        )
        .against(0.0);
        let b = bound.at(ctx.full);
        out.check(
            format!(
                "{what} response {def} = {value:.3} against the experiment's {reference} at \
                 T = {} s, H = {} m: {err:+.1} %, {}",
                exp.period,
                exp.height,
                b.limit()
            ),
            b.check(err),
        );
    }
    let sway = col(&format!("{name}_x"))?;
    if floating.surge {
        out.metric(
            "sway_amplitude",
            1000.0 * amplitude(&t, &sway, omega, win.start, win.end),
            "mm",
            2,
            "reported: first harmonic (not tabulated by the experiment)",
        );
    }
    for i in 0..floating.lines.len() {
        let tension = col(&format!("{name}_line{i}_tension"))?;
        out.metric(
            &format!("line{i}_tension_amplitude"),
            amplitude(&t, &tension, omega, win.start, win.end),
            "N/m",
            2,
            "reported: first harmonic",
        );
    }
    out.check(
        format!(
            "window t ∈ [{:.2}, {:.2}] s ({PERIODS} periods) within the run (to {end:.2} s) and \
             before the wave reflected by the section and then by the paddle returns ({:.2} s)",
            win.start, win.end, win.rereflected
        ),
        win.end <= end + TIME_SLACK && win.end <= win.rereflected + TIME_SLACK,
    );
    out.notes.push(format!(
        "Linear theory at d = {depth} m, T = {period} s: k = {:.4} 1/m, L = {:.3} m, c_g = {:.4} \
         m/s; the roll response uses the deep-water k = ω²/g = {k0:.4} 1/m, as the experiment's \
         table does. The experiment's camera and accelerometer amplitudes differ by +6 to +28 % \
         in heave (cases/reference/sundsdal2025_rao_sway_fixed.csv): its heave response is \
         uncertain by about that much.",
        w.k, w.length, w.group_velocity
    ));

    let line = |label: &str, tt: &[f64], v: &[f64], scale: f64| Series {
        label: label.into(),
        points: tt.iter().zip(v).map(|(&t, &v)| (t, scale * v)).collect(),
        style: Style::Line,
    };
    let mut motions = vec![
        line("heave (mm)", &t, &heave, 1000.0),
        line("roll (°)", &t, &roll, 1.0),
    ];
    if floating.surge {
        motions.push(line("sway (mm)", &t, &sway, 1000.0));
    }
    out.plot(
        ctx,
        Plot {
            file: "motions.png",
            caption: &format!(
                "Motions of the section; the window is t ∈ [{:.2}, {:.2}] s",
                win.start, win.end
            ),
            title: "Section in regular waves: motions",
            x: "t (s)",
            y: "heave (mm), roll (°), sway (mm)",
        },
        &motions,
    )?;
    out.plot(
        ctx,
        Plot {
            file: "gauges.png",
            caption: "Free surface in front of and behind the section",
            title: "Section in regular waves: gauges",
            x: "t (s)",
            y: "η (mm)",
        },
        &[
            line("far", &tg, &eta_far, 1000.0),
            line("near", &tg, &eta_near, 1000.0),
            line("behind", &tg, &eta_behind, 1000.0),
        ],
    )?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_experiment_row_is_found_by_period_and_height() {
        let rows = vec![
            vec![1.21, 0.024, 0.01195, 0.019, 13.4, 1.5886, 7.1088, 2.0],
            vec![1.072, 0.024, 0.01183, 0.0136, 5.0, 1.1521, 2.1181, 2.0],
        ];
        let m = measured_at(&rows, 1.072, 0.024).unwrap();
        assert_eq!((m.heave, m.roll, m.zeta), (1.1521, 2.1181, 0.01183));
        assert_eq!(measured_at(&rows, 1.072, 0.04), None);
        assert_eq!(measured_at(&rows, 1.1, 0.024), None);
    }

    #[test]
    fn amplitude_of_a_shifted_sine_over_whole_periods() {
        let omega = 2.0 * PI / 1.072;
        let t: Vec<f64> = (0..3000).map(|k| k as f64 * 0.01).collect();
        let v: Vec<f64> = t
            .iter()
            .map(|&t| 0.3 + 0.0137 * (omega * t + 0.4).sin() + 0.002 * (2.0 * omega * t).cos())
            .collect();
        let a = amplitude(&t, &v, omega, 5.0, 5.0 + 4.0 * 1.072);
        // the samples span the window less a part of one interval: 0.5 % at 0.01 s
        assert!((a - 0.0137).abs() < 0.005 * 0.0137, "{a}");
    }
}
