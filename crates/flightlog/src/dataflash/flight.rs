//! The flight in a DataFlash log: position from the EKF's `XKF1` (current logs, one record
//! per core, split on `C`) or `NKF1` (older logs, with or without `C`), attitude from `ATT`
//! or, without it, from the same EKF records, in our frames; the tether's `TETH` records
//! where the log has them.

use super::{Reader, Record, Value};
use crate::frames::{ned_euler_to_euler, ned_to_enu};
use crate::ulog::{Damage, UlogError, UlogFlight};
use std::path::Path;

/// A DataFlash flight: the samples in our frames, and where they came from.
#[derive(Debug, Default)]
pub struct DataflashFlight {
    /// Position, attitude and the reader's notes, as for a ULog.
    pub samples: UlogFlight,
    /// The EKF message the position came from (`XKF1` or `NKF1`).
    pub ekf: String,
    /// The EKF core used, and why (`primary by XKF4.PI`, `core 0: no primary marked`, …).
    pub core: Option<(u8, String)>,
    /// Where the attitude came from (`ATT`, or the EKF message).
    pub attitude_from: String,
    /// The `TETH` records, where the log has them.
    pub tether: Option<Tether>,
    /// Records read, by format name, in the order first seen.
    pub counts: Vec<(String, usize)>,
    /// Why reading stopped before the end of the file, if it did: nearly always a last
    /// record cut short when logging stopped, dropped as pymavlink drops it (a note, not
    /// damage: `samples.damage` stays empty).
    pub end: Option<Damage>,
}

/// The tether's records (`TETH`, as ArduPilot's SIM_Tether writes them).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Tether {
    /// The numeric columns but the time.
    pub columns: Vec<String>,
    /// Each record's time (s) and values in the columns' order.
    pub records: Vec<(f64, Vec<f64>)>,
}

/// The position and attitude of `rec` and its time (s), where every field is present.
struct Ekf {
    core: Option<u8>,
    t: f64,
    ned: [f64; 3],
    euler_deg: [f64; 3],
}

fn ekf(r: &Record<'_>) -> Option<Ekf> {
    let n = |c: &str| r.number(c);
    let core = match r.get("C") {
        Some(Value::UInt(c)) => Some(c as u8),
        Some(Value::Int(c)) => Some(c as u8),
        _ => None,
    };
    Some(Ekf {
        core,
        t: n("TimeUS")? * 1e-6,
        ned: [n("PN")?, n("PE")?, n("PD")?],
        euler_deg: [n("Roll")?, n("Pitch")?, n("Yaw")?],
    })
}

/// Our Euler angles from ArduPilot's roll, pitch, yaw in degrees (NED, body FRD).
fn angles(deg: [f64; 3]) -> [f64; 3] {
    let [r, p, y] = deg.map(f64::to_radians);
    ned_euler_to_euler(r, p, y)
}

/// Reads the flight of the DataFlash log at `path`.
pub fn read_flight(path: &Path) -> Result<DataflashFlight, UlogError> {
    let (bytes, name) = crate::ulog::file(path)?;
    read_flight_bytes(&bytes, &name)
}

