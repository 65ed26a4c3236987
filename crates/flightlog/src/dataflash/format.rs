//! A DataFlash message format (an `FMT` record): its name, length, field types and
//! columns, and the decoding of one field from a record's body.

/// How a format character is stored and read (ArduPilot's `LogStructure.h`, as pymavlink's
/// `DFReader` reads it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `b` int8, `M` flight mode (int8).
    I8,
    /// `B` uint8.
    U8,
    /// `h` int16.
    I16,
    /// `H` uint16.
    U16,
    /// `i` int32.
    I32,
    /// `I` uint32.
    U32,
    /// `q` int64.
    I64,
    /// `Q` uint64.
    U64,
    /// `f` float32.
    F32,
    /// `d` float64.
    F64,
    /// `g` float16.
    F16,
    /// `c` int16 × 0.01.
    I16Centi,
    /// `C` uint16 × 0.01.
    U16Centi,
    /// `e` int32 × 0.01.
    I32Centi,
    /// `E` uint32 × 0.01.
    U32Centi,
    /// `L` int32 × 1e-7 (latitude or longitude, degrees).
    LatLon,
    /// `n` 4 characters.
    Char4,
    /// `N` 16 characters.
    Char16,
    /// `Z` 64 characters.
    Char64,
    /// `a` 32 × int16.
    Array,
}

impl Kind {
    /// The kind of format character `c`, or `None` for one the format does not know.
    pub fn of(c: char) -> Option<Kind> {
        use Kind::*;
        Some(match c {
            'b' | 'M' => I8,
            'B' => U8,
            'h' => I16,
            'H' => U16,
            'i' => I32,
            'I' => U32,
            'q' => I64,
            'Q' => U64,
            'f' => F32,
            'd' => F64,
            'g' => F16,
            'c' => I16Centi,
            'C' => U16Centi,
            'e' => I32Centi,
            'E' => U32Centi,
            'L' => LatLon,
            'n' => Char4,
            'N' => Char16,
            'Z' => Char64,
            'a' => Array,
            _ => return None,
        })
    }

    /// Bytes in a record.
    pub fn size(self) -> usize {
        use Kind::*;
        match self {
            I8 | U8 => 1,
            I16 | U16 | F16 | I16Centi | U16Centi => 2,
            I32 | U32 | F32 | I32Centi | U32Centi | LatLon | Char4 => 4,
            I64 | U64 | F64 => 8,
            Char16 => 16,
            Char64 | Array => 64,
        }
    }

    /// The multiplier applied to the stored integer, if any.
    fn multiplier(self) -> Option<f64> {
        use Kind::*;
        match self {
            I16Centi | U16Centi | I32Centi | U32Centi => Some(0.01),
            LatLon => Some(1.0e-7),
            _ => None,
        }
    }
}

/// One field's value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A signed integer (`b h i q M`).
    Int(i64),
    /// An unsigned integer (`B H I Q`).
    UInt(u64),
    /// A float, or a scaled integer with its multiplier applied (`f d g c C e E L`).
    Float(f64),
    /// Characters up to the first NUL (`n N Z`), UTF-8, else Latin-1.
    Str(String),
    /// 32 int16 (`a`).
    Array(Vec<i16>),
}

impl Value {
    /// The value as a number (`None` for characters and arrays).
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            Value::Int(v) => Some(v as f64),
            Value::UInt(v) => Some(v as f64),
            Value::Float(v) => Some(v),
            _ => None,
        }
    }
}

/// A message format.
#[derive(Debug, Clone, PartialEq)]
pub struct Format {
    /// The type byte.
    pub id: u8,
    /// The name (`ATT`, `XKF1`, …).
    pub name: String,
    /// Record length in bytes, the 3 header bytes included.
    pub len: usize,
    /// The format characters.
    pub chars: String,
    /// The column names.
    pub columns: Vec<String>,
    /// Units by column from `FMTU` and `UNIT` (with `MULT`'s prefix), empty where none.
    pub units: Vec<String>,
    /// Each field's kind and byte offset in the body.
    pub fields: Vec<(Kind, usize)>,
    /// The body's length that the fields take.
    pub body: usize,
}

impl Format {
    /// The format `FMT` itself: type 128, 89 bytes, `BBnNZ`.
    pub fn fmt() -> Format {
        Format::new(128, "FMT", 89, "BBnNZ", "Type,Length,Name,Format,Columns").unwrap()
    }

