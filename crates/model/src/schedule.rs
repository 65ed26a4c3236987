//! Open-loop rotor commands: a piecewise-linear schedule of the four rotor speeds.

/// Rows `(t, [rpm1, rpm2, rpm3, rpm4])`, times strictly increasing; linear between rows,
/// held before the first and after the last.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorSchedule {
    rows: Vec<(f64, [f64; 4])>,
}

impl RotorSchedule {
    /// A schedule from rows with strictly increasing times (checked by the scenario).
    pub fn new(rows: Vec<(f64, [f64; 4])>) -> Self {
        Self { rows }
    }

    /// All four rotors at `rpm` at all times.
    pub fn constant(rpm: f64) -> Self {
        Self::new(vec![(0.0, [rpm; 4])])
    }

    /// The rows.
    pub fn rows(&self) -> &[(f64, [f64; 4])] {
        &self.rows
    }

    /// Commanded speeds at time `t` (rpm).
    pub fn at(&self, t: f64) -> [f64; 4] {
        let rows = &self.rows;
        match rows.iter().position(|(ti, _)| *ti > t) {
            None => rows.last().map_or([0.0; 4], |r| r.1),
            Some(0) => rows[0].1,
            Some(i) => {
                let (t0, a) = rows[i - 1];
                let (t1, b) = rows[i];
                let f = (t - t0) / (t1 - t0);
                [0, 1, 2, 3].map(|k| a[k] + f * (b[k] - a[k]))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_between_rows_held_outside() {
        let s = RotorSchedule::new(vec![(1.0, [0.0; 4]), (3.0, [100.0, 200.0, 300.0, 400.0])]);
        assert_eq!(s.at(0.0), [0.0; 4]);
        assert_eq!(s.at(2.0), [50.0, 100.0, 150.0, 200.0]);
        assert_eq!(s.at(10.0), [100.0, 200.0, 300.0, 400.0]);
    }
}
