//! Writing ULog files (PX4 "ULog File Format"), so that a simulated flight opens in the
//! viewers users know (PX4 Flight Review, PlotJuggler, pyulog): the header, the flag bits,
//! one format and one subscription per topic, and data records, every topic's fields
//! packed after its `uint64_t timestamp` (µs).

/// A field's type in a ULog format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// `float`.
    F32,
    /// `uint32_t`.
    U32,
    /// `float[n]`.
    F32s(usize),
}

/// A ULog file being written.
#[derive(Debug, Clone)]
pub struct UlogWriter {
    out: Vec<u8>,
    topics: Vec<Vec<Field>>,
    /// The topics' names, subscribed at the first sample: the subscriptions open the data
    /// section, after every format.
    names: Vec<String>,
    /// Whether the data section has begun.
    data: bool,
}

impl Default for UlogWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl UlogWriter {
    /// A log with its header (timestamp 0) and flag bits.
    pub fn new() -> Self {
        let mut out = b"ULog\x01\x12\x35\x01".to_vec();
        out.extend(0u64.to_le_bytes());
        let mut w = Self {
            out,
            topics: Vec::new(),
            names: Vec::new(),
            data: false,
        };
        w.record(b'B', &[0u8; 40]);
        w
    }

    fn record(&mut self, kind: u8, payload: &[u8]) {
        self.out.extend(
            u16::try_from(payload.len())
                .unwrap_or(u16::MAX)
                .to_le_bytes(),
        );
        self.out.push(kind);
        self.out.extend(payload);
    }

    /// Declares topic `name` with `fields` (after its timestamp); returns its message id.
    /// Declare every topic before the first sample: the first sample subscribes them all
    /// (ULog's definitions come before its data), and a topic declared later is ignored.
    pub fn topic(&mut self, name: &str, fields: &[(Field, &str)]) -> u16 {
        let mut f = format!("{name}:uint64_t timestamp;");
        for (t, n) in fields {
            let ty = match t {
                Field::F32 => "float".to_string(),
                Field::U32 => "uint32_t".to_string(),
                Field::F32s(k) => format!("float[{k}]"),
            };
            f.push_str(&format!("{ty} {n};"));
        }
        if self.data {
            return u16::MAX;
        }
        self.record(b'F', f.as_bytes());
        self.names.push(name.to_string());
        self.topics.push(fields.iter().map(|f| f.0).collect());
        (self.topics.len() - 1) as u16
    }

    /// A sample of topic `id` at `t_us`: `values` in the fields' order (an array's
    /// elements one by one; integers rounded).
    pub fn data(&mut self, id: u16, t_us: u64, values: &[f64]) {
        if !self.data {
            self.data = true;
            for (i, name) in std::mem::take(&mut self.names).into_iter().enumerate() {
                let mut sub = vec![0u8];
                sub.extend((i as u16).to_le_bytes());
                sub.extend(name.as_bytes());
                self.record(b'A', &sub);
            }
        }
        if usize::from(id) >= self.topics.len() {
            return;
        }
        let mut p = id.to_le_bytes().to_vec();
        p.extend(t_us.to_le_bytes());
        let mut v = values.iter();
        for f in &self.topics[usize::from(id)] {
            let n = match f {
                Field::F32s(k) => *k,
                _ => 1,
            };
            for _ in 0..n {
                let x = v.next().copied().unwrap_or(0.0);
                match f {
                    Field::U32 => p.extend((x.round().max(0.0) as u32).to_le_bytes()),
                    _ => p.extend((x as f32).to_le_bytes()),
                }
            }
        }
        self.record(b'D', &p);
    }

    /// The file's bytes.
    pub fn finish(self) -> Vec<u8> {
        self.out
    }
}

/// One sample of a simulated flight, in our frames.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlightSample {
    /// Time (s).
    pub t: f64,
    /// Position `x` east, `y` north, `z` up (m).
    pub position: [f64; 3],
    /// Velocity in the same frame (m/s).
    pub velocity: [f64; 3],
    /// Our Z-Y-X Euler angles `[φ, θ, ψ]` (rad).
    pub euler: [f64; 3],
    /// Rotor speeds (rpm).
    pub rpm: [f64; 4],
    /// Cable tension at the vehicle, its horizontal part (N), and the cable's length (m).
    pub tether: [f64; 3],
}

/// A simulated flight as a PX4 ULog: `vehicle_local_position` (`x, y, z, vx, vy, vz` in
/// NED), `vehicle_attitude` (`q`, body FRD → NED), `actuator_outputs` (`noutputs` = 4,
/// `output[0..3]` in rpm) and `tether_status` (`tension`, `tension_horizontal`,
/// `cable_length`), timestamps in µs.
pub fn simulated_flight(samples: &[FlightSample]) -> Vec<u8> {
    use crate::frames::euler_to_px4_quaternion;
    let mut w = UlogWriter::new();
    let f = Field::F32;
    let pos = w.topic(
        "vehicle_local_position",
        &[
            (f, "x"),
            (f, "y"),
            (f, "z"),
            (f, "vx"),
            (f, "vy"),
            (f, "vz"),
        ],
    );
    let att = w.topic("vehicle_attitude", &[(Field::F32s(4), "q")]);
    let act = w.topic(
        "actuator_outputs",
        &[(Field::U32, "noutputs"), (Field::F32s(16), "output")],
    );
    let teth = w.topic(
        "tether_status",
        &[
            (f, "tension"),
            (f, "tension_horizontal"),
            (f, "cable_length"),
        ],
    );
    for s in samples {
        let t_us = (s.t * 1e6).round().max(0.0) as u64;
        let (p, v) = (s.position, s.velocity);
        w.data(pos, t_us, &[p[1], p[0], -p[2], v[1], v[0], -v[2]]);
        w.data(att, t_us, &euler_to_px4_quaternion(s.euler));
        let mut out = vec![4.0];
        out.extend(s.rpm);
        w.data(act, t_us, &out);
        w.data(teth, t_us, &s.tether);
    }
    w.finish()
}
