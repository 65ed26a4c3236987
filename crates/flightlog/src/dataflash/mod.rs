//! ArduPilot DataFlash logs (`.bin`): a reader driven by the log's own `FMT` records, the
//! records decoded field by field on demand ([`Reader`], [`Record`]), and the flight in our
//! frames ([`read_flight`]).
//!
//! A record is `0xA3 0x95`, a type byte and the body its format gives. The reader follows
//! pymavlink's `DFReader` (the reference its tests compare against): bytes that do not
//! start a record of a known type are skipped until one does (each such stretch noted); a
//! record cut by the end of the file ends the log (noted); a record whose format's fields
//! do not fill its length is skipped, or ends the log in its last 528 bytes; an `FMT`
//! that redefines a type replaces it from there on, and one with a format character not
//! known is skipped. `FMTU` gives units to a format's columns by `UNIT` and `MULT`
//! (metadata only: values are scaled by their format characters alone, as pymavlink does).

mod flight;
mod format;

pub use flight::{DataflashFlight, Tether, read_flight, read_flight_bytes};
pub use format::{Format, Kind, Value};

use crate::ulog::Damage;
use std::collections::HashMap;
use std::rc::Rc;

/// The first two bytes of every record.
pub const HEADER: [u8; 2] = [0xA3, 0x95];

/// Stretches of skipped bytes and skipped records kept in [`Reader::skipped`] (the rest
/// counted).
const KEPT: usize = 1000;

/// Whether `bytes` look like a DataFlash log: they start with a record header and the
/// type of `FMT`.
pub fn sniff(bytes: &[u8]) -> bool {
    bytes.len() >= 3 && bytes[..2] == HEADER && bytes[2] == 128
}

/// One record: its format, where it starts, its body.
#[derive(Debug, Clone)]
pub struct Record<'a> {
    /// The record's format.
    pub format: Rc<Format>,
    /// Byte offset of its header.
    pub offset: usize,
    /// The body (after the 3 header bytes).
    pub body: &'a [u8],
}

impl Record<'_> {
    /// The format's name.
    pub fn name(&self) -> &str {
        &self.format.name
    }
    /// Field `i` (`None` past the format's last field).
    pub fn value(&self, i: usize) -> Option<Value> {
        self.format.value(self.body, i)
    }
    /// The field called `column`.
    pub fn get(&self, column: &str) -> Option<Value> {
        self.format.column(column).and_then(|i| self.value(i))
    }
    /// The field called `column` as a number.
    pub fn number(&self, column: &str) -> Option<f64> {
        self.get(column).and_then(|v| v.as_f64())
    }
}

/// Reads the records of a log in order (an iterator of [`Record`]s); what it skipped and
/// why it stopped are in [`Reader::skipped`] and [`Reader::end`] afterwards.
#[derive(Debug)]
pub struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
    formats: Vec<Option<Rc<Format>>>,
    units: HashMap<u8, String>,
    mults: HashMap<u8, f64>,
    /// Skipped stretches and records, in file order (the first 1000).
    pub skipped: Vec<Damage>,
    /// How many were skipped in all, and the bytes they held.
    pub skipped_count: usize,
    /// Bytes skipped in all.
    pub skipped_bytes: usize,
    /// Why reading stopped before the end of the data, if it did: a cut record.
    pub end: Option<Damage>,
}

impl<'a> Reader<'a> {
    /// A reader over the bytes of a log; only `FMT` is known at the start.
    pub fn new(data: &'a [u8]) -> Self {
        let mut formats = vec![None; 256];
        formats[128] = Some(Rc::new(Format::fmt()));
        Self {
            data,
            pos: 0,
            formats,
            units: HashMap::new(),
            mults: HashMap::new(),
            skipped: Vec::new(),
            skipped_count: 0,
            skipped_bytes: 0,
            end: None,
        }
    }

    /// The format of type `id`, as last defined.
    pub fn format(&self, id: u8) -> Option<&Format> {
        self.formats[usize::from(id)].as_deref()
    }

    fn skip(&mut self, offset: usize, bytes: usize, what: String) {
        self.skipped_count += 1;
        self.skipped_bytes += bytes;
        if self.skipped.len() < KEPT {
            self.skipped.push(Damage {
                offset: offset as u64,
                what,
            });
        }
    }

    /// Finds the next header of a known type from `pos`; `None` at the end of the data.
    fn seek(&mut self) -> Option<u8> {
        let start = self.pos;
        let d = self.data;
        let found = loop {
            if d.len() - self.pos < 3 {
                break None;
            }
            let p = self.pos;
            if d[p] == HEADER[0]
                && d[p + 1] == HEADER[1]
                && self.formats[usize::from(d[p + 2])].is_some()
            {
                break Some(d[p + 2]);
            }
            // The next possible header: the first 0xA3 after this byte.
            self.pos = match memchr(HEADER[0], &d[p + 1..]) {
                Some(i) => p + 1 + i,
                None => d.len(),
            };
        };
        if self.pos > start {
            let n = self.pos - start;
            self.skip(
                start,
                n,
                format!("{n} bytes without a record header of a known type skipped"),
            );
        }
        found
    }

