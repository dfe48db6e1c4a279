//! A dam break built in code, with no case file: the Martin & Moyce (1952) column of width
//! a = 0.05715 m and height 2a in a tank 10a long, at a/20, run to t = 0.2 s with its VTU
//! frames written to `out/example-dam-break/` (open `particles.pvd` in ParaView).
//!
//! `cargo run --release -p sph-sim --example dam_break`

use sph_case::{Block, Case, Fluid, Geometry, Phase, Slip, Time, ViscosityModel, Wall};
use sph_sim::{run, RunOptions, Sample};

fn main() -> anyhow::Result<()> {
    let a = 0.05715;
    let water = Phase::new("water", 1000.0);
    let column = Block::Rectangle {
        phase: "water".into(),
        x0: 0.0,
        z0: 0.0,
        x1: a,
        z1: 2.0 * a,
    };
    let mut fluid = Fluid::new(a / 20.0, vec![water], vec![column]);
    // c0 = 10 max(U, √(2 g a)) with U = 2.12 m/s, the Ritter front speed
    fluid.sound_speed.coefficient = 10.0;
    fluid.sound_speed.u_max = 2.12;
    fluid.viscosity.model = ViscosityModel::Artificial;
    fluid.viscosity.alpha = 0.02;
    let tank = Wall::Tank {
        x0: 0.0,
        z0: 0.0,
        width: 10.0 * a,
        height: 4.0 * a,
        closed: false,
        side_slip: Slip::NoSlip,
        bed_slip: Slip::NoSlip,
    };
    let mut case = Case::new(
        "example-dam-break",
        fluid,
        Geometry::new(vec![tank]),
        Time::new(0.2),
    );
    case.output.vtu_interval = Some(0.02);
    case.output.diagnostics_interval = Some(0.005);
    // the same checks a case file gets
    let errors = sph_case::validate(&case);
    if !errors.is_empty() {
        for e in &errors {
            eprintln!("{}: {}", e.path, e.message);
        }
        anyhow::bail!("the case is invalid");
    }

    let opts = RunOptions::new("out/example-dam-break");
    let mut front = 0.0f64;
    let report = run(&case, &opts, &mut |s: &Sample| {
        // the surge front: the largest x of a fluid particle on the bed
        front = s
            .particles
            .x
            .iter()
            .zip(&s.particles.z)
            .zip(&s.particles.kind)
            .filter(|((_, &z), &k)| k == sph_physics::Kind::Fluid && z < 0.1 * a)
            .map(|((&x, _), _)| x)
            .fold(0.0, f64::max);
    })?;
    let s = &report.summary;
    println!(
        "{} fluid particles, {} steps to t = {:.3} s in {:.1} s; surge front at x/a = {:.2}",
        s.fluid_particles,
        s.steps,
        s.simulated_time_s,
        s.wall_time_s,
        front / a
    );
    println!("frames: {}", report.out_dir.join("particles.pvd").display());
    Ok(())
}
