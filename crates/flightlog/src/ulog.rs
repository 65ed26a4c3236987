//! PX4 ULog flight logs (format: PX4 docs, "ULog File Format"), read with `px4-ulog`:
//! `vehicle_local_position` (x, y, z in NED) and `vehicle_attitude` (q, body FRD → NED),
//! fields found by name, converted to our frames. Records are framed here, one at a time,
//! so that a truncated or corrupt record is reported at its byte offset and everything
//! before it is kept.

use crate::frames::{ned_to_enu, px4_quaternion_to_euler};
use px4_ulog::stream_parser::{DataMessage, LogParser};
use std::path::Path;

/// Why a ULog file cannot be read. Each message names the file (as given) first.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UlogError {
    /// The file cannot be read.
    #[error("cannot read {name}: {cause}")]
    Io {
        /// The file.
        name: String,
        /// The system's reason.
        cause: String,
    },
    /// Not a ULog file: no header, or a wrong one.
    #[error("{name}: {what}")]
    NotUlog {
        /// The file.
        name: String,
        /// What is wrong.
        what: String,
    },
    /// A damaged record among the definitions, where nothing after it can be trusted.
    #[error("{name}: corrupt definitions at byte {offset}: {what}")]
    CorruptDefinitions {
        /// The file.
        name: String,
        /// Byte offset of the record.
        offset: u64,
        /// What is wrong.
        what: String,
    },
    /// A topic has no samples (`cause`: where the file is damaged before any arrived).
    #[error("{name}: no {topic} samples{cause}")]
    NoSamples {
        /// The file.
        name: String,
        /// The topic.
        topic: &'static str,
        /// Why, where known (empty, or text starting with a space).
        cause: String,
    },
    /// A topic lacks the fields we read.
    #[error("{name}: {topic} has no {expected} (fields: {})", fields.join(", "))]
    MissingFields {
        /// The file.
        name: String,
        /// The topic.
        topic: &'static str,
        /// The fields needed.
        expected: &'static str,
        /// The fields it has.
        fields: Vec<String>,
    },
}

/// Where a log is damaged.
#[derive(Debug, Clone, PartialEq)]
pub struct Damage {
    /// Byte offset of the first bad record.
    pub offset: u64,
    /// What is wrong.
    pub what: String,
}

/// The samples read from a log, in our frames.
#[derive(Debug, Default)]
pub struct UlogFlight {
    /// `(t (s), [x, y, z] (m))`, x = east, y = north, z = up.
    pub position: Vec<(f64, [f64; 3])>,
    /// `(t (s), [φ, θ, ψ] (rad))`.
    pub attitude: Vec<(f64, [f64; 3])>,
    /// The damage that ended reading, if any.
    pub damage: Option<Damage>,
    /// Damaged records skipped (their framing intact), in file order.
    pub skipped: Vec<Damage>,
    /// Samples dropped because a value was NaN or infinite.
    pub non_finite: usize,
    /// File length (bytes).
    pub bytes: u64,
    /// Times (s, the log's clock) at which the autopilot restarted, where the log shows it
    /// without its clock restarting (a telemetry log's `time_boot_ms` starting again).
    pub boots: Vec<f64>,
}

fn floats(msg: &DataMessage, names: &[&str]) -> Option<Vec<f64>> {
    names
        .iter()
        .map(|n| {
            let f = msg.flattened_format;
            f.get_field_parser::<f32>(n)
                .map(|p| f64::from(p.parse(msg.data)))
                .ok()
                .or_else(|| f.get_field_parser::<f64>(n).map(|p| p.parse(msg.data)).ok())
        })
        .collect()
}

