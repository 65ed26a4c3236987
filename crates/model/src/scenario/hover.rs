//! An open-loop hover built from a scenario file: the vehicle from rest at (0, 0, z0), the
//! rotors on a given schedule, no controller, one analysis phase to the end of the run.
//! The paper's hover cases and the sweeps' `analyze.hover_altitude`/`hover_rpm` both
//! build their scenarios here.

use super::{PhaseFile, RotorsFile, Scenario, ScenarioError, ScenarioFile};

/// `f` flown open loop from rest at `(0, 0, z0)` (m) with the rotor schedule `rows`
/// (`(t (s), [Ω1 … Ω4] (rpm))`, linear between rows), for `f.sim.duration`, analysed over
/// one phase `phase` from `from` (s) to the end; checked and built (errors name
/// `source_name`).
pub fn open_loop_hover(
    mut f: ScenarioFile,
    rows: &[(f64, [f64; 4])],
    z0: f64,
    phase: &str,
    from: f64,
    source_name: &str,
) -> Result<Scenario, ScenarioError> {
    f.rotors = Some(RotorsFile {
        schedule: rows
            .iter()
            .map(|(t, w)| vec![*t, w[0], w[1], w[2], w[3]])
            .collect(),
    });
    f.controller = None;
    f.initial.state = vec![0.0, 0.0, z0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    f.phase = vec![PhaseFile {
        name: phase.into(),
        start: from,
        end: f.sim.duration,
    }];
    f.build(source_name)
}
