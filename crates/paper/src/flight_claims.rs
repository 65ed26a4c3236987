//! The paper's flight-test conclusions (section 5.3) judged on one flown comparison
//! ([`crate::flight_test`]): which phase is the more stable, by the model's exponents, by
//! the data's estimates and by the standard deviations; Test 2 as a sweep of yaw angles;
//! Test 3 as the hover each propeller radius can hold. The CLI's report renders these.

use crate::flight_test::{FlightComparison, PhaseComparison, compare_flight, yaw_test};
use crate::paper_claims::Verdict;
use rayon::prelude::*;
use tetherlyap_model::analysis::AnalysisSettings;
use tetherlyap_model::scenario::ScenarioFile;
use tetherlyap_model::trim::{HoverDemand, TrimError, TrimPoint, hover_demand, hover_rpm};

pub use tetherlyap_flightlog::MIN_R2;

/// The data's exponent of channel `c` (1/s; sampling step `dt`, s) if it can be believed
/// ([`tetherlyap_flightlog::ChannelStability::reliable`]: R² ≥ [`MIN_R2`], neither
/// noise-like nor periodic).
pub fn data_exponent(p: &PhaseComparison, c: usize, dt: f64) -> Option<f64> {
    let d = &p.data[c];
    d.reliable.then(|| d.lyapunov(dt)).flatten()
}

/// Why the data's estimate of channel `c` is not to be trusted, if it is not: for the
/// report's table and figure (`UNRELIABLE (why)`).
pub fn unreliable_because(p: &PhaseComparison, c: usize) -> Option<String> {
    let why = p.data[c].unreliable_because();
    (!why.is_empty()).then(|| {
        why.iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("; ")
    })
}

/// In how many channels one phase is more stable (smaller measure) than another, out of
/// the channels where both have the measure: `(more stable, compared)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StabilityCounts {
    /// By the model's channel exponents.
    pub model: (usize, usize),
    /// By the data's exponents (fits only, see [`data_exponent`]).
    pub data: (usize, usize),
    /// By the standard deviations of the sensor log.
    pub std: (usize, usize),
}

/// How often phase `a` is more stable than phase `b`, channels in `skip` left out. The
/// data's measures (exponents and standard deviations) also leave out the channels the
/// setpoints move in either phase: a logged climb measures the command, not the
/// stability. The model's exponents are the closed loop's, commands or not.
pub fn compare_phases(
    a: &PhaseComparison,
    b: &PhaseComparison,
    skip: &[usize],
    dt: f64,
) -> StabilityCounts {
    let count = |f: &dyn Fn(&PhaseComparison, usize) -> Option<f64>, data: bool| {
        let mut n = (0, 0);
        for c in (0..6).filter(|c| !skip.contains(c)) {
            if data && (a.commanded[c] || b.commanded[c]) {
                continue;
            }
            if let (Some(x), Some(y)) = (f(a, c), f(b, c)) {
                n.1 += 1;
                if x < y {
                    n.0 += 1;
                }
            }
        }
        n
    };
    StabilityCounts {
        model: count(&|p, c| p.model.map(|m| m[c]), false),
        data: count(&|p, c| data_exponent(p, c, dt), true),
        std: count(&|p, c| Some(p.data[c].std), true),
    }
}

/// Whether every model exponent of every airborne phase is negative (the closed loop is
/// stable throughout), and at least one phase has them.
pub fn model_stable_throughout(cmp: &FlightComparison) -> bool {
    let mut any = false;
    for p in &cmp.phases {
        if let Some(m) = p.model {
            any = true;
            if m.iter().any(|l| l.is_nan() || *l >= 0.0) {
                return false;
            }
        }
    }
    any
}

/// The yaw angles of the Test 2 sweep (rad).
pub const YAW_SWEEP: [f64; 4] = [0.0, 0.5, 1.0, 1.5];

/// Test 2 as a sweep: the flight turned to each angle, its hover after the turn analysed.
#[derive(Debug, Clone, serde::Serialize)]
pub struct YawSweep {
    /// Per angle: ψ (rad), the model's channel exponents (1/s; NaN without a spectrum)
    /// and the log's standard deviations (m, rad).
    pub points: Vec<YawPoint>,
    /// Channels among x y z φ θ whose model exponent falls at every step of the sweep.
    pub model_falls: usize,
    /// The same for the standard deviations.
    pub std_falls: usize,
    /// Largest spread of a model exponent over the sweep, x y z φ θ (1/s).
    pub model_spread: f64,
    /// "Stability rises with ψ": supported when every channel's exponent falls at every
    /// step, not supported otherwise ([`sweep_verdict`]).
    pub verdict: Verdict,
}