/// Why a record cannot be handed to the parser: a payload shorter than its type needs
/// (the ULog specification's fixed parts), or a key length beyond the payload. `None`
/// for a record that may be parsed.
fn record_problem(kind: u8, payload: &[u8]) -> Option<String> {
    let n = payload.len();
    let need = |min: usize, what: &str| {
        (n < min).then(|| {
            format!(
                "{n} payload bytes, where {what} of a `{}` record take {min}",
                kind as char
            )
        })
    };
    let key = |at: usize| {
        let k = usize::from(payload[at]);
        (at + 1 + k > n).then(|| format!("a key of {k} bytes runs past the {n} payload bytes"))
    };
    match kind {
        b'B' => need(40, "the flag bits"),
        b'I' | b'P' => need(1, "a key length").or_else(|| key(0)),
        b'M' | b'Q' => need(2, "a flag and a key length").or_else(|| key(1)),
        b'A' => need(3, "a multi id and a message id"),
        b'R' | b'D' | b'O' => need(2, "a message id"),
        b'L' => need(9, "a level and a timestamp"),
        b'C' => need(11, "a level, a tag and a timestamp"),
        b'S' => need(8, "the sync magic"),
        _ => None,
    }
}

/// Hands one record to the parser; a panic inside the third-party parser is contained
/// and reported as an error.
fn consume(parser: &mut LogParser<'_>, rec: &[u8]) -> Result<(), String> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| parser.consume_bytes(rec))) {
        Ok(Ok(())) => Ok(()),
        Ok(Err(e)) => Err(e.to_string()),
        Err(_) => Err("the ULog parser failed on it".into()),
    }
}

/// The bytes of the log at `path` and its name for messages (as given).
pub(crate) fn file(path: &Path) -> Result<(Vec<u8>, String), UlogError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| UlogError::Io {
        name: name.clone(),
        cause: e.to_string(),
    })?;
    Ok((bytes, name))
}

/// Reads the position and attitude of the first instance of each topic.
pub fn read(path: &Path) -> Result<UlogFlight, UlogError> {
    let (bytes, name) = file(path)?;
    read_bytes(&bytes, &name)
}

