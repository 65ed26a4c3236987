//! MAVLink telemetry logs (`.tlog`, as ground stations record them): each record an 8-byte
//! big-endian time (µs since the Unix epoch) and a MAVLink v1 (`0xFE`) or v2 (`0xFD`)
//! frame. A small reader of our own over the four messages a flight needs, each frame
//! checked by its CRC (X.25 with the message's `crc_extra`): ATTITUDE, LOCAL_POSITION_NED,
//! ODOMETRY and GLOBAL_POSITION_INT (the latter converted to a local frame at the first
//! fix). A frame that fails its CRC is skipped and counted, and bytes that do not start a
//! record are skipped to the next one that does.

use crate::frames::{ned_euler_to_euler, ned_to_enu, px4_quaternion_to_euler};
use crate::ulog::{Damage, UlogError, UlogFlight};
use std::path::Path;

/// A message we read: its id, `crc_extra` and full payload length (extensions included).
struct Known {
    id: u32,
    extra: u8,
    len: usize,
}

const ATTITUDE: Known = Known {
    id: 30,
    extra: 39,
    len: 28,
};
const LOCAL_POSITION_NED: Known = Known {
    id: 32,
    extra: 185,
    len: 28,
};
const GLOBAL_POSITION_INT: Known = Known {
    id: 33,
    extra: 104,
    len: 28,
};
const ODOMETRY: Known = Known {
    id: 331,
    extra: 91,
    len: 233,
};
const KNOWN: [&Known; 4] = [
    &ATTITUDE,
    &LOCAL_POSITION_NED,
    &GLOBAL_POSITION_INT,
    &ODOMETRY,
];

/// MAV_FRAME_LOCAL_NED, the ODOMETRY frame whose position is read.
const LOCAL_NED: u8 = 1;

/// The X.25 CRC (CRC-16/MCRF4XX) MAVLink uses, accumulated over `bytes`.
pub fn crc(bytes: &[u8], mut c: u16) -> u16 {
    for &b in bytes {
        let mut t = b ^ (c & 0xff) as u8;
        t ^= t << 4;
        c = (c >> 8) ^ (u16::from(t) << 8) ^ (u16::from(t) << 3) ^ (u16::from(t) >> 4);
    }
    c
}

/// A frame read: when it was logged, its source, message id and payload (zero-padded to
/// the message's full length where known).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Record time (µs since the Unix epoch).
    pub time_us: u64,
    /// System id.
    pub sysid: u8,
    /// Component id.
    pub compid: u8,
    /// Message id.
    pub msgid: u32,
    /// Payload.
    pub payload: Vec<u8>,
}

/// What reading a `.tlog` gave: its frames (those we read, CRC checked) and its damage.
#[derive(Debug, Default)]
pub struct Tlog {
    /// Frames of the four messages we read, in file order.
    pub frames: Vec<Frame>,
    /// Frames of other messages (framing accepted, not CRC-checked: their `crc_extra` is
    /// not ours to know).
    pub other: usize,
    /// Frames that failed their CRC, skipped.
    pub bad_crc: usize,
    /// Stretches of bytes that started no record, skipped (offset and length).
    pub skipped: Vec<(u64, usize)>,
}

/// The frame at `d[p..]` after an 8-byte time: its total record length, or `None` where no
/// frame starts there (or it runs past the end).
fn frame_len(d: &[u8]) -> Option<(usize, bool)> {
    match *d.first()? {
        0xFE => Some((6 + usize::from(*d.get(1)?) + 2, false)),
        0xFD => {
            let signed = *d.get(2)? & 1 != 0;
            Some((
                10 + usize::from(*d.get(1)?) + 2 + if signed { 13 } else { 0 },
                true,
            ))
        }
        _ => None,
    }
}

