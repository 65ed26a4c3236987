//! The flights in a log: a telemetry log often spans several boots of the autopilot and
//! long gaps (a link lost, position not yet valid). A flight is a maximal span where
//! position and attitude are both present, with no restart of the log's clock or the
//! autopilot between them and no gap longer than the largest one bridged.

use crate::ulog::UlogFlight;
use crate::{FlightLog, FlightLogError, Samples, default_max_gap, median_step};
use std::ops::Range;

/// One flight of a log.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Flight {
    /// First time both topics cover (s, the log's clock).
    pub start: f64,
    /// Last time (s, the log's clock).
    pub end: f64,
    /// The position samples it uses (those in it, and one on either side where its run
    /// has them).
    pub samples: usize,
    /// Their indices in the log's position samples.
    #[serde(skip)]
    pub position: Range<usize>,
    /// The attitude samples' indices.
    #[serde(skip)]
    pub attitude: Range<usize>,
}

impl Flight {
    /// Its duration (s).
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }
}

/// The runs of `s` with no break: a time that does not increase (the clock restarted), a
/// boot in `boots` between two samples, or a gap longer than `gap`. Each run is tagged with
/// its epoch (the count of restarts before it).
fn runs(s: &Samples, boots: &[f64], gap: f64) -> Vec<(usize, Range<usize>)> {
    let mut out = Vec::new();
    let (mut epoch, mut from) = (0, 0);
    for i in 1..=s.len() {
        let end = i == s.len();
        let (restart, cut) = if end {
            (false, true)
        } else {
            let (a, b) = (s[i - 1].0, s[i].0);
            let boot = boots.iter().any(|&t| a < t && t <= b);
            (b <= a || boot, b <= a || boot || b - a > gap)
        };
        if cut {
            if i - from >= 2 {
                out.push((epoch, from..i));
            }
            from = i;
        }
        if restart {
            epoch += 1;
        }
    }
    out
}

/// The flights of `f`, in time order: where the runs of its position and its attitude
/// overlap (each with two samples or more in the overlap). `max_gap` as for
/// [`FlightLog::from_samples`] (default [`default_max_gap`] of each topic's median step).
pub fn flights(f: &UlogFlight, max_gap: Option<f64>) -> Vec<Flight> {
    let limit = |s: &Samples| {
        let t: Vec<f64> = s.iter().map(|v| v.0).collect();
        max_gap.unwrap_or_else(|| default_max_gap(median_step(&t)))
    };
    let (p, a) = (&f.position[..], &f.attitude[..]);
    let pr = runs(p, &f.boots, limit(p));
    let ar = runs(a, &f.boots, limit(a));
    let mut out = Vec::new();
    for (ep, r) in &pr {
        for (ea, q) in &ar {
            if ep != ea {
                continue;
            }
            let start = p[r.start].0.max(a[q.start].0);
            let end = p[r.end - 1].0.min(a[q.end - 1].0);
            if end <= start {
                continue;
            }
            // The samples in [start, end] and, within the run, one on either side: the
            // grid interpolates between them at its ends.
            let within = |s: &Samples, r: &Range<usize>| {
                let lo = r.start + s[r.clone()].partition_point(|v| v.0 < start);
                let hi = r.start + s[r.clone()].partition_point(|v| v.0 <= end);
                let lo = if lo > r.start && s[lo].0 > start {
                    lo - 1
                } else {
                    lo
                };
                let hi = if hi < r.end && s[hi - 1].0 < end {
                    hi + 1
                } else {
                    hi
                };
                lo..hi
            };
            let (pi, ai) = (within(p, r), within(a, q));
            if pi.len() >= 2 && ai.len() >= 2 {
                out.push(Flight {
                    start,
                    end,
                    samples: pi.len(),
                    position: pi,
                    attitude: ai,
                });
            }
        }
    }
    out
}

/// The longest of `flights` (the first of equals), numbered from 1; `None` for none.
pub fn longest(flights: &[Flight]) -> Option<usize> {
    (0..flights.len())
        .reduce(|b, i| {
            if flights[i].duration() > flights[b].duration() {
                i
            } else {
                b
            }
        })
        .map(|i| i + 1)
}

/// The time of `f`'s first sample of either topic (s, the log's clock; 0 for none): where
/// flights are listed from.
pub fn log_start(f: &UlogFlight) -> f64 {
    f.position
        .first()
        .map_or(0.0, |p| f.attitude.first().map_or(p.0, |q| p.0.min(q.0)))
}

impl FlightLog {
    /// The log of one flight of `f` ([`flights`]) on an even grid, with times from its
    /// first sample; returns it and that origin (s, the log's clock). A log of one flight
    /// gives [`FlightLog::from_ulog`]'s grid.
    pub fn from_flight(
        f: &UlogFlight,
        flight: &Flight,
        dt: Option<f64>,
        max_gap: Option<f64>,
    ) -> Result<(FlightLog, f64), FlightLogError> {
        let part = UlogFlight {
            position: f.position[flight.position.clone()].to_vec(),
            attitude: f.attitude[flight.attitude.clone()].to_vec(),
            ..Default::default()
        };
        FlightLog::from_ulog(&part, dt, max_gap)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(times: &[f64]) -> Vec<(f64, [f64; 3])> {
        times.iter().map(|&t| (t, [t, 0.0, 0.0])).collect()
    }

    #[test]
    fn gaps_restarts_and_boots_split_a_log_into_flights() {
        // Position at 10 Hz over 0–10 s and 30–40 s (a 20 s gap), attitude throughout at
        // 20 Hz; then the clock restarts at 0 for a third flight of 5 s.
        let mut pt: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
        pt.extend((300..=400).map(|i| i as f64 * 0.1));
        let mut at_: Vec<f64> = (0..=800).map(|i| i as f64 * 0.05).collect();
        pt.extend((0..=50).map(|i| i as f64 * 0.1));
        at_.extend((0..=100).map(|i| i as f64 * 0.05));
        let f = UlogFlight {
            position: at(&pt),
            attitude: at(&at_),
            ..Default::default()
        };
        let fl = flights(&f, None);
        let spans: Vec<(f64, f64, usize)> =
            fl.iter().map(|x| (x.start, x.end, x.samples)).collect();
        assert_eq!(spans.len(), 3, "{spans:?}");
        assert!((spans[0].0 - 0.0).abs() < 1e-12 && (spans[0].1 - 10.0).abs() < 1e-9);
        assert!((spans[1].0 - 30.0).abs() < 1e-9 && (spans[1].1 - 40.0).abs() < 1e-9);
        assert!((spans[2].1 - 5.0).abs() < 1e-9 && spans[2].2 == 51);
        // Each flight makes a log on its own; the whole one does not (the gap).
        for x in &fl {
            let (log, origin) = FlightLog::from_flight(&f, x, None, None).unwrap();
            assert!(origin <= x.start && x.start - origin < 0.1);
            assert!((log.t[log.t.len() - 1] - x.duration()).abs() < 0.11);
        }
        // A boot inside the first flight splits it; a longer bridged gap joins 1 and 2.
        let booted = UlogFlight {
            position: f.position.clone(),
            attitude: f.attitude.clone(),
            boots: vec![5.0],
            ..Default::default()
        };
        assert_eq!(flights(&booted, None).len(), 4);
        assert_eq!(flights(&f, Some(25.0)).len(), 2);
    }
}
