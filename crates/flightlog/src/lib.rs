//! # tetherlyap-flightlog
//!
//! Logged flights: PX4 ULog files ([`ulog`]), ArduPilot DataFlash logs ([`dataflash`]), MAVLink telemetry logs ([`tlog`]) and CSV tables ([`table`]) read into position
//! and attitude in our frames ([`frames`]) on one even time grid ([`FlightLog`]), the
//! flight phases found in the altitude profile ([`detect_phases`]), and the stability of
//! each phase and channel from the data ([`channel_stability`], the paper's section 5.3).
//! It knows the numerics (`tetherlyap-numerics`' series estimators), not the physics.
#![warn(missing_docs)]
// Numerical kernels index several arrays in step; index loops read like the formulas.
#![allow(clippy::needless_range_loop)]

pub mod dataflash;
mod flights;
pub mod frames;
mod phases;
mod stability;
pub mod table;
pub mod tlog;
pub mod ulog;
pub mod ulog_write;

pub use flights::{Flight, flights, log_start, longest};
pub use phases::{PhaseError, detect_phases};
pub use stability::{
    ChannelStability, MIN_PHASE_SAMPLES, MIN_R2, NoEstimate, PhaseWindowError, Unreliable,
    channel_stability, phase_stability,
};

/// The channels, in order: position (m) and Euler angles (rad) in our frames — the
/// model's first six states by the same names (a test in the paper crate holds them
/// equal to `tetherlyap_model::quadrotor::CHANNEL_NAMES`).
pub const CHANNELS: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];

/// Why a flight log cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlightLogError {
    /// Fewer than two samples of a topic.
    #[error("{topic}: {samples} samples")]
    TooFewSamples {
        /// `position` or `attitude`.
        topic: &'static str,
        /// Samples found.
        samples: usize,
    },
    /// Fewer than three rows of columns.
    #[error("{rows} rows are too few")]
    TooFewRows {
        /// Rows found.
        rows: usize,
    },
    /// A sample time that does not follow the one before it.
    #[error("{topic}: sample {index}: time {t} s does not follow {previous} s")]
    TimeNotIncreasing {
        /// `position` or `attitude`.
        topic: &'static str,
        /// Index of the sample.
        index: usize,
        /// Its time (s).
        t: f64,
        /// The time before it (s).
        previous: f64,
    },
    /// A NaN or infinite value.
    #[error("{topic}: sample {index} at {t} s is not finite")]
    NonFinite {
        /// `position` or `attitude`.
        topic: &'static str,
        /// Index of the sample.
        index: usize,
        /// Its time (s).
        t: f64,
    },
    /// Position and attitude share no time range (or the step is not positive).
    #[error(
        "position ({}–{} s) and attitude ({}–{} s) share no time range at a step of {dt} s",
        position.0, position.1, attitude.0, attitude.1
    )]
    NoCommonRange {
        /// First and last position time (s).
        position: (f64, f64),
        /// First and last attitude time (s).
        attitude: (f64, f64),
        /// The step (s).
        dt: f64,
    },
    /// No position or no attitude samples at all.
    #[error("no position or no attitude samples")]
    NoSamples,
    /// The even grid would exceed the memory limit (the limit's own message).
    #[error("{0}")]
    TooLarge(String),
    /// Samples missing over a stretch longer than the largest gap interpolated across.
    #[error(
        "{topic}: {count} gap(s) longer than {} s, the longest {} s without samples after t = {} s; resampling would invent the data in it (raise the bridged gap with {}, or cut the log)",
        show_rounded(*max_gap), show_rounded(*longest), show_rounded(*after),
        tetherlyap_numerics::limits::setting("max-gap")
    )]
    Gap {
        /// `position` or `attitude`.
        topic: &'static str,
        /// Number of such gaps.
        count: usize,
        /// The largest gap bridged (s).
        max_gap: f64,
        /// The longest gap (s).
        longest: f64,
        /// Where it starts (s).
        after: f64,
    },
    /// Columns whose time steps differ, given without a step to resample at.
    #[error(
        "the time column is not evenly sampled; give a step to resample at ({})",
        tetherlyap_numerics::limits::setting("dt")
    )]
    Uneven,
}

/// What a log file holds, told by its first bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LogFormat {
    /// PX4 ULog (`ULog` magic).
    Ulog,
    /// ArduPilot DataFlash (a first record that is an `FMT`).
    Dataflash,
    /// MAVLink telemetry (`.tlog`: a time in µs since the Unix epoch between 2000 and
    /// 2100, then a MAVLink frame).
    Tlog,
    /// Anything else: a table of columns.
    Csv,
}