/// Reads the records of a `.tlog`.
pub fn parse(d: &[u8]) -> Tlog {
    let mut out = Tlog::default();
    let mut p = 0;
    let mut skip_from: Option<usize> = None;
    while p + 8 < d.len() {
        let rest = &d[p + 8..];
        let ok = frame_len(rest).filter(|(n, _)| *n <= rest.len());
        let Some((n, v2)) = ok else {
            skip_from.get_or_insert(p);
            p += 1;
            continue;
        };
        let f = &rest[..n];
        let (len, msgid, hdr) = if v2 {
            let id = u32::from(f[7]) | u32::from(f[8]) << 8 | u32::from(f[9]) << 16;
            (usize::from(f[1]), id, 10)
        } else {
            (usize::from(f[1]), u32::from(f[5]), 6)
        };
        let (sysid, compid) = if v2 { (f[5], f[6]) } else { (f[3], f[4]) };
        let time_us = u64::from_be_bytes(d[p..p + 8].try_into().expect("8 bytes"));
        if let Some(k) = KNOWN.iter().find(|k| k.id == msgid) {
            let sum = crc(&[k.extra], crc(&f[1..hdr + len], 0xffff));
            let got = u16::from_le_bytes([f[hdr + len], f[hdr + len + 1]]);
            if sum != got {
                out.bad_crc += 1;
                skip_from.get_or_insert(p);
                p += 1;
                continue;
            }
            let mut payload = f[hdr..hdr + len].to_vec();
            payload.resize(k.len.max(len), 0);
            out.frames.push(Frame {
                time_us,
                sysid,
                compid,
                msgid,
                payload,
            });
        } else {
            out.other += 1;
        }
        if let Some(s) = skip_from.take() {
            out.skipped.push((s as u64, p - s));
        }
        p += 8 + n;
    }
    if let Some(s) = skip_from.take() {
        out.skipped.push((s as u64, d.len() - s));
    }
    out
}

fn f32_at(p: &[u8], at: usize) -> f64 {
    f64::from(f32::from_le_bytes(
        p[at..at + 4].try_into().expect("4 bytes"),
    ))
}

fn i32_at(p: &[u8], at: usize) -> f64 {
    f64::from(i32::from_le_bytes(
        p[at..at + 4].try_into().expect("4 bytes"),
    ))
}

/// A geodetic fix (degrees, m up) as east, north, up (m) from `origin`, on WGS84's
/// meridian and prime-vertical radii at the origin's latitude (a local tangent plane,
/// good to a part in 10⁴ within a few km).
pub fn local_from_fix(origin: [f64; 3], fix: [f64; 3]) -> [f64; 3] {
    let (a, e2) = (6_378_137.0, 6.694_379_990_14e-3);
    let phi = origin[0].to_radians();
    let s = 1.0 - e2 * phi.sin().powi(2);
    let (m, n) = (a * (1.0 - e2) / s.powf(1.5), a / s.sqrt());
    [
        n * phi.cos() * (fix[1] - origin[1]).to_radians(),
        m * (fix[0] - origin[0]).to_radians(),
        fix[2] - origin[2],
    ]
}

/// The flight in a `.tlog`, with the reader's counts.
#[derive(Debug, Default)]
pub struct TlogFlight {
    /// Position and attitude in our frames, with the notes (`skipped`).
    pub samples: UlogFlight,
    /// The message the position came from.
    pub position_from: &'static str,
    /// The message the attitude came from.
    pub attitude_from: &'static str,
    /// The vehicle read (system, component): the source of the first ATTITUDE.
    pub vehicle: Option<(u8, u8)>,
    /// Frames that failed their CRC.
    pub bad_crc: usize,
}

/// Reads the flight of the `.tlog` at `path`.
pub fn read_flight(path: &Path) -> Result<TlogFlight, UlogError> {
    let (bytes, name) = crate::ulog::file(path)?;
    read_flight_bytes(&bytes, &name)
}

