//! The paper's flight-test claims on the `paper-flight` preset: what the data's verdict
//! leaves out (commanded channels, unreliable estimates).

use tetherlyap_model::scenario::Scenario;

#[test]
fn item_10_commanded_channels_and_unreliable_estimates_stay_out_of_the_datas_verdict() {
    use tetherlyap_model::analysis::AnalysisSettings;
    use tetherlyap_paper::flight_claims::{compare_phases, data_exponent, unreliable_because};
    use tetherlyap_paper::flight_test::compare_flight;
    let s = Scenario::preset("paper-flight").unwrap();
    let cmp = compare_flight(&s, &AnalysisSettings::default()).unwrap();
    let phase = |n: &str| cmp.phases.iter().find(|p| p.name == n).unwrap();
    // What the setpoints move: z in the climb and the descent, ψ in the turn.
    let names = ["x", "y", "z", "phi", "theta", "psi"];
    let moved = |n: &str| -> Vec<&str> {
        (0..6)
            .filter(|&c| phase(n).commanded[c])
            .map(|c| names[c])
            .collect()
    };
    assert_eq!(moved("takeoff"), ["z"]);
    assert_eq!(moved("hover"), Vec::<&str>::new());
    assert_eq!(moved("yaw"), ["psi"]);
    assert_eq!(moved("landing"), ["z"]);
    let dt = cmp.log.dt();
    // Only reliable estimates are exponents of the data, and the others say why.
    for p in &cmp.phases {
        for c in 0..6 {
            assert_eq!(data_exponent(p, c, dt).is_some(), p.data[c].reliable);
            assert_eq!(unreliable_because(p, c).is_none(), p.data[c].reliable);
        }
    }
    let (landing, takeoff) = (phase("landing"), phase("takeoff"));
    let n = compare_phases(landing, takeoff, &[], dt);
    // z is left out of the data's measures (exponents and standard deviations) alone.
    assert_eq!(n.std.1, 5, "{n:?}");
    let both_reliable = (0..6)
        .filter(|&c| c != 2 && landing.data[c].reliable && takeoff.data[c].reliable)
        .count();
    assert_eq!(n.data.1, both_reliable, "{n:?}");
    assert_eq!(n.model.1, 6);
}