impl LogFormat {
    /// The format of the file at `path` by its content; where the content is neither
    /// binary format (or cannot be read), by its extension (`.ulg`, `.bin`, `.tlog`, else
    /// CSV), so
    /// that the reader it names says what is wrong.
    pub fn detect(path: &std::path::Path) -> LogFormat {
        use std::io::Read;
        let mut head = [0u8; 9];
        let n = std::fs::File::open(path)
            .and_then(|mut f| f.read(&mut head))
            .unwrap_or(0);
        let head = &head[..n];
        if head.starts_with(b"ULog") {
            return LogFormat::Ulog;
        }
        if dataflash::sniff(head) {
            return LogFormat::Dataflash;
        }
        if head.len() == 9 && matches!(head[8], 0xFE | 0xFD) {
            let t = u64::from_be_bytes(head[..8].try_into().expect("8 bytes"));
            if (946_684_800_000_000..4_102_444_800_000_000).contains(&t) {
                return LogFormat::Tlog;
            }
        }
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("ulg") => LogFormat::Ulog,
            Some("bin") => LogFormat::Dataflash,
            Some("tlog") => LogFormat::Tlog,
            _ => LogFormat::Csv,
        }
    }

    /// As written in output (`ulog`, `dataflash`, `csv`).
    pub fn as_str(self) -> &'static str {
        match self {
            LogFormat::Ulog => "ulog",
            LogFormat::Dataflash => "dataflash",
            LogFormat::Tlog => "tlog",
            LogFormat::Csv => "csv",
        }
    }
}

/// The largest gap between samples that resampling bridges by default (s): 50 median
/// steps, and at least 1 s.
pub fn default_max_gap(step: f64) -> f64 {
    (50.0 * step).max(1.0)
}

/// A time for messages, to a microsecond (s).
fn show_rounded(v: f64) -> String {
    tetherlyap_numerics::limits::show((v * 1e6).round() / 1e6)
}

/// Refuses a gap between consecutive samples longer than `max_gap` (s).
fn check_gaps(name: &'static str, s: &Samples, max_gap: f64) -> Result<(), FlightLogError> {
    let gaps: Vec<(f64, f64)> = s
        .windows(2)
        .map(|w| (w[0].0, w[1].0 - w[0].0))
        .filter(|g| g.1 > max_gap)
        .collect();
    let Some(&(at, len)) = gaps.iter().max_by(|a, b| a.1.total_cmp(&b.1)) else {
        return Ok(());
    };
    Err(FlightLogError::Gap {
        topic: name,
        count: gaps.len(),
        max_gap,
        longest: len,
        after: at,
    })
}

/// A logged flight on an even grid.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FlightLog {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// `x y z φ θ ψ` (m, rad), one vector per channel.
    pub channels: [Vec<f64>; 6],
}

/// Timed samples of three quantities: `(t (s), [a, b, c])`.
pub type Samples = [(f64, [f64; 3])];

fn check(name: &'static str, s: &Samples) -> Result<(), FlightLogError> {
    if s.len() < 2 {
        return Err(FlightLogError::TooFewSamples {
            topic: name,
            samples: s.len(),
        });
    }
    for (i, w) in s.windows(2).enumerate() {
        if w[1].0 <= w[0].0 || !w[1].0.is_finite() {
            return Err(FlightLogError::TimeNotIncreasing {
                topic: name,
                index: i + 1,
                t: w[1].0,
                previous: w[0].0,
            });
        }
    }
    if let Some((i, _)) = s
        .iter()
        .enumerate()
        .find(|(_, v)| v.1.iter().any(|x| !x.is_finite()))
    {
        return Err(FlightLogError::NonFinite {
            topic: name,
            index: i,
            t: s[i].0,
        });
    }
    Ok(())
}

/// Linear interpolation of `s` at `t` (inside its time range), from the hint `k`.
fn interp(s: &Samples, t: f64, k: &mut usize) -> [f64; 3] {
    while *k + 2 < s.len() && s[*k + 1].0 < t {
        *k += 1;
    }
    let (a, b) = (&s[*k], &s[*k + 1]);
    let f = ((t - a.0) / (b.0 - a.0)).clamp(0.0, 1.0);
    [0, 1, 2].map(|c| a.1[c] + f * (b.1[c] - a.1[c]))
}

/// Unwraps an angle series so that it has no jumps of more than π.
pub fn unwrap(a: &mut [f64]) {
    let tau = std::f64::consts::TAU;
    for i in 1..a.len() {
        let d = a[i] - a[i - 1];
        a[i] -= tau * (d / tau).round();
    }
}

/// Median step of a time series (s).
pub fn median_step(t: &[f64]) -> f64 {
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(f64::NAN)
}

