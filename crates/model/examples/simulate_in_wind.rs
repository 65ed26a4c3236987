//! The paper's scenario built in Rust, with a steady wind and a fixed-length elastic cable
//! instead of the paper's catenary, simulated: the cable tension at the drone over time.
//!
//! `cargo run --release -p tetherlyap-model --example simulate_in_wind`

use tetherlyap_model::scenario::{CableFile, FixedLengthFile, ScenarioFile, TetherFile};
use tetherlyap_model::simulate::simulate;

fn main() -> Result<(), tetherlyap_model::Error> {
    let mut file = ScenarioFile::paper();
    // 4 m/s from the west (E, m/s), and 110 m of cable with EA = 2e5 N.
    file.wind.steady = [4.0, 0.0, 0.0];
    // The paper's cable material (3 mm, 2000 kg/m³).
    let cable = CableFile {
        density: 2000.0,
        section_area: std::f64::consts::PI * 1.5e-3 * 1.5e-3,
    };
    file.tether = TetherFile::FixedLength(FixedLengthFile {
        cable,
        length: 110.0,
        stiffness: 2e5,
    });
    file.sim.duration = 60.0;
    let scenario = file.build("example simulate_in_wind")?;
    let traj = simulate(&scenario.model, &scenario.x0, &scenario.sim, &mut ())?;
    println!(
        "{:>6}  {:>8}  {:>8}  {:>10}",
        "t (s)", "x (m)", "z (m)", "T (N)"
    );
    // Every 5 s of the output table (rows every sim.output_dt).
    let every = (5.0 / scenario.sim.output_dt).round() as usize;
    for (i, t) in traj.t.iter().enumerate().step_by(every.max(1)) {
        let x = &traj.states[i];
        let tension = traj.outputs[i].tether.tension;
        println!("{t:>6.1}  {:>8.2}  {:>8.2}  {tension:>10.3}", x[0], x[2]);
    }
    Ok(())
}