/// One angle of the sweep.
#[derive(Debug, Clone, serde::Serialize)]
pub struct YawPoint {
    /// Held yaw angle (rad).
    pub psi: f64,
    /// Model channel exponents `x y z φ θ ψ` (1/s).
    pub model: [f64; 6],
    /// Standard deviations of the logged channels (m, rad).
    pub std: [f64; 6],
}

/// Channels (ψ excluded) whose value falls at every step of the sweep.
fn falling(points: &[[f64; 6]]) -> usize {
    (0..5)
        .filter(|&c| points.windows(2).all(|w| w[1][c] < w[0][c]))
        .count()
}

/// Flies the Test 2 sweep (in parallel; the numbers do not depend on the thread count).
pub fn yaw_sweep(settings: &AnalysisSettings) -> Result<YawSweep, tetherlyap_model::Error> {
    let runs: Vec<Result<FlightComparison, tetherlyap_model::Error>> = YAW_SWEEP
        .par_iter()
        .with_max_len(1)
        .map(|psi| {
            let s = yaw_test(*psi).build("preset paper-flight")?;
            Ok(compare_flight(&s, settings)?)
        })
        .collect();
    let mut points = Vec::new();
    for (psi, run) in YAW_SWEEP.iter().zip(runs) {
        let run = run?;
        let p = &run.phases[0];
        points.push(YawPoint {
            psi: *psi,
            model: p.model.unwrap_or([f64::NAN; 6]),
            std: std::array::from_fn(|c| p.data[c].std),
        });
    }
    let model: Vec<[f64; 6]> = points.iter().map(|p| p.model).collect();
    let std: Vec<[f64; 6]> = points.iter().map(|p| p.std).collect();
    let (model_falls, std_falls) = (falling(&model), falling(&std));
    let model_spread = (0..5)
        .map(|c| {
            let (lo, hi) = model
                .iter()
                .fold((f64::MAX, f64::MIN), |a, m| (a.0.min(m[c]), a.1.max(m[c])));
            hi - lo
        })
        .fold(0.0, f64::max);
    Ok(YawSweep {
        points,
        model_falls,
        std_falls,
        model_spread,
        verdict: sweep_verdict(model_falls),
    })
}

/// The verdict of the sweep from the number of channels (of 5) whose exponent falls at
/// every step: the paper claims it of every channel but ψ, so one channel that does not
/// fall refutes it.
pub fn sweep_verdict(falls: usize) -> Verdict {
    if falls == 5 {
        Verdict::Supported
    } else {
        Verdict::NotSupported
    }
}

/// The propeller radii of Test 3 (m).
pub const TEST3_RADII: [f64; 3] = [0.226, 0.200, 0.165];

/// One radius of Test 3: what hovering at 100 m asks and whether a trim exists.
#[derive(Debug, Clone)]
pub struct RadiusHover {
    /// Propeller radius (m).
    pub radius: f64,
    /// Thrust needed and available at 100 m.
    pub demand: HoverDemand,
    /// The rotor speed limit the available thrust is at (rpm).
    pub rpm_max: f64,
    /// The hover trim, or why there is none.
    pub hover: Result<TrimPoint, TrimError>,
}

/// Test 3: each radius on the `paper-flight` vehicle (one `C_T`), asked to hover at 100 m.
pub fn radius_test() -> Result<Vec<RadiusHover>, tetherlyap_model::Error> {
    TEST3_RADII
        .iter()
        .map(|&r| {
            let mut f = ScenarioFile::preset("paper-flight")?;
            f.vehicle.rotor_radius = r;
            let s = f.build("preset paper-flight")?;
            Ok(RadiusHover {
                radius: r,
                demand: hover_demand(&s.model, 100.0)?,
                rpm_max: s.model.vehicle.rpm_max,
                hover: hover_rpm(&s.model, 100.0),
            })
        })
        .collect()
}