impl FlightLog {
    /// Puts position and attitude samples on one grid of step `dt` (default: the median
    /// step of the position) over their common time range, by linear interpolation; the
    /// angles are unwrapped first (so ψ is continuous through ±π). A gap between samples
    /// longer than `max_gap` (s; default [`default_max_gap`] of each topic's median step)
    /// is an error, not a stretch to interpolate.
    pub fn from_samples(
        position: &Samples,
        attitude: &Samples,
        dt: Option<f64>,
        max_gap: Option<f64>,
    ) -> Result<Self, FlightLogError> {
        check("position", position)?;
        check("attitude", attitude)?;
        for (name, s) in [("position", position), ("attitude", attitude)] {
            let t: Vec<f64> = s.iter().map(|v| v.0).collect();
            let limit = max_gap.unwrap_or_else(|| default_max_gap(median_step(&t)));
            check_gaps(name, s, limit)?;
        }
        let mut att = attitude.to_vec();
        for c in 0..3 {
            let mut a: Vec<f64> = att.iter().map(|s| s.1[c]).collect();
            unwrap(&mut a);
            att.iter_mut().zip(a).for_each(|(s, v)| s.1[c] = v);
        }
        let t0 = position[0].0.max(att[0].0);
        let t1 = position[position.len() - 1].0.min(att[att.len() - 1].0);
        let pos_t: Vec<f64> = position.iter().map(|s| s.0).collect();
        let dt = dt.unwrap_or_else(|| median_step(&pos_t));
        if dt.is_nan() || dt <= 0.0 || t1 <= t0 {
            return Err(FlightLogError::NoCommonRange {
                position: (position[0].0, position[position.len() - 1].0),
                attitude: (att[0].0, att[att.len() - 1].0),
                dt,
            });
        }
        // The grid is counted before it is allocated: a gap of hours in a log, or a tiny
        // --dt, is refused with the numbers rather than interpolated into billions of rows.
        let rows = ((t1 - t0) / dt).floor() + 1.0;
        tetherlyap_numerics::limits::check_bytes(
            rows * 56.0,
            &format!(
                "a grid of {} rows ({} s of log at a step of {} s)",
                tetherlyap_numerics::limits::show(rows),
                tetherlyap_numerics::limits::show(t1 - t0),
                tetherlyap_numerics::limits::show(dt)
            ),
        )
        .map_err(FlightLogError::TooLarge)?;
        let n = rows as usize;
        let mut log = FlightLog {
            t: Vec::with_capacity(n),
            channels: Default::default(),
        };
        let (mut kp, mut ka) = (0, 0);
        for i in 0..n {
            let t = t0 + i as f64 * dt;
            let p = interp(position, t, &mut kp);
            let a = interp(&att, t, &mut ka);
            log.t.push(t);
            for c in 0..3 {
                log.channels[c].push(p[c]);
                log.channels[3 + c].push(a[c]);
            }
        }
        Ok(log)
    }

    /// A log read from a ULog file ([`ulog::read`]) on an even grid, with times from the
    /// first position or attitude sample; returns the log and that time origin (s, in the
    /// log's own clock).
    pub fn from_ulog(
        f: &ulog::UlogFlight,
        dt: Option<f64>,
        max_gap: Option<f64>,
    ) -> Result<(FlightLog, f64), FlightLogError> {
        let (Some(p), Some(a)) = (f.position.first(), f.attitude.first()) else {
            return Err(FlightLogError::NoSamples);
        };
        let origin = p.0.min(a.0);
        let shift = |s: &[(f64, [f64; 3])]| -> Vec<(f64, [f64; 3])> {
            s.iter().map(|(t, v)| (t - origin, *v)).collect()
        };
        let log = FlightLog::from_samples(&shift(&f.position), &shift(&f.attitude), dt, max_gap)?;
        Ok((log, origin))
    }

    /// A log from columns (time in s, then `x y z φ θ ψ` in our frames): as given where
    /// the time steps are even (within 1 %) and no `dt` is asked for, else resampled at
    /// `dt` (s) with gaps up to `max_gap` (s) bridged.
    pub fn from_columns(
        t: &[f64],
        channels: [&[f64]; 6],
        dt: Option<f64>,
        max_gap: Option<f64>,
    ) -> Result<FlightLog, FlightLogError> {
        if t.len() < 3 {
            return Err(FlightLogError::TooFewRows { rows: t.len() });
        }
        if let Some(dt) = dt {
            let pick = |c0: usize| -> Vec<(f64, [f64; 3])> {
                (0..t.len())
                    .map(|i| {
                        (
                            t[i],
                            [channels[c0][i], channels[c0 + 1][i], channels[c0 + 2][i]],
                        )
                    })
                    .collect()
            };
            return FlightLog::from_samples(&pick(0), &pick(3), Some(dt), max_gap);
        }
        let step = median_step(t);
        let even = step > 0.0
            && t.windows(2)
                .all(|w| (w[1] - w[0] - step).abs() <= 0.01 * step);
        if !even {
            return Err(FlightLogError::Uneven);
        }
        Ok(FlightLog {
            t: t.to_vec(),
            channels: channels.map(<[f64]>::to_vec),
        })
    }

    /// The sampling interval (s).
    pub fn dt(&self) -> f64 {
        median_step(&self.t)
    }

    /// Indices of the samples in `[t0, t1]`.
    pub fn window(&self, t0: f64, t1: f64) -> std::ops::Range<usize> {
        let a = self.t.partition_point(|t| *t < t0);
        let b = self.t.partition_point(|t| *t <= t1);
        a..b.max(a)
    }
}