/// [`read`] from the bytes of a log; `name` is used in messages.
pub fn read_bytes(bytes: &[u8], name: &str) -> Result<UlogFlight, UlogError> {
    let len = bytes.len() as u64;
    let mut out = UlogFlight {
        bytes: len,
        ..Default::default()
    };
    let (mut pos_fields, mut att_fields) = (None::<Vec<String>>, None::<Vec<String>>);
    let mut damage = None;
    let mut skipped = Vec::new();
    let mut non_finite = 0usize;
    // A panic inside the parser is caught (see `consume`): keep its message off stderr.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    {
        let (position, attitude) = (&mut out.position, &mut out.attitude);
        let non_finite = &mut non_finite;
        let mut on_data = |msg: &DataMessage| {
            if msg.multi_id != px4_ulog::full_parser::MultiId::new(0) {
                return;
            }
            let f = msg.flattened_format;
            let Some(ts) = &f.timestamp_field else { return };
            let t = ts.parse_timestamp(msg.data) as f64 * 1e-6;
            match f.message_name() {
                "vehicle_local_position" => match floats(msg, &["x", "y", "z"]) {
                    Some(v) if v.iter().any(|x| !x.is_finite()) => *non_finite += 1,
                    Some(v) => position.push((t, ned_to_enu([v[0], v[1], v[2]]))),
                    None => {
                        pos_fields.get_or_insert_with(|| field_names(msg));
                    }
                },
                "vehicle_attitude" => match floats(msg, &["q[0]", "q[1]", "q[2]", "q[3]"]) {
                    Some(q) if q.iter().any(|x| !x.is_finite()) => *non_finite += 1,
                    Some(q) => {
                        attitude.push((t, px4_quaternion_to_euler([q[0], q[1], q[2], q[3]])))
                    }
                    None => {
                        att_fields.get_or_insert_with(|| field_names(msg));
                    }
                },
                _ => {}
            }
        };
        let mut parser = LogParser::default();
        parser.set_data_message_callback(&mut on_data);
        if bytes.len() < 16 {
            std::panic::set_hook(hook);
            return Err(UlogError::NotUlog {
                name: name.into(),
                what: format!("{len} bytes: not a ULog file (the header alone is 16 bytes)"),
            });
        }
        if let Err(e) = consume(&mut parser, &bytes[..16]) {
            std::panic::set_hook(hook);
            return Err(UlogError::NotUlog {
                name: name.into(),
                what: format!("not a ULog file: {e}"),
            });
        }
        // Sections: the primary one, then any appended ones (their offsets come with the
        // flag-bits record).
        let mut at = 16u64;
        let mut sections: Option<Vec<(u64, u64)>> = None;
        let mut section = 0usize;
        loop {
            if sections.is_none() && parser.header_complete() {
                let offs: Vec<u64> = parser
                    .appended_offsets()
                    .iter()
                    .copied()
                    .filter(|o| *o != 0 && *o < len)
                    .collect();
                let mut starts = vec![16u64];
                starts.extend(&offs);
                let mut s: Vec<(u64, u64)> = starts.windows(2).map(|w| (w[0], w[1])).collect();
                s.push((*starts.last().unwrap(), len));
                sections = Some(s);
            }
            let end = sections.as_ref().map_or(len, |s| s[section].1);
            let last = sections.as_ref().is_none_or(|s| section + 1 == s.len());
            if at >= end {
                if last {
                    break;
                }
                section += 1;
                parser.clear_leftover();
                at = sections.as_ref().unwrap()[section].0;
                continue;
            }
            let fits = at + 3 <= end && {
                let size = u64::from(u16::from_le_bytes([
                    bytes[at as usize],
                    bytes[at as usize + 1],
                ]));
                at + 3 + size <= end
            };
            if !fits {
                if !last {
                    // A section cut short by the next appended one: continue there.
                    at = end;
                    continue;
                }
                let what = if at + 3 > end {
                    format!(
                        "truncated: the file ends at byte {len}, inside a record header at byte {at}"
                    )
                } else {
                    let size = u16::from_le_bytes([bytes[at as usize], bytes[at as usize + 1]]);
                    format!(
                        "truncated: a record of {} bytes starts at byte {at}, but the file ends at byte {len}",
                        size as u64 + 3
                    )
                };
                damage = Some(Damage { offset: at, what });
                break;
            }
            let size = u64::from(u16::from_le_bytes([
                bytes[at as usize],
                bytes[at as usize + 1],
            ]));
            let rec = &bytes[at as usize..(at + 3 + size) as usize];
            // A damaged record whose framing is intact is skipped, and reading goes on.
            let problem = record_problem(rec[2], &rec[3..]);
            let result = match &problem {
                Some(p) => Err(p.clone()),
                None => consume(&mut parser, rec),
            };
            if let Err(e) = result {
                if !parser.in_data() {
                    std::panic::set_hook(hook);
                    return Err(UlogError::CorruptDefinitions {
                        name: name.into(),
                        offset: at,
                        what: e,
                    });
                }
                skipped.push(Damage {
                    offset: at,
                    what: format!(
                        "damaged record (type {:?}, {} bytes) at byte {at} skipped: {}",
                        rec[2] as char,
                        rec.len(),
                        short_error(&e)
                    ),
                });
                parser.clear_leftover();
            }
            at += 3 + size;
        }
    }
    std::panic::set_hook(hook);
    // Why a topic has no samples, where the file is damaged: it was cut (or records were
    // skipped) before any arrived.
    let cause = match (&damage, skipped.first()) {
        (Some(d), _) => format!(
            " before the file is cut short at byte {}: {}",
            d.offset, d.what
        ),
        (None, Some(s)) => format!(
            " ({} damaged record(s) skipped, the first at byte {})",
            skipped.len(),
            s.offset
        ),
        (None, None) => String::new(),
    };
    out.skipped = skipped;
    out.non_finite = non_finite;
    if out.position.is_empty() {
        match pos_fields {
            Some(fields) => {
                return Err(UlogError::MissingFields {
                    name: name.into(),
                    topic: "vehicle_local_position",
                    expected: "float fields x, y, z",
                    fields,
                });
            }
            None => {
                return Err(UlogError::NoSamples {
                    name: name.into(),
                    topic: "vehicle_local_position",
                    cause,
                });
            }
        }
    }
    if out.attitude.is_empty() {
        match att_fields {
            Some(fields) => {
                return Err(UlogError::MissingFields {
                    name: name.into(),
                    topic: "vehicle_attitude",
                    expected: "quaternion q[0]..q[3]",
                    fields,
                });
            }
            None => {
                return Err(UlogError::NoSamples {
                    name: name.into(),
                    topic: "vehicle_attitude",
                    cause,
                });
            }
        }
    }
    out.damage = damage;
    Ok(out)
}