/// Test 3 can be tested only if at least two radii hover at 100 m.
pub fn radius_testable(radii: &[RadiusHover]) -> bool {
    radii.iter().filter(|r| r.hover.is_ok()).count() >= 2
}

/// A rotor speed as the report writes it: thousands separated by a comma (`10,800`).
fn rpm_text(rpm: f64) -> String {
    let whole = rpm.round() as i64;
    let (k, rest) = (whole / 1000, whole % 1000);
    if k == 0 {
        format!("{rest}")
    } else {
        format!("{k},{rest:03}")
    }
}

/// The report's paragraph on Test 3, every number formed from `radii` and the preset
/// (the radii, the radius and rotor speed `C_T` was derived at, the rotor speed limit).
pub fn test3_text(radii: &[RadiusHover]) -> String {
    use tetherlyap_model::scenario::preset::{HOVER_RPM, RADIUS};
    let listed = {
        let r: Vec<String> = radii.iter().map(|h| format!("{:.3}", h.radius)).collect();
        match r.as_slice() {
            [] => String::new(),
            [one] => one.clone(),
            [init @ .., last] => format!("{} and {last}", init.join(", ")),
        }
    };
    let parts: Vec<String> = radii
        .iter()
        .map(|h| {
            let (r, max_thrust) = (h.radius, h.demand.available);
            match &h.hover {
                Ok(t) => format!(
                    "R = {r} m hovers at {:.0} rpm ({:.1} N of {max_thrust:.1} N available)",
                    t.rpm, t.thrust
                ),
                Err(_) => format!(
                    "R = {r} m cannot: its rotors give at most {max_thrust:.1} N at {:.0} rpm against the {:.1} N of vehicle and cable",
                    h.rpm_max, h.demand.needed
                ),
            }
        })
        .collect();
    if radius_testable(radii) {
        format!(
            "Test 3 (hovering with R = {listed} m): {}; the radii that hover are compared by their exponents in Case 3 above.",
            parts.join("; ")
        )
    } else {
        let limit = radii.first().map_or(f64::NAN, |h| h.rpm_max);
        format!(
            "Test 3 (hovering with R = {listed} m) cannot be flown with the paper's parameters: with one C_T (derived for R = {RADIUS} m at {} rpm) and our assumed {} rpm limit, {}. The paper's smaller propellers must have come with other coefficients or motors, which it does not give; its Test 3 conclusion is not testable here.",
            rpm_text(HOVER_RPM),
            rpm_text(limit),
            parts.join("; ")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test3s_text_is_formed_from_the_values() {
        let radii = radius_test().unwrap();
        let text = test3_text(&radii);
        assert!(text.contains("R = 0.226, 0.200 and 0.165 m"), "{text}");
        for h in &radii {
            assert!(text.contains(&format!("R = {} m", h.radius)), "{text}");
        }
        if !radius_testable(&radii) {
            // The preset's own numbers, not literals: 10,800 rpm and the rpm limit.
            assert!(
                text.contains(&format!("at {} rpm)", rpm_text(10_800.0))),
                "{text}"
            );
            assert!(
                text.contains(&format!("assumed {} rpm limit", rpm_text(radii[0].rpm_max))),
                "{text}"
            );
        }
        assert_eq!(rpm_text(12_000.0), "12,000");
        assert_eq!(rpm_text(950.0), "950");
    }

    #[test]
    fn falling_counts_channels_that_fall_at_every_step() {
        let a = [1.0, 1.0, 1.0, 1.0, 1.0, 9.0];
        let b = [0.5, 2.0, 0.5, 0.9, 1.0, 0.0];
        let c = [0.1, 1.5, 0.2, 0.95, 0.9, 5.0];
        // x and z fall at both steps; y rises then falls; φ falls then rises; θ is flat
        // first; ψ does not count.
        assert_eq!(falling(&[a, b, c]), 2);
        assert_eq!(sweep_verdict(5), Verdict::Supported);
        assert_eq!(sweep_verdict(0), Verdict::NotSupported);
        assert_eq!(sweep_verdict(4), Verdict::NotSupported);
        // A NaN (no spectrum) never counts as a fall.
        let n = [f64::NAN; 6];
        assert_eq!(falling(&[a, n, c]), 0);
    }
}
