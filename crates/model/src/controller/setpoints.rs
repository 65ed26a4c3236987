//! Setpoint schedules: waypoints `(t, x, y, z, ψ)`, linear in between, held after the last.

/// A waypoint: time (s), position in E (m), yaw (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// Time (s).
    pub t: f64,
    /// Position `[x, y, z]` in E (m).
    pub position: [f64; 3],
    /// Yaw ψ (rad).
    pub yaw: f64,
}

/// Waypoints with strictly increasing times (checked by the scenario).
#[derive(Debug, Clone, PartialEq)]
pub struct Setpoints {
    rows: Vec<Waypoint>,
}

/// The reference at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Position (m).
    pub position: [f64; 3],
    /// Velocity of the reference (m/s): the slope of the current segment.
    pub velocity: [f64; 3],
    /// Yaw (rad).
    pub yaw: f64,
}

impl Setpoints {
    /// From waypoints with increasing times.
    pub fn new(rows: Vec<Waypoint>) -> Self {
        Self { rows }
    }

    /// The waypoints.
    pub fn rows(&self) -> &[Waypoint] {
        &self.rows
    }

    /// The reference at `t` (s).
    pub fn at(&self, t: f64) -> Reference {
        let rows = &self.rows;
        let hold = |w: &Waypoint| Reference {
            position: w.position,
            velocity: [0.0; 3],
            yaw: w.yaw,
        };
        match rows.iter().position(|w| w.t > t) {
            None => rows.last().map_or(
                Reference {
                    position: [0.0; 3],
                    velocity: [0.0; 3],
                    yaw: 0.0,
                },
                hold,
            ),
            Some(0) => hold(&rows[0]),
            Some(i) => {
                let (a, b) = (&rows[i - 1], &rows[i]);
                let span = b.t - a.t;
                let f = (t - a.t) / span;
                Reference {
                    position: [0, 1, 2]
                        .map(|k| a.position[k] + f * (b.position[k] - a.position[k])),
                    velocity: [0, 1, 2].map(|k| (b.position[k] - a.position[k]) / span),
                    yaw: a.yaw + f * (b.yaw - a.yaw),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_between_waypoints_with_the_segment_slope() {
        let s = Setpoints::new(vec![
            Waypoint {
                t: 0.0,
                position: [0.0; 3],
                yaw: 0.0,
            },
            Waypoint {
                t: 10.0,
                position: [0.0, 0.0, 100.0],
                yaw: 1.0,
            },
        ]);
        let r = s.at(2.5);
        assert_eq!(r.position, [0.0, 0.0, 25.0]);
        assert_eq!(r.velocity, [0.0, 0.0, 10.0]);
        assert_eq!(r.yaw, 0.25);
        assert_eq!(s.at(20.0).velocity, [0.0; 3]);
        assert_eq!(s.at(20.0).position[2], 100.0);
    }
}