/// The first line of a parser error, at most 200 characters (its debug dumps of formats
/// run to kilobytes).
fn short_error(e: &str) -> String {
    let line = e.lines().next().unwrap_or("");
    // px4-ulog appends a debug dump of the format: the topic's name is what matters.
    let line = match (line.find(", format:"), line.find("message_name: \"")) {
        (Some(cut), Some(name)) => {
            let rest = &line[name + 15..];
            let topic = &rest[..rest.find('"').unwrap_or(rest.len())];
            // The format's own size is the dump's last `size: N`.
            let declared = line.rfind("size: ").and_then(|at| {
                let digits: String = line[at + 6..]
                    .chars()
                    .take_while(char::is_ascii_digit)
                    .collect();
                digits.parse::<u64>().ok()
            });
            let found = line[..cut]
                .strip_prefix("parse error: data message had wrong size ")
                .or_else(|| line[..cut].strip_prefix("data message had wrong size "))
                .and_then(|n| n.trim().parse::<u64>().ok());
            if let (Some(found), Some(declared)) = (found, declared) {
                return format!(
                    "its {found} data bytes do not match the {declared} that the format of \
                     topic {topic} declares"
                );
            }
            return format!("{} (topic {topic})", &line[..cut]);
        }
        (Some(cut), None) => &line[..cut],
        _ => line,
    };
    if line.chars().count() > 200 {
        format!("{}…", line.chars().take(200).collect::<String>())
    } else {
        line.to_string()
    }
}

fn field_names(msg: &DataMessage) -> Vec<String> {
    msg.flattened_format
        .field_iter()
        .map(|f| f.flattened_field_name.clone())
        .collect()
}

#[cfg(test)]
mod tests {
    //! Against pyulog 1.2 on the public logs in `../shared/data/ulog/` (counts and sample 50
    //! of each topic, read by `ULog(path).data_list`); skipped where that folder is absent,
    //! except under CI (`CI=true`), which has it: there a missing log fails the test.
    use super::*;

