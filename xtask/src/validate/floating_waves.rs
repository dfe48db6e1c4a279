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

use super::waves::{amplitude, column, gauge_x, goda_suzuki, regular_paddle, RegularWave};
use super::{Bound, ByResolution, Ctx, Outcome, Plot};
use anyhow::{anyhow, bail, Result};
use sph_boundaries::wavemaker::LinearWave;
use sph_case::{BodyMotionSpec, Floating};
use sph_cli::plot::{Series, Style};
use sph_sim::RunReport;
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

/// What the case sets up: its section, the experiment's row it is compared with, its wave and
/// gauges, and the measuring windows.
struct Section<'a> {
    /// The body's name (the prefix of its columns in `bodies.csv`).
    name: &'a str,
    /// Its freedoms and lines; `None` for a section held still (`motion: Fixed`, set to
    /// measure the waves a rigid section reflects and transmits: no responses then).
    floating: Option<&'a Floating>,
    /// The experiment's series (3: free in sway, 6: restrained or held).
    series: u32,
    exp: Measured,
    /// Gravity (m/s²) and the still depth at the paddle (m).
    g: f64,
    depth: f64,
    /// The paddle's nominal height (m) and period (s).
    height: f64,
    period: f64,
    omega: f64,
    wave: LinearWave,
    /// The gauges' places (m).
    x_far: f64,
    x_near: f64,
    x_behind: f64,
    win: Windows,
}

impl<'a> Section<'a> {
    /// Reads the section, the series its freedom picks, the experiment's row at the paddle's
    /// wave, and the windows from the case.
    fn of(ctx: &'a Ctx) -> Result<Self> {
        let case = &ctx.case;
        let Some(body) = case.geometry.bodies.first() else {
            bail!("the case has no body in geometry.bodies");
        };
        let floating = match &body.motion {
            BodyMotionSpec::Floating(f) => Some(f),
            BodyMotionSpec::Fixed => None,
            _ => bail!(
                "body {} is neither floating nor fixed: the section's responses need it free, \
                 its reflection alone needs it held",
                body.name
            ),
        };
        let (table, series) = if floating.is_some_and(|f| f.surge) {
            ("sundsdal2025_rao_free.csv", 3)
        } else {
            ("sundsdal2025_rao_sway_fixed.csv", 6)
        };
        let (paddle, wave): (_, RegularWave) = regular_paddle(case, "section's flume")?;
        let (height, period) = (wave.height, wave.period);
        let rows = ctx.read_reference(table)?;
        let Some(exp) = measured_at(&rows, period, height) else {
            bail!(
                "{table} has no row at T = {period} s, H = {height} m: the case's paddle must \
                 make one of the experiment's waves (series {series})"
            );
        };
        let g = case.gravity_magnitude();
        let depth = case.paddle_depth(&paddle);
        let ramp_periods = wave.ramp_periods;
        let wave = LinearWave::new(period, depth, g);
        let (xb, _) = case.body_outline(body).centroid();
        let x_near = gauge_x(case, "near")?;
        let travel = (xb - paddle.x) / wave.group_velocity;
        let start = (ramp_periods + SETTLE_PERIODS) * period + travel;
        Ok(Self {
            name: &body.name,
            floating,
            series,
            exp,
            g,
            depth,
            height,
            period,
            omega: 2.0 * PI / period,
            wave,
            x_far: gauge_x(case, "far")?,
            x_near,
            x_behind: gauge_x(case, "behind")?,
            win: Windows {
                start,
                end: start + PERIODS * period,
                rereflected: 3.0 * travel,
                lead: (xb - x_near) / wave.group_velocity,
            },
        })
    }

    /// The first harmonic of `v(t)` at the wave's frequency over the section's window.
    fn amplitude(&self, t: &[f64], v: &[f64]) -> f64 {
        amplitude(t, v, self.omega, self.win.start, self.win.end)
    }
}

/// The section's motions in a run.
struct Motions {
    /// The bodies' times (s), the section's heave (m), roll (°) and sway (m).
    t: Vec<f64>,
    heave: Vec<f64>,
    roll: Vec<f64>,
    sway: Vec<f64>,
}

impl Motions {
    fn of(report: &RunReport, name: &str) -> Result<Self> {
        let body = |c: &str| bodies_column(report, &format!("{name}_{c}"));
        Ok(Self {
            t: bodies_column(report, "t")?,
            heave: body("z")?,
            roll: body("angle_deg")?,
            sway: body("x")?,
        })
    }
}

/// The run's gauges the measurement reads.
struct Records {
    /// The gauges' times (s) and surface elevations (m).
    tg: Vec<f64>,
    eta_far: Vec<f64>,
    eta_near: Vec<f64>,
    eta_behind: Vec<f64>,
}

