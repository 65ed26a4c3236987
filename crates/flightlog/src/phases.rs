//! Flight phases from the altitude profile: takeoff (the climb to the top level), hover
//! (at the top level), landing (the descent from it).

use tetherlyap_numerics::Phase;

/// Why no takeoff–hover–landing flight was found in an altitude profile.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PhaseError {
    /// Too few samples.
    #[error("{samples} samples are too few to find flight phases")]
    TooFew {
        /// Number of samples.
        samples: usize,
    },
    /// The altitude barely changes.
    #[error("the altitude rises only {rise:.2} m above its start: no takeoff or landing to find")]
    NoRise {
        /// Rise from the ground level to the top level (m).
        rise: f64,
    },
    /// The profile has another shape.
    #[error(
        "{why}: the altitude profile is not a takeoff–hover–landing flight (ground {ground:.2} m, top {top:.2} m)"
    )]
    NotAFlight {
        /// What breaks the pattern, with its time and level.
        why: String,
        /// Ground level (m).
        ground: f64,
        /// Top level (m).
        top: f64,
    },
}

/// Takeoff, hover and landing found in an altitude series `z` (m, up) at times `t` (s).
/// With `R` the rise from the ground level (median of the first 2 % of samples) to the top
/// level (95th percentile of the altitude, smoothed over about 1 s): takeoff runs from the
/// last time below 5 % of `R` before the first time above 95 %; landing from the last time
/// above 95 % to the first time after it below 5 %; hover lies in between. A profile of
/// another shape — the vehicle dropping more than halfway between the first and the last
/// time at the top, never coming back to its starting level, or climbing again after it
/// came down — is refused with the reason: nothing is detected.
pub fn detect_phases(t: &[f64], z: &[f64]) -> Result<Vec<Phase>, PhaseError> {
    let n = t.len();
    if n < 10 || z.len() != n {
        return Err(PhaseError::TooFew { samples: n });
    }
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    let half = ((0.5 / dt).round() as usize).clamp(0, n / 4);
    let mut prefix = vec![0.0; n + 1];
    for i in 0..n {
        prefix[i + 1] = prefix[i] + z[i];
    }
    let smooth: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(n));
            (prefix[b] - prefix[a]) / (b - a) as f64
        })
        .collect();
    let mut head: Vec<f64> = smooth[..(n / 50).max(1)].to_vec();
    head.sort_by(f64::total_cmp);
    let ground = head[head.len() / 2];
    let mut sorted = smooth.clone();
    sorted.sort_by(f64::total_cmp);
    let top = sorted[(0.95 * (n - 1) as f64) as usize];
    let rise = top - ground;
    if rise < 0.5 {
        return Err(PhaseError::NoRise { rise });
    }
    let (lo, hi) = (ground + 0.05 * rise, top - 0.05 * rise);
    let first_high = smooth
        .iter()
        .position(|v| *v >= hi)
        .expect("top level is reached");
    let last_high = smooth
        .iter()
        .rposition(|v| *v >= hi)
        .expect("top level is reached");
    let take_start = smooth[..first_high]
        .iter()
        .rposition(|v| *v <= lo)
        .unwrap_or(0);
    let not_a_flight = |why: String| Err(PhaseError::NotAFlight { why, ground, top });
    // One hover: between the first and last time at the top the vehicle never comes
    // down more than halfway.
    if let Some(k) = smooth[first_high..=last_high]
        .iter()
        .position(|v| *v < ground + 0.5 * rise)
    {
        return not_a_flight(format!(
            "the vehicle comes down to {:.2} m at {:.1} s between reaching the top and leaving it",
            smooth[first_high + k],
            t[first_high + k]
        ));
    }
    // A landing returns to the ground level it started from and stays there.
    let Some(land_end) = smooth[last_high..]
        .iter()
        .position(|v| *v <= lo)
        .map(|k| last_high + k)
    else {
        return not_a_flight(format!(
            "the altitude never comes back to its starting level (it ends {:.2} m above it)",
            smooth[n - 1] - ground
        ));
    };
    if let Some(k) = smooth[land_end..]
        .iter()
        .position(|v| *v > ground + 0.2 * rise)
    {
        return not_a_flight(format!(
            "after coming down at {:.1} s the vehicle climbs again ({:.2} m at {:.1} s)",
            t[land_end],
            smooth[land_end + k],
            t[land_end + k]
        ));
    }
    let mut phases = Vec::new();
    let mut push = |name: &str, a: usize, b: usize| {
        if b > a {
            phases.push(Phase {
                name: name.into(),
                start: t[a],
                end: t[b],
            });
        }
    };
    push("takeoff", take_start, first_high);
    push("hover", first_high, last_high);
    push("landing", last_high, land_end);
    Ok(phases)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_profile_gives_its_corners() {
        // Ground 0–5 s, climb to 50 m over 5–25 s, hover to 60 s, descend to 0 by 80 s.
        let t: Vec<f64> = (0..1000).map(|i| i as f64 * 0.1).collect();
        let z: Vec<f64> = t
            .iter()
            .map(|&t| match t {
                t if t < 5.0 => 0.0,
                t if t < 25.0 => 2.5 * (t - 5.0),
                t if t < 60.0 => 50.0,
                t if t < 80.0 => 50.0 - 2.5 * (t - 60.0),
                _ => 0.0,
            })
            .collect();
        let p = detect_phases(&t, &z).unwrap();
        let names: Vec<&str> = p.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["takeoff", "hover", "landing"]);
        // 5 % and 95 % of the rise: 1 s and 19 s into the ramps.
        let near = |a: f64, b: f64| (a - b).abs() < 0.25;
        assert!(near(p[0].start, 6.0) && near(p[0].end, 24.0), "{p:?}");
        assert!(near(p[2].start, 61.0) && near(p[2].end, 79.0), "{p:?}");
        assert!(detect_phases(&t, &vec![1.0; 1000]).is_err());
    }

    #[test]
    fn a_flight_that_never_lands_has_no_phases() {
        // Takeoff to 2.5 m, wandering between 1.2 and 2.5 m, the log ending in the air.
        let t: Vec<f64> = (0..2000).map(|i| i as f64 * 0.1).collect();
        let z: Vec<f64> = t
            .iter()
            .map(|&t| match t {
                t if t < 5.0 => 0.4,
                t if t < 10.0 => 0.4 + 0.42 * (t - 5.0),
                t => 1.85 + 0.65 * (t / 7.0).sin(),
            })
            .collect();
        let err = detect_phases(&t, &z).unwrap_err();
        assert!(matches!(err, PhaseError::NotAFlight { .. }), "{err}");
        assert!(
            err.to_string()
                .contains("not a takeoff–hover–landing flight"),
            "{err}"
        );
        // Ending in the air at the top level: no landing either.
        let z2: Vec<f64> = t.iter().map(|&t| (t * 5.0).min(50.0)).collect();
        let err = detect_phases(&t, &z2).unwrap_err();
        assert!(err.to_string().contains("never comes back"), "{err}");
    }
}