    /// Defines a format from an `FMT` record's body; `Err` says why it cannot be.
    fn define(&mut self, body: &[u8]) -> Result<(), String> {
        let f = Format::fmt();
        let field = |i| f.value(body, i);
        let (Some(Value::UInt(id)), Some(Value::UInt(len))) = (field(0), field(1)) else {
            return Err("an FMT record without its type and length".to_string());
        };
        let text = |i| match field(i) {
            Some(Value::Str(s)) => s,
            _ => String::new(),
        };
        let (name, chars, columns) = (text(2), text(3), text(4));
        let mut new =
            Format::new(id as u8, &name, len as usize, &chars, &columns).map_err(|c| {
                format!("FMT of type {id} ({name}): format character `{c}` is not known")
            })?;
        if let Some(old) = &self.formats[id as usize]
            && old.units.len() == new.units.len()
        {
            new.units = old.units.clone();
        }
        self.formats[id as usize] = Some(Rc::new(new));
        Ok(())
    }

    /// `FMTU`, `UNIT` and `MULT`: the units of a format's columns.
    fn metadata(&mut self, r: &Record<'_>) {
        let byte = |v: Option<Value>| match v {
            Some(Value::Int(c)) => Some(c as u8),
            Some(Value::UInt(c)) => Some(c as u8),
            _ => None,
        };
        match r.name() {
            "UNIT" => {
                if let (Some(id), Some(Value::Str(label))) = (byte(r.get("Id")), r.get("Label")) {
                    self.units.insert(id, label);
                }
            }
            "MULT" => {
                if let (Some(id), Some(m)) = (byte(r.get("Id")), r.number("Mult")) {
                    self.mults.insert(id, m);
                }
            }
            "FMTU" => {
                let (Some(t), Some(Value::Str(u)), Some(Value::Str(m))) =
                    (byte(r.get("FmtType")), r.get("UnitIds"), r.get("MultIds"))
                else {
                    return;
                };
                let Some(f) = self.formats[usize::from(t)].as_deref() else {
                    return;
                };
                let mut f = f.clone();
                for (i, unit) in f.units.iter_mut().enumerate() {
                    let Some(label) = u.as_bytes().get(i).and_then(|c| self.units.get(c)) else {
                        continue;
                    };
                    let prefix = m
                        .as_bytes()
                        .get(i)
                        .and_then(|c| self.mults.get(c))
                        .map_or("", |&x| prefix(x));
                    *unit = format!("{prefix}{label}");
                }
                self.formats[usize::from(t)] = Some(Rc::new(f));
            }
            _ => {}
        }
    }
}

/// The SI prefix of a multiplier, as pymavlink names them ("" where none).
fn prefix(m: f64) -> &'static str {
    match m {
        _ if m == 1e-1 => "d",
        _ if m == 1e-2 => "c",
        _ if m == 1e-3 => "m",
        _ if m == 1e-6 => "µ",
        _ if m == 1e-9 => "n",
        _ => "",
    }
}

/// The first `b` in `s`.
fn memchr(b: u8, s: &[u8]) -> Option<usize> {
    s.iter().position(|&c| c == b)
}

impl<'a> Iterator for Reader<'a> {
    type Item = Record<'a>;

    fn next(&mut self) -> Option<Record<'a>> {
        loop {
            let id = self.seek()?;
            let start = self.pos;
            let f = self.formats[usize::from(id)].clone()?;
            self.pos += 3;
            let left = self.data.len() - self.pos;
            let need = f.len.saturating_sub(3);
            if left < need {
                self.end = Some(Damage {
                    offset: start as u64,
                    what: format!(
                        "the last record ({}, {} bytes) is cut: {} bytes left",
                        f.name,
                        f.len,
                        left + 3
                    ),
                });
                self.pos = self.data.len();
                return None;
            }
            if !f.decodable() {
                let what = format!(
                    "a {} record of {} bytes, whose format's fields take {}",
                    f.name,
                    f.len,
                    f.body + 3
                );
                if left < 528 {
                    // As pymavlink: bad records in the last 528 bytes end the log.
                    self.end = Some(Damage {
                        offset: start as u64,
                        what,
                    });
                    self.pos = self.data.len();
                    return None;
                }
                self.skip(start, 3, what);
                continue;
            }
            let body = &self.data[self.pos..self.pos + need];
            if id == 128
                && let Err(what) = self.define(body)
            {
                // As pymavlink: the FMT is skipped, and reading resumes after its header.
                self.skip(start, 3, what);
                continue;
            }
            self.pos += need;
            let r = Record {
                format: f,
                offset: start,
                body,
            };
            if matches!(r.name(), "FMTU" | "UNIT" | "MULT") {
                self.metadata(&r);
            }
            return Some(r);
        }
    }
}
