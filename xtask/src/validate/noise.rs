//! A note on a run's particle noise (`energy.csv`'s `fluid_noise`, `sph_sim::noise`): how
//! much of the fluid's kinetic energy the particles carry as noise over the last fifth of the
//! run, where ordered motion (a wave's) has had time to turn into it.

use sph_sim::output::CsvTable;
use sph_sim::RunReport;

/// The note for `report`'s run, or none where its `energy.csv` has no noise column (a run of
/// an older build reused) or no rows.
pub fn note(report: &RunReport) -> Option<String> {
    let table = CsvTable::read(&report.out_dir.join("energy.csv")).ok()?;
    let (t0, t1, noise, kinetic) = last_fifth(&table)?;
    Some(format!(
        "Particle noise (`energy.csv`, `fluid_noise`: each particle's departure from the linear fit of its neighbours' velocities): over t ∈ [{t0:.2}, {t1:.2}] s it averages {noise:.3e} J/m, {:.2} % of the fluid's kinetic energy ({kinetic:.3e} J/m).",
        100.0 * noise / kinetic
    ))
}

/// (t₀, t₁, mean noise, mean kinetic energy) over the rows with t ≥ 0.8 t_end.
fn last_fifth(table: &CsvTable) -> Option<(f64, f64, f64, f64)> {
    let (t, noise, kinetic) = (
        table.column("t")?,
        table.column("fluid_noise")?,
        table.column("fluid_kinetic")?,
    );
    let t1 = *t.last()?;
    let rows: Vec<usize> = (0..t.len())
        .filter(|&k| t[k] >= 0.8 * t1 && noise[k].is_finite())
        .collect();
    if rows.is_empty() {
        return None;
    }
    let mean = |v: &[f64]| rows.iter().map(|&k| v[k]).sum::<f64>() / rows.len() as f64;
    Some((t[rows[0]], t1, mean(&noise), mean(&kinetic)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_fifth_is_averaged_and_a_table_without_noise_gives_none() {
        let mut t = CsvTable::new(&["t", "fluid_kinetic", "fluid_noise"]);
        for k in 0..=10 {
            let s = k as f64;
            t.push(vec![s, 10.0 + s, 0.1 * s]);
        }
        let (t0, t1, noise, kinetic) = last_fifth(&t).unwrap();
        assert_eq!((t0, t1), (8.0, 10.0));
        assert!((noise - 0.9).abs() < 1e-12 && (kinetic - 19.0).abs() < 1e-12);
        let mut old = CsvTable::new(&["t", "fluid_kinetic"]);
        old.push(vec![0.0, 1.0]);
        assert!(last_fifth(&old).is_none());
    }
}