/// [`read_flight`] from the bytes of a log; `name` is used in messages. Times are the
/// records' (s since the Unix epoch).
pub fn read_flight_bytes(bytes: &[u8], name: &str) -> Result<TlogFlight, UlogError> {
    let log = parse(bytes);
    let vehicle = log
        .frames
        .iter()
        .find(|f| f.msgid == ATTITUDE.id)
        .or(log.frames.first())
        .map(|f| (f.sysid, f.compid));
    let mine = |f: &&Frame| Some((f.sysid, f.compid)) == vehicle;
    let of = |id: u32| {
        log.frames
            .iter()
            .filter(mine)
            .filter(move |f| f.msgid == id)
    };
    let t = |f: &Frame| f.time_us as f64 * 1e-6;
    let local: Vec<(f64, [f64; 3])> = of(LOCAL_POSITION_NED.id)
        .map(|f| {
            let p = &f.payload;
            (
                t(f),
                ned_to_enu([f32_at(p, 4), f32_at(p, 8), f32_at(p, 12)]),
            )
        })
        .collect();
    let odometry: Vec<&Frame> = of(ODOMETRY.id)
        .filter(|f| f.payload[228] == LOCAL_NED)
        .collect();
    let odo_pos: Vec<(f64, [f64; 3])> = odometry
        .iter()
        .map(|f| {
            let p = &f.payload;
            (
                t(f),
                ned_to_enu([f32_at(p, 8), f32_at(p, 12), f32_at(p, 16)]),
            )
        })
        .collect();
    let fixes: Vec<(f64, [f64; 3])> = of(GLOBAL_POSITION_INT.id)
        .map(|f| {
            let p = &f.payload;
            (
                t(f),
                [
                    i32_at(p, 4) * 1e-7,
                    i32_at(p, 8) * 1e-7,
                    i32_at(p, 16) * 1e-3,
                ],
            )
        })
        .collect();
    let (position, position_from) = if local.len() >= 2 {
        (local, "LOCAL_POSITION_NED")
    } else if odo_pos.len() >= 2 {
        (odo_pos, "ODOMETRY")
    } else if fixes.len() >= 2 {
        let o = fixes[0].1;
        (
            fixes
                .iter()
                .map(|(t, g)| (*t, local_from_fix(o, *g)))
                .collect(),
            "GLOBAL_POSITION_INT",
        )
    } else {
        return Err(UlogError::NoSamples {
            name: name.to_string(),
            topic: "LOCAL_POSITION_NED, ODOMETRY or GLOBAL_POSITION_INT (the position)",
            cause: format!(
                " in this telemetry log ({} frames read, {} others, {} failed their CRC)",
                log.frames.len(),
                log.other,
                log.bad_crc
            ),
        });
    };
    // A restart of the autopilot: ATTITUDE's time since boot going back.
    let mut boots = Vec::new();
    let mut last_boot_ms = 0u32;
    for f in of(ATTITUDE.id) {
        let ms = u32::from_le_bytes(f.payload[..4].try_into().expect("4 bytes"));
        if ms < last_boot_ms {
            boots.push(t(f));
        }
        last_boot_ms = ms;
    }
    let att: Vec<(f64, [f64; 3])> = of(ATTITUDE.id)
        .map(|f| {
            let p = &f.payload;
            (
                t(f),
                ned_euler_to_euler(f32_at(p, 4), f32_at(p, 8), f32_at(p, 12)),
            )
        })
        .collect();
    let (attitude, attitude_from) = if att.len() >= 2 {
        (att, "ATTITUDE")
    } else {
        let q = |p: &[u8]| [20, 24, 28, 32].map(|at| f32_at(p, at));
        let a = odometry
            .iter()
            .map(|f| (t(f), px4_quaternion_to_euler(q(&f.payload))));
        (a.collect(), "ODOMETRY")
    };
    let keep = |s: Vec<(f64, [f64; 3])>, dropped: &mut usize| -> Vec<(f64, [f64; 3])> {
        let n = s.len();
        let s: Vec<_> = s
            .into_iter()
            .filter(|(_, v)| v.iter().all(|x| x.is_finite()))
            .collect();
        *dropped += n - s.len();
        s
    };
    let mut non_finite = 0;
    let samples = UlogFlight {
        position: keep(position, &mut non_finite),
        attitude: keep(attitude, &mut non_finite),
        damage: None,
        skipped: log
            .skipped
            .iter()
            .map(|&(offset, n)| Damage {
                offset,
                what: format!("{n} bytes without a valid record skipped"),
            })
            .collect(),
        non_finite,
        bytes: bytes.len() as u64,
        boots,
    };
    Ok(TlogFlight {
        samples,
        position_from,
        attitude_from,
        vehicle,
        bad_crc: log.bad_crc,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crc_is_x25() {
        // CRC-16/MCRF4XX of "123456789" is 0x6F91 (the CRC catalogue's check value).
        assert_eq!(crc(b"123456789", 0xffff), 0x6f91);
    }

    #[test]
    fn a_fix_one_arcminute_north_is_a_nautical_mile_or_so() {
        let d = local_from_fix([45.0, 7.0, 100.0], [45.0 + 1.0 / 60.0, 7.0, 110.0]);
        // One minute of latitude at 45°: 1852.2 m (WGS84 meridian arc).
        assert!(
            (d[1] - 1852.2).abs() < 0.5 && d[0].abs() < 1e-9 && d[2] == 10.0,
            "{d:?}"
        );
    }
}