    fn shared(name: &str) -> Option<std::path::PathBuf> {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../../shared/data/ulog")
            .join(name);
        if p.exists() {
            Some(p)
        } else {
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "{} is missing under CI",
                p.display()
            );
            eprintln!("skipped: {} is absent", p.display());
            None
        }
    }

    #[test]
    fn public_logs_read_as_pyulog_reads_them() {
        // (file, position count, attitude count, t50 pos (µs), NED pos 50, t50 att, q 50)
        type Case = (&'static str, usize, usize, u64, [f64; 3], u64, [f64; 4]);
        let cases: [Case; 3] = [
            (
                "sample_log_small.ulg",
                636,
                1298,
                20971931,
                [0.0, 0.0, -1.1739048957824707],
                20727531,
                [
                    0.9942987561225891,
                    0.009553676471114159,
                    4.482411895878613e-05,
                    0.10620235651731491,
                ],
            ),
            (
                "quadrotor_local.ulg",
                926,
                1851,
                109851805,
                [
                    0.6168509125709534,
                    -2.7019309997558594,
                    -0.44652917981147766,
                ],
                107405677,
                [
                    0.9790913462638855,
                    0.007223473396152258,
                    0.005416365340352058,
                    0.20322102308273315,
                ],
            ),
            (
                "sample_appended_multiple.ulg",
                95,
                306,
                17339229,
                [0.0, 0.0, -0.47461047768592834],
                13840054,
                [
                    0.7628543376922607,
                    -0.029597382992506027,
                    0.010698909871280193,
                    0.6458040475845337,
                ],
            ),
        ];
        for (file, np, na, tp, p, ta, q) in cases {
            let Some(path) = shared(file) else { return };
            let f = read(&path).unwrap();
            assert_eq!((f.position.len(), f.attitude.len()), (np, na), "{file}");
            assert!(f.damage.is_none(), "{file}: {:?}", f.damage);
            let (t, v) = f.position[50];
            assert!((t - tp as f64 * 1e-6).abs() < 1e-9, "{file}: {t}");
            let want = ned_to_enu(p);
            assert!(
                (0..3).all(|k| (v[k] - want[k]).abs() < 1e-12),
                "{file}: {v:?} vs {want:?}"
            );
            let (t, a) = f.attitude[50];
            assert!((t - ta as f64 * 1e-6).abs() < 1e-9, "{file}: {t}");
            let want = px4_quaternion_to_euler(q);
            assert!(
                (0..3).all(|k| (a[k] - want[k]).abs() < 1e-12),
                "{file}: {a:?} vs {want:?}"
            );
        }
    }

    #[test]
    fn truncated_and_corrupt_logs_name_the_byte_offset() {
        let Some(path) = shared("sample_log_small.ulg") else {
            return;
        };
        let full = std::fs::read(&path).unwrap();
        let dir = std::env::temp_dir().join(format!("tetherlyap-ulog-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // Walk the record framing independently to find the record holding byte 500,000.
        let mut at = 16usize;
        let cut = 500_000;
        while at + 3 + (u16::from_le_bytes([full[at], full[at + 1]]) as usize) <= cut {
            at += 3 + u16::from_le_bytes([full[at], full[at + 1]]) as usize;
        }
        let p = dir.join("cut.ulg");
        std::fs::write(&p, &full[..cut]).unwrap();
        let f = read(&p).unwrap();
        let d = f.damage.expect("the cut is found");
        assert_eq!(d.offset, at as u64);
        assert!(d.what.contains("truncated"), "{}", d.what);
        let whole = read(&path).unwrap();
        // Everything before the cut is kept, identical.
        assert!(f.position.len() > 300 && f.position.len() < whole.position.len());
        assert_eq!(f.position[..], whole.position[..f.position.len()]);
        // A data record pointing at an unregistered message id: skipped, named at its
        // offset, and everything after it read.
        let mut bad = full.clone();
        let mut at = 16usize;
        while !(at > 400_000 && bad[at + 2] == b'D') {
            at += 3 + u16::from_le_bytes([bad[at], bad[at + 1]]) as usize;
        }
        bad[at + 3] = 0xEE;
        bad[at + 4] = 0xEE;
        let p = dir.join("bad.ulg");
        std::fs::write(&p, &bad).unwrap();
        let r = read(&p).unwrap();
        assert!(r.damage.is_none());
        assert_eq!(r.skipped.len(), 1, "{:?}", r.skipped);
        assert_eq!(r.skipped[0].offset, at as u64);
        assert!(
            r.skipped[0].what.contains("damaged record"),
            "{}",
            r.skipped[0].what
        );
        assert!(r.position.len() + 1 >= whole.position.len());
        assert!(r.attitude.len() + 1 >= whole.attitude.len());
        // Not a ULog at all.
        std::fs::write(dir.join("no.ulg"), b"hello, this is not a log").unwrap();
        let e = read(&dir.join("no.ulg")).unwrap_err().to_string();
        assert!(e.contains("not a ULog file"), "{e}");
    }
}
