//! A minimal ULog writer for test fixtures (PX4 "ULog File Format"): header, flag bits,
//! formats for `vehicle_local_position` (x, y, z) and `vehicle_attitude` (q), their
//! subscriptions and data records. Returns the bytes and the offset of every data record.

fn record(out: &mut Vec<u8>, kind: u8, payload: &[u8]) -> usize {
    let at = out.len();
    out.extend((payload.len() as u16).to_le_bytes());
    out.push(kind);
    out.extend(payload);
    at
}

/// A log of `(t (s), NED position)` and `(t (s), quaternion [w, x, y, z])` samples.
pub fn ulog(position: &[(f64, [f64; 3])], attitude: &[(f64, [f64; 4])]) -> (Vec<u8>, Vec<usize>) {
    let mut out = vec![0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35, 0x01];
    out.extend(0u64.to_le_bytes());
    record(&mut out, b'B', &[0u8; 40]);
    record(
        &mut out,
        b'F',
        b"vehicle_local_position:uint64_t timestamp;float x;float y;float z;",
    );
    record(
        &mut out,
        b'F',
        b"vehicle_attitude:uint64_t timestamp;float[4] q;",
    );
    let sub = |id: u16, name: &str| {
        let mut p = vec![0u8];
        p.extend(id.to_le_bytes());
        p.extend(name.as_bytes());
        p
    };
    record(&mut out, b'A', &sub(0, "vehicle_local_position"));
    record(&mut out, b'A', &sub(1, "vehicle_attitude"));
    let data = |id: u16, t: f64, v: &[f64]| {
        let mut p = id.to_le_bytes().to_vec();
        p.extend(((t * 1e6).round() as u64).to_le_bytes());
        for x in v {
            p.extend((*x as f32).to_le_bytes());
        }
        p
    };
    // Interleave by time, as a logger would.
    let mut offsets = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i < position.len() || j < attitude.len() {
        let pos_first =
            j >= attitude.len() || (i < position.len() && position[i].0 <= attitude[j].0);
        let at = if pos_first {
            let (t, p) = position[i];
            i += 1;
            record(&mut out, b'D', &data(0, t, &p))
        } else {
            let (t, q) = attitude[j];
            j += 1;
            record(&mut out, b'D', &data(1, t, &q))
        };
        offsets.push(at);
    }
    (out, offsets)
}