/// [`read_flight`] from the bytes of a log; `name` is used in messages.
pub fn read_flight_bytes(bytes: &[u8], name: &str) -> Result<DataflashFlight, UlogError> {
    let mut reader = Reader::new(bytes);
    let (mut xkf, mut nkf, mut att) = (Vec::new(), Vec::new(), Vec::new());
    let mut primary: Option<(u8, &'static str)> = None;
    let mut counts: Vec<(String, usize)> = Vec::new();
    let mut tether: Option<Tether> = None;
    let mut non_finite = 0;
    // Each type byte's entry in `counts`, checked by name (a redefinition may rename it):
    // one comparison per record, not a search.
    let mut slot: Vec<Option<usize>> = vec![None; 256];
    for r in reader.by_ref() {
        let id = usize::from(r.format.id);
        match slot[id] {
            Some(i) if counts[i].0 == r.name() => counts[i].1 += 1,
            _ => {
                let i = counts
                    .iter()
                    .position(|(n, _)| n == r.name())
                    .unwrap_or_else(|| {
                        counts.push((r.name().to_string(), 0));
                        counts.len() - 1
                    });
                counts[i].1 += 1;
                slot[id] = Some(i);
            }
        }
        match r.name() {
            "XKF1" => xkf.extend(ekf(&r)),
            "NKF1" => nkf.extend(ekf(&r)),
            "XKF4" | "NKF4" if primary.is_none() => {
                if let Some(pi) = r.number("PI") {
                    let from = if r.name() == "XKF4" {
                        "XKF4.PI"
                    } else {
                        "NKF4.PI"
                    };
                    primary = Some((pi as u8, from));
                }
            }
            "ATT" => {
                let n = |c: &str| r.number(c);
                if let (Some(t), Some(a), Some(b), Some(c)) =
                    (n("TimeUS"), n("Roll"), n("Pitch"), n("Yaw"))
                {
                    att.push((t * 1e-6, [a, b, c]));
                }
            }
            "TETH" => {
                let f = &r.format;
                let cols: Vec<usize> = (0..f.columns.len())
                    .filter(|&i| {
                        f.columns[i] != "TimeUS" && r.value(i).and_then(|v| v.as_f64()).is_some()
                    })
                    .collect();
                let t = r.number("TimeUS").unwrap_or(f64::NAN) * 1e-6;
                let entry = tether.get_or_insert_with(|| Tether {
                    columns: cols.iter().map(|&i| f.columns[i].clone()).collect(),
                    records: Vec::new(),
                });
                let vals = cols.iter().filter_map(|&i| r.value(i)?.as_f64()).collect();
                entry.records.push((t, vals));
            }
            _ => {}
        }
    }
    let (source, mut records) = if xkf.len() >= 2 {
        ("XKF1", xkf)
    } else {
        ("NKF1", nkf)
    };
    if records.len() < 2 {
        let total: usize = counts.iter().map(|c| c.1).sum();
        return Err(UlogError::NoSamples {
            name: name.to_string(),
            topic: "XKF1 or NKF1 (the EKF's position; two or more needed)",
            cause: format!(
                " in this DataFlash log ({} records of {} types{})",
                total,
                counts.len(),
                reader.end.as_ref().map_or(String::new(), |d| format!(
                    "; {} at byte {}",
                    d.what, d.offset
                ))
            ),
        });
    }
    // One core's records: the primary one the log marks, else core 0.
    let cores: Vec<u8> = {
        let mut c: Vec<u8> = records.iter().filter_map(|e| e.core).collect();
        c.sort_unstable();
        c.dedup();
        c
    };
    let core = if cores.is_empty() {
        None
    } else {
        Some(match primary {
            Some((pi, from)) if cores.contains(&pi) => (pi, format!("primary by {from}")),
            Some((pi, from)) => (
                cores[0],
                format!("core {}: {from} = {pi} names no core of {source}", cores[0]),
            ),
            None if cores.contains(&0) => (0, "core 0: no primary marked".to_string()),
            None => (cores[0], format!("core {}: no primary marked", cores[0])),
        })
    };
    if let Some((c, _)) = &core {
        records.retain(|e| e.core == Some(*c));
    }
    let mut out = UlogFlight {
        bytes: bytes.len() as u64,
        ..Default::default()
    };
    for e in &records {
        let p = ned_to_enu(e.ned);
        if p.iter().all(|v| v.is_finite()) && e.t.is_finite() {
            out.position.push((e.t, p));
        } else {
            non_finite += 1;
        }
    }
    let attitude_from = if att.len() >= 2 {
        "ATT".to_string()
    } else {
        att = records.iter().map(|e| (e.t, e.euler_deg)).collect();
        source.to_string()
    };
    for (t, deg) in att {
        let a = angles(deg);
        if a.iter().all(|v| v.is_finite()) && t.is_finite() {
            out.attitude.push((t, a));
        } else {
            non_finite += 1;
        }
    }
    out.non_finite = non_finite;
    out.skipped = reader.skipped.clone();
    if reader.skipped_count > reader.skipped.len() {
        out.skipped.push(Damage {
            offset: bytes.len() as u64,
            what: format!(
                "and {} more skipped stretches ({} bytes skipped in all)",
                reader.skipped_count - reader.skipped.len(),
                reader.skipped_bytes
            ),
        });
    }
    Ok(DataflashFlight {
        samples: out,
        ekf: source.to_string(),
        core,
        attitude_from,
        tether,
        counts,
        end: reader.end.clone(),
    })
}
