//! ArduPilot SITL's tether (`tether.model = "straight-line"`, docs/model.md §4.6) against
//! SITL's own update written out here: its force along a flown trajectory, with the stretch
//! rate as SITL takes it (a backward difference over its update step) converging to ours
//! as the step shrinks; its keys and defaults; and the spectrum's invariant on a flight.

use tetherlyap_model::analysis::{AnalysisSettings, analyze};
use tetherlyap_model::frames::body_to_earth;
use tetherlyap_model::scenario::{Scenario, ScenarioFile};
use tetherlyap_model::simulate::simulate;

/// The paper's cable section (m², 3 mm diameter), as the file below writes it.
const SECTION: f64 = 7.068583470577035e-6;

/// `paper-flight` on SITL's tether: `SIM_TETH_LINELEN` 99.98 m, the other keys SITL's
/// defaults (left out of the file).
fn sitl_flight(duration: f64) -> Scenario {
    let mut text = ScenarioFile::preset("paper-flight").unwrap().to_toml();
    let start = text.find("[tether]").unwrap();
    let end = start + text[start..].find("\n[").unwrap();
    text.replace_range(
        start..end,
        "[tether]\nmodel = \"straight-line\"\ndensity = 2000.0\nsection_area = 7.068583470577035e-6\nlength = 99.98\n",
    );
    let mut s = Scenario::from_toml(&text, "sitl.toml").unwrap();
    s.sim.duration = duration;
    s
}

/// SITL's `update_tether_force` for the vehicle at `pos` (E, m), with the stretch a step
/// before `prev` (m) and SITL's update step `dt` (s); λ as SITL forms it from
/// `SIM_TETH_DENSITY` (kg/m) and gravity.
fn sitl_force(pos: [f64; 3], prev: f64, dt: f64, density: f64, g: f64) -> [f64; 3] {
    let len = (pos[0] * pos[0] + pos[1] * pos[1] + pos[2] * pos[2]).sqrt();
    let to_anchor = pos.map(|p| -p / len);
    let (linelen, spring, damping) = (99.98, 100.0, 10.0);
    let mut pull = 0.0;
    if len > linelen {
        let stretch = len - linelen;
        pull = spring * stretch + damping * (stretch - prev) / dt;
    }
    let weight = density * len * g;
    to_anchor.map(|u| u * (pull + weight))
}

#[test]
fn the_load_along_a_flight_is_sitls_update() {
    let s = sitl_flight(40.0);
    let traj = simulate(&s.model, &s.x0, &s.sim, &mut ()).unwrap();
    let density = 2000.0 * SECTION;
    let g = s.model.env.gravity;
    let stretch = |x: &[f64]| ((x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt() - 99.98).max(0.0);
    let mut taut = 0;
    for (i, (x, o)) in traj.states.iter().zip(&traj.outputs).enumerate().skip(1) {
        // SITL's backward difference over our output step, and over a step 1000 times
        // shorter taken from the exact velocity: the second is ours to rounding.
        let vel = {
            let r = body_to_earth(x[3], x[4], x[5]);
            let v = [x[6], x[7], x[8]];
            [0, 1, 2].map(|k| (0..3).map(|j| r[k][j] * v[j]).sum::<f64>())
        };
        let h = 1e-6;
        let back: Vec<f64> = (0..3).map(|k| x[k] - h * vel[k]).collect();
        let want = sitl_force([x[0], x[1], x[2]], stretch(&back), h, density, g);
        for k in 0..3 {
            assert!(
                (o.tether.force[k] - want[k]).abs() < 1e-4 * (1.0 + want[k].abs()),
                "t = {}: {:?} vs SITL {want:?}",
                traj.t[i],
                o.tether.force
            );
        }
        if stretch(x) > 0.0 {
            taut += 1;
        }
        // Over the output step SITL's difference differs by the rate's change only.
        let coarse = sitl_force(
            [x[0], x[1], x[2]],
            stretch(&traj.states[i - 1]),
            traj.t[i] - traj.t[i - 1],
            density,
            g,
        );
        assert!(
            (coarse[2] - o.tether.force[2]).abs() < 5.0,
            "t = {}",
            traj.t[i]
        );
    }
    // The hover stretches the line: the spring and damper are tested, not only the weight.
    assert!(taut > 100, "{taut} taut rows");
}

#[test]
fn sitls_keys_and_defaults_and_what_they_refuse() {
    let s = sitl_flight(1.0);
    let tetherlyap_model::tether::Tether::StraightLine(c) = &s.model.tether else {
        panic!("{:?}", s.model.tether)
    };
    assert_eq!((c.length, c.spring, c.damping), (99.98, 100.0, 10.0));
    // The straight line's keys belong to it alone, and it has no stiffness EA.
    let refused = |table: &str| {
        let text = ScenarioFile::preset("paper-flight")
            .unwrap()
            .to_toml()
            .replace("model = \"paper-catenary\"", table);
        Scenario::from_toml(&text, "bad.toml").unwrap_err()
    };
    let e = refused(
        "model = \"fixed-length\"\nlength = 100.0\nstiffness = 2e5\nspring_constant = 100.0",
    );
    assert_eq!(e.key, "tether.spring_constant", "{e}");
    assert!(e.message.contains("fixed-length"), "{e}");
    let e = refused("model = \"straight-line\"\nlength = 100.0\nstiffness = 2e5");
    assert_eq!(e.key, "tether.stiffness", "{e}");
    let e = refused("model = \"straight-line\"\nlength = 100.0\ndamping_constant = -1.0");
    assert_eq!(e.key, "tether.damping_constant", "{e}");
}

#[test]
fn a_flight_on_sitls_tether_keeps_the_trace_invariant() {
    let s = sitl_flight(45.0);
    let a = analyze(&s, &AnalysisSettings::default(), &mut ()).unwrap();
    let sp = a.flight.spectrum.as_ref().unwrap();
    let (sum, trace) = (sp.sum, sp.mean_trace.unwrap());
    assert!(
        (sum - trace).abs() < 1e-2 * trace.abs(),
        "sum {sum} vs mean trace {trace}"
    );
    assert!(sp.exponents.iter().all(|l| l.is_finite()));
}