impl Records {
    fn of(report: &RunReport) -> Result<Self> {
        Ok(Self {
            tg: column(&report.gauges, "t")?,
            eta_far: column(&report.gauges, "far_eta")?,
            eta_near: column(&report.gauges, "near_eta")?,
            eta_behind: column(&report.gauges, "behind_eta")?,
        })
    }
}

/// The column `name` of the run's `bodies.csv`.
fn bodies_column(report: &RunReport, name: &str) -> Result<Vec<f64>> {
    report
        .bodies
        .column(name)
        .ok_or_else(|| anyhow!("no column `{name}` in bodies.csv"))
}

/// Runs `floating-waves` (the case of `ctx`) and returns its outcome.
pub fn run_case(ctx: &Ctx) -> Result<Outcome> {
    let s = Section::of(ctx)?;
    let report = ctx.run_or_reuse(&ctx.case)?;
    let r = Records::of(&report)?;
    let mut out = Outcome::new(report.summary.clone());
    let zeta = incident_wave(&mut out, &s, &r);
    let motions = match s.floating {
        Some(floating) => {
            let m = Motions::of(&report, s.name)?;
            responses(&mut out, ctx, &s, floating, &m, zeta);
            moorings(&mut out, &s, floating, &m, &report)?;
            Some(m)
        }
        None => {
            out.notes.push(format!(
                "The section {} is held (motion Fixed): only the waves it reflects and \
                 transmits are measured, and none of the experiment's responses.",
                s.name
            ));
            None
        }
    };
    let win = s.win;
    let end = report.summary.simulated_time_s;
    out.check(
        format!(
            "window t ∈ [{:.2}, {:.2}] s ({PERIODS} periods) within the run (to {end:.2} s) and \
             before the wave reflected by the section and then by the paddle returns ({:.2} s)",
            win.start, win.end, win.rereflected
        ),
        win.end <= end + TIME_SLACK && win.end <= win.rereflected + TIME_SLACK,
    );
    out.notes.push(format!(
        "Linear theory at d = {} m, T = {} s: k = {:.4} 1/m, L = {:.3} m, c_g = {:.4} m/s; the \
         roll response uses the deep-water k = ω²/g = {:.4} 1/m, as the experiment's table \
         does. The experiment's camera and accelerometer amplitudes differ by +6 to +28 % in \
         heave (cases/reference/sundsdal2025_rao_sway_fixed.csv): its heave response is \
         uncertain by about that much.",
        s.depth,
        s.period,
        s.wave.k,
        s.wave.length,
        s.wave.group_velocity,
        s.omega * s.omega / s.g
    ));
    plots(&mut out, ctx, &s, &r, motions.as_ref())?;
    Ok(out)
}

/// The incident wave in front of the section, split from the section's reflection (Goda &
/// Suzuki), and the wave behind it: reports the incident amplitude and the reflection and
/// transmission coefficients, and returns the incident amplitude ζa (m).
fn incident_wave(out: &mut Outcome, s: &Section, r: &Records) -> f64 {
    let (x_far, x_near, win) = (s.x_far, s.x_near, s.win);
    let (g0, g1) = (win.start - win.lead, win.end - win.lead);
    let (k_r, h_inc, _) = goda_suzuki(
        &r.tg,
        &r.eta_far,
        &r.eta_near,
        x_far,
        x_near,
        s.wave.k,
        s.omega,
        g0,
        g1,
    );
    let zeta = 0.5 * h_inc;
    out.metric(
        "incident_amplitude",
        1000.0 * zeta,
        "mm",
        2,
        &format!(
            "reported: Goda & Suzuki at x = {x_far} and {x_near} m (the paddle's H/2 = {} mm; \
             the experiment's ζa = {} mm)",
            500.0 * s.height,
            1000.0 * s.exp.zeta
        ),
    )
    .against(500.0 * s.height);
    out.metric(
        "reflection_coefficient",
        k_r,
        "",
        2,
        "reported: the reflected over the incident amplitude in front of the section",
    );
    // over the section's window: the wave then at `behind` left the section a little earlier,
    // already in the steady state (the window opens periods after it could be)
    let k_t = s.amplitude(&r.tg, &r.eta_behind) / zeta;
    out.metric(
        "transmission_coefficient",
        k_t,
        "",
        2,
        &format!(
            "reported: the first harmonic at x = {} m over the incident amplitude",
            s.x_behind
        ),
    );
    out.metric(
        "energy_balance",
        k_r * k_r + k_t * k_t,
        "",
        2,
        "reported: K_r² + K_t², the share of the incident wave's energy flux reflected or \
         transmitted (1 where nothing is lost at the section or on the way to the gauges)",
    );
    zeta
}

/// One of the section's motions as `responses` measures it.
struct Freedom<'a> {
    what: &'static str,
    /// whether the case leaves it free (a held motion has no response)
    free: bool,
    record: &'a [f64],
    /// its first-harmonic amplitude as reported, with its unit
    shown: (f64, &'static str),
    /// the response operator's value and the experiment's
    response: f64,
    reference: f64,
    bound: &'static ByResolution,
    def: &'static str,
}

