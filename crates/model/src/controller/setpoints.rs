//! Setpoint schedules: waypoints `(t, x, y, z, ψ)`, linear in between, held after the last;
//! optionally smoothed by a moving average over a window `τ_s` (s): the reference is then
//! the mean of the piecewise-linear schedule over `[t − τ_s/2, t + τ_s/2]`, with a
//! continuous velocity (each corner becomes a constant acceleration over `τ_s`) and that
//! acceleration as a feed-forward — a trajectory a multirotor can fly.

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
    smoothing: f64,
}

/// The reference at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Position (m).
    pub position: [f64; 3],
    /// Velocity of the reference (m/s): the slope of the current segment.
    pub velocity: [f64; 3],
    /// Acceleration of the reference (m/s²): zero unless smoothed.
    pub acceleration: [f64; 3],
    /// Yaw (rad).
    pub yaw: f64,
}

impl Setpoints {
    /// From waypoints with increasing times.
    pub fn new(rows: Vec<Waypoint>) -> Self {
        Self {
            rows,
            smoothing: 0.0,
        }
    }

    /// The same schedule smoothed by a moving average over `window` (s; 0 = linear).
    pub fn smoothed(mut self, window: f64) -> Self {
        self.smoothing = window.max(0.0);
        self
    }

    /// The smoothing window (s).
    pub fn smoothing(&self) -> f64 {
        self.smoothing
    }

    /// The waypoints.
    pub fn rows(&self) -> &[Waypoint] {
        &self.rows
    }

    /// The reference at `t` (s).
    pub fn at(&self, t: f64) -> Reference {
        let w = self.smoothing;
        if w <= 0.0 {
            return self.linear(t);
        }
        let (a, b) = (t - 0.5 * w, t + 0.5 * w);
        let (ra, rb) = (self.linear(a), self.linear(b));
        let mean = self.integral(a, b).map(|v| v / w);
        Reference {
            position: [mean[0], mean[1], mean[2]],
            velocity: [0, 1, 2].map(|k| (rb.position[k] - ra.position[k]) / w),
            acceleration: [0, 1, 2].map(|k| (rb.velocity[k] - ra.velocity[k]) / w),
            yaw: mean[3],
        }
    }

    /// `∫ [x y z ψ] dt` of the linear schedule over `[a, b]` (exact: trapezoids between
    /// the waypoints inside, held values outside).
    fn integral(&self, a: f64, b: f64) -> [f64; 4] {
        let value = |t: f64| {
            let r = self.linear(t);
            [r.position[0], r.position[1], r.position[2], r.yaw]
        };
        let mut knots = vec![a];
        knots.extend(self.rows.iter().map(|w| w.t).filter(|&t| t > a && t < b));
        knots.push(b);
        let mut sum = [0.0; 4];
        for pair in knots.windows(2) {
            let (p, q) = (value(pair[0]), value(pair[1]));
            for k in 0..4 {
                sum[k] += 0.5 * (p[k] + q[k]) * (pair[1] - pair[0]);
            }
        }
        sum
    }

    /// The piecewise-linear reference at `t` (s).
    fn linear(&self, t: f64) -> Reference {
        let rows = &self.rows;
        let hold = |w: &Waypoint| Reference {
            position: w.position,
            velocity: [0.0; 3],
            acceleration: [0.0; 3],
            yaw: w.yaw,
        };
        match rows.iter().position(|w| w.t > t) {
            None => rows.last().map_or(
                Reference {
                    position: [0.0; 3],
                    velocity: [0.0; 3],
                    acceleration: [0.0; 3],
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
                    acceleration: [0.0; 3],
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

    #[test]
    fn smoothing_rounds_a_corner_with_constant_acceleration() {
        // A climb at 5 m/s that stops at t = 20 s, smoothed over 2 s: between 19 and 21 s
        // the reference decelerates at 2.5 m/s² and its position is the parabola
        // 100 − (21 − t)² · 5/4 (the mean of the ramp-then-hold over the window).
        let s = Setpoints::new(vec![
            Waypoint {
                t: 0.0,
                position: [0.0; 3],
                yaw: 0.0,
            },
            Waypoint {
                t: 20.0,
                position: [0.0, 0.0, 100.0],
                yaw: 0.0,
            },
        ])
        .smoothed(2.0);
        for t in [19.2, 20.0, 20.7] {
            let r = s.at(t);
            let want = 100.0 - (21.0 - t) * (21.0 - t) * 1.25;
            assert!((r.position[2] - want).abs() < 1e-9, "{t}: {r:?}");
            assert!(
                (r.velocity[2] - 2.5 * (21.0 - t)).abs() < 1e-9,
                "{t}: {r:?}"
            );
            assert!((r.acceleration[2] + 2.5).abs() < 1e-9, "{t}: {r:?}");
        }
        // Away from the corners it is the linear schedule.
        let (lin, sm) = (Setpoints::new(s.rows().to_vec()).at(10.0), s.at(10.0));
        assert!((lin.position[2] - sm.position[2]).abs() < 1e-9);
        assert_eq!(sm.acceleration, [0.0; 3]);
    }
}