    /// A format from an `FMT` record's fields; `Err` names a character not known.
    pub fn new(id: u8, name: &str, len: usize, chars: &str, columns: &str) -> Result<Self, char> {
        let mut fields = Vec::with_capacity(chars.len());
        let mut at = 0;
        for c in chars.chars() {
            let k = Kind::of(c).ok_or(c)?;
            fields.push((k, at));
            at += k.size();
        }
        let columns: Vec<String> = match columns {
            "" => Vec::new(),
            c => c.split(',').map(str::to_string).collect(),
        };
        Ok(Format {
            id,
            name: name.to_string(),
            len,
            chars: chars.to_string(),
            units: vec![String::new(); columns.len()],
            columns,
            fields,
            body: at,
        })
    }

    /// Whether a record of this format can be decoded: its fields fill its length.
    pub fn decodable(&self) -> bool {
        self.len >= 3 && self.body == self.len - 3
    }

    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// Field `i` of `body` (a decodable record's body); `None` past the last field (an
    /// `FMT` may name more columns than its format has characters).
    pub fn value(&self, body: &[u8], i: usize) -> Option<Value> {
        let &(k, at) = self.fields.get(i)?;
        let b = body.get(at..at + k.size())?;
        let le2 = || [b[0], b[1]];
        let le4 = || [b[0], b[1], b[2], b[3]];
        let le8 = || std::array::from_fn::<u8, 8, _>(|j| b[j]);
        use Kind::*;
        let v = match k {
            I8 => Value::Int(i64::from(b[0] as i8)),
            U8 => Value::UInt(u64::from(b[0])),
            I16 => Value::Int(i64::from(i16::from_le_bytes(le2()))),
            U16 => Value::UInt(u64::from(u16::from_le_bytes(le2()))),
            I32 => Value::Int(i64::from(i32::from_le_bytes(le4()))),
            U32 => Value::UInt(u64::from(u32::from_le_bytes(le4()))),
            I64 => Value::Int(i64::from_le_bytes(le8())),
            U64 => Value::UInt(u64::from_le_bytes(le8())),
            F32 => Value::Float(f64::from(f32::from_le_bytes(le4()))),
            F64 => Value::Float(f64::from_le_bytes(le8())),
            F16 => Value::Float(half(u16::from_le_bytes(le2()))),
            I16Centi => Value::Float(f64::from(i16::from_le_bytes(le2()))),
            U16Centi => Value::Float(f64::from(u16::from_le_bytes(le2()))),
            I32Centi | LatLon => Value::Float(f64::from(i32::from_le_bytes(le4()))),
            U32Centi => Value::Float(f64::from(u32::from_le_bytes(le4()))),
            Char4 | Char16 | Char64 => Value::Str(text(b)),
            Array => Value::Array(
                b.chunks_exact(2)
                    .map(|c| i16::from_le_bytes([c[0], c[1]]))
                    .collect(),
            ),
        };
        Some(match (k.multiplier(), v) {
            // As pymavlink: a multiplier below one divides by its inverse.
            (Some(m), Value::Float(x)) => Value::Float(x / (1.0 / m)),
            (_, v) => v,
        })
    }
}

/// Characters up to the first NUL: UTF-8, else Latin-1 (as pymavlink decodes them).
pub fn text(b: &[u8]) -> String {
    let s = match std::str::from_utf8(b) {
        Ok(s) => s.to_string(),
        Err(_) => b.iter().map(|&c| char::from(c)).collect(),
    };
    match s.find('\0') {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}

/// An IEEE half-precision float.
pub fn half(h: u16) -> f64 {
    let sign = if h & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exp = i32::from((h >> 10) & 0x1f);
    let frac = f64::from(h & 0x3ff);
    sign * match exp {
        0 => frac * 2f64.powi(-24),
        31 if frac == 0.0 => f64::INFINITY,
        31 => f64::NAN,
        e => (1.0 + frac / 1024.0) * 2f64.powi(e - 15),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_floats_decode_as_ieee_binary16() {
        // Reference values from the IEEE 754 binary16 definition.
        for (bits, v) in [
            (0x3c00, 1.0),
            (0xc000, -2.0),
            (0x7bff, 65504.0),
            (0x0001, 5.960_464_477_539_063e-8),
            (0x0400, 6.103_515_625e-5),
            (0x3555, 0.333_251_953_125),
            (0x0000, 0.0),
        ] {
            assert_eq!(half(bits), v, "{bits:#06x}");
        }
        assert_eq!(half(0x7c00), f64::INFINITY);
        assert!(half(0x7e00).is_nan());
    }

    #[test]
    fn the_fmt_format_is_89_bytes() {
        let f = Format::fmt();
        assert!(f.decodable());
        assert_eq!(f.body, 86);
        assert_eq!(Format::new(1, "X", 10, "Bw", "a,b"), Err('w'));
    }
}