impl Freedom<'_> {
    /// The response against the experiment's, its error and the bound's check.
    fn compare(&self, out: &mut Outcome, ctx: &Ctx, s: &Section) {
        let Freedom {
            what,
            response: value,
            reference,
            bound,
            def,
            ..
        } = *self;
        let (exp, series) = (s.exp, s.series);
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
}

/// The heave and roll amplitudes, their growth over the window, and their responses to the
/// incident amplitude `zeta` (m) against the experiment's, with the bounds' checks: of the
/// motions that are free (`floating.heave`, `floating.pitch`; a held one has no response).
fn responses(
    out: &mut Outcome,
    ctx: &Ctx,
    s: &Section,
    floating: &Floating,
    r: &Motions,
    zeta: f64,
) {
    let a_heave = s.amplitude(&r.t, &r.heave);
    let a_roll = s.amplitude(&r.t, &r.roll).to_radians();
    let k0 = s.omega * s.omega / s.g;
    let exp = s.exp;
    let motions = [
        Freedom {
            what: "heave",
            free: floating.heave,
            record: &r.heave,
            shown: (1000.0 * a_heave, "mm"),
            response: a_heave / zeta,
            reference: exp.heave,
            bound: &HEAVE,
            def: "ζ3/ζa",
        },
        Freedom {
            what: "roll",
            free: floating.pitch,
            record: &r.roll,
            shown: (a_roll.to_degrees(), "°"),
            response: a_roll / (k0 * zeta),
            reference: exp.roll,
            bound: &ROLL,
            def: "ξ5/(k ζa)",
        },
    ];
    let free = || motions.iter().filter(|m| m.free);
    for m in free() {
        let (value, unit) = m.shown;
        out.metric(
            &format!("{}_amplitude", m.what),
            value,
            unit,
            2,
            "reported: first harmonic",
        );
    }
    // how steady the motions are: the last half of the window against the first
    let win = s.win;
    let mid = 0.5 * (win.start + win.end);
    for m in free() {
        let first = amplitude(&r.t, m.record, s.omega, win.start, mid);
        let last = amplitude(&r.t, m.record, s.omega, mid, win.end);
        out.metric(
            &format!("{}_growth", m.what),
            100.0 * (last / first - 1.0),
            "%",
            0,
            "reported: the amplitude over the window's second half against its first (0 when steady)",
        );
    }
    for m in &motions {
        if m.free {
            m.compare(out, ctx, s);
        } else {
            out.notes.push(format!(
                "The section's {0} is held: it has no {0} response to compare.",
                m.what
            ));
        }
    }
}

/// The sway amplitude (when the surge is free) and each line's tension amplitude.
fn moorings(
    out: &mut Outcome,
    s: &Section,
    floating: &Floating,
    r: &Motions,
    report: &RunReport,
) -> Result<()> {
    if floating.surge {
        out.metric(
            "sway_amplitude",
            1000.0 * s.amplitude(&r.t, &r.sway),
            "mm",
            2,
            "reported: first harmonic (not tabulated by the experiment)",
        );
    }
    for i in 0..floating.lines.len() {
        let tension = bodies_column(report, &format!("{}_line{i}_tension", s.name))?;
        out.metric(
            &format!("line{i}_tension_amplitude"),
            s.amplitude(&r.t, &tension),
            "N/m",
            2,
            "reported: first harmonic",
        );
    }
    Ok(())
}

/// The motions and the gauges, against time.
fn plots(
    out: &mut Outcome,
    ctx: &Ctx,
    s: &Section,
    r: &Records,
    motions: Option<&Motions>,
) -> Result<()> {
    let line = |label: &str, tt: &[f64], v: &[f64], scale: f64| Series {
        label: label.into(),
        points: tt.iter().zip(v).map(|(&t, &v)| (t, scale * v)).collect(),
        style: Style::Line,
    };
    if let (Some(m), Some(floating)) = (motions, s.floating) {
        let mut series = vec![
            line("heave (mm)", &m.t, &m.heave, 1000.0),
            line("roll (°)", &m.t, &m.roll, 1.0),
        ];
        if floating.surge {
            series.push(line("sway (mm)", &m.t, &m.sway, 1000.0));
        }
        out.plot(
            ctx,
            Plot {
                file: "motions.png",
                caption: &format!(
                    "Motions of the section; the window is t ∈ [{:.2}, {:.2}] s",
                    s.win.start, s.win.end
                ),
                title: "Section in regular waves: motions",
                x: "t (s)",
                y: "heave (mm), roll (°), sway (mm)",
            },
            &series,
        )?;
    }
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
            line("far", &r.tg, &r.eta_far, 1000.0),
            line("near", &r.tg, &r.eta_near, 1000.0),
            line("behind", &r.tg, &r.eta_behind, 1000.0),
        ],
    )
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
}
