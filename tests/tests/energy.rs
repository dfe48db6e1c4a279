//! `energy.csv`: the energy budget of a run. In a dam break the water's potential energy goes
//! into kinetic energy, and the total (kinetic + potential + internal, fluid and walls) only
//! falls, by what the artificial viscosity dissipates.

use boomsph_tests::{case_path, Scratch};
use sph_case::load_case;
use sph_sim::output::CsvTable;
use sph_sim::{run, RunOptions};

#[test]
fn a_dam_break_turns_potential_into_kinetic_energy_and_loses_a_little() {
    let sets: Vec<String> = [
        "fluid.dx=0.004",
        "time.end=0.15",
        "output.diagnostics_interval=0.01",
        "output.vtu_interval=None",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let case = load_case(&case_path("dam-break.ron"), &sets).unwrap_or_else(|e| panic!("{e}"));
    let dir = Scratch::new("energy-dam-break");
    let mut opts = RunOptions::new(dir.join("run"));
    opts.threads = Some(2);
    run(&case, &opts, &mut |_| {}).unwrap_or_else(|e| panic!("{e:#}"));
    let e = CsvTable::read(&dir.join("run").join("energy.csv")).unwrap();
    let col = |n: &str| e.column(n).unwrap_or_else(|| panic!("no column {n}"));
    let (ke, pe, total) = (col("fluid_kinetic"), col("fluid_potential"), col("total"));
    // the parts: every column between `t` and `total`
    let header = sph_sim::recorders::ENERGY_HEADER;
    let end = header.iter().position(|&h| h == "total").unwrap();
    assert_eq!(end, 7, "six parts: {header:?}");
    let parts: Vec<Vec<f64>> = header[1..end].iter().map(|h| col(h)).collect();
    for k in 0..total.len() {
        let sum: f64 = parts.iter().map(|p| p[k]).sum();
        assert!((sum - total[k]).abs() <= 1e-12 * total[k].abs(), "row {k}");
    }
    let n = total.len() - 1;
    let fall = pe[0] - pe[n];
    assert!(fall > 0.0 && ke[0] == 0.0, "the column falls: {pe:?}");
    assert!(ke[n] > 0.7 * fall, "kinetic {} of a fall of {fall}", ke[n]);
    let lost = total[0] - total[n];
    assert!(
        lost > 0.0 && lost < 0.3 * fall,
        "lost {lost} J/m of a fall of {fall} J/m: {total:?}"
    );
}
