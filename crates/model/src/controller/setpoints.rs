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
    /// `∫ [x y z ψ] dt` from the first waypoint to each waypoint (m·s, rad·s).
    cumulative: Vec<[f64; 4]>,
    /// The smoothed reference, exactly quadratic between the breakpoints `t_i ± τ_s/2`:
    /// per piece its start (s) and `[c0, c1, c2]` of `[x y z ψ]` in `t − start`.
    pieces: Vec<(f64, [[f64; 3]; 4])>,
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
        let mut cumulative = Vec::with_capacity(rows.len());
        let mut sum = [0.0; 4];
        for (i, w) in rows.iter().enumerate() {
            if i > 0 {
                let (p, q) = (values(&rows[i - 1]), values(w));
                let span = w.t - rows[i - 1].t;
                for k in 0..4 {
                    sum[k] += 0.5 * (p[k] + q[k]) * span;
                }
            }
            cumulative.push(sum);
        }
        Self {
            rows,
            smoothing: 0.0,
            cumulative,
            pieces: Vec::new(),
        }
    }

    /// The same schedule smoothed by a moving average over `window` (s; 0 = linear).
    pub fn smoothed(mut self, window: f64) -> Self {
        self.smoothing = window.max(0.0);
        self.pieces.clear();
        if self.smoothing > 0.0 {
            let h = 0.5 * self.smoothing;
            let mut knots: Vec<f64> = self.rows.iter().flat_map(|r| [r.t - h, r.t + h]).collect();
            knots.sort_by(f64::total_cmp);
            knots.dedup();
            for pair in knots.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                if b - a < 1e-9 {
                    continue; // a sliver between near-equal breakpoints: its neighbour covers it
                }
                let m = 0.5 * (a + b);
                let (pa, pm, pb) = (self.averaged(a), self.averaged(m), self.averaged(b));
                let c = [0, 1, 2, 3].map(|k| {
                    // Through three points of a quadratic, in s = t − a, step Δ = (b − a)/2.
                    let d = 0.5 * (b - a);
                    let c2 = (pb[k] - 2.0 * pm[k] + pa[k]) / (2.0 * d * d);
                    let c1 = (pm[k] - pa[k]) / d - c2 * d;
                    [pa[k], c1, c2]
                });
                self.pieces.push((a, c));
            }
            // From the last breakpoint on, the schedule is held (see `at`).
            if let Some(&last) = knots.last() {
                self.pieces.push((last, [[0.0; 3]; 4]));
            }
        }
        self
    }

    /// The moving average of `[x y z ψ]` over the window centred on `t` (slow: used to
    /// tabulate the pieces).
    fn averaged(&self, t: f64) -> [f64; 4] {
        let w = self.smoothing;
        let (a, b) = (
            self.antiderivative(t - 0.5 * w),
            self.antiderivative(t + 0.5 * w),
        );
        [0, 1, 2, 3].map(|k| (b[k] - a[k]) / w)
    }

    /// The smoothing window (s).
    pub fn smoothing(&self) -> f64 {
        self.smoothing
    }

    /// The waypoints.
    pub fn rows(&self) -> &[Waypoint] {
        &self.rows
    }

    /// Which channels `x y z φ θ ψ` the schedule moves between `start` and `end` (s): those
    /// whose reference changes by more than a micrometre or microradian there (φ and θ are
    /// never commanded directly). A channel commanded to move measures its setpoint in a
    /// log, not the vehicle's stability.
    pub fn commanded(&self, start: f64, end: f64) -> [bool; 6] {
        let mut lo = [f64::INFINITY; 4];
        let mut hi = [f64::NEG_INFINITY; 4];
        // The schedule is piecewise linear (quadratic where smoothed): its extremes over
        // the window are at the window's ends and its own corners, all of which are sampled.
        let corners = self
            .rows
            .iter()
            .flat_map(|w| [w.t - self.smoothing / 2.0, w.t, w.t + self.smoothing / 2.0])
            .filter(|t| *t > start && *t < end);
        for t in [start, end].into_iter().chain(corners) {
            let r = self.at(t);
            let v = [r.position[0], r.position[1], r.position[2], r.yaw];
            for k in 0..4 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
        let moves = |k: usize| hi[k] - lo[k] > 1e-6;
        [moves(0), moves(1), moves(2), false, false, moves(3)]
    }

    /// The reference at `t` (s).
    pub fn at(&self, t: f64) -> Reference {
        let w = self.smoothing;
        if w <= 0.0 {
            return self.linear(t);
        }
        let i = self.pieces.partition_point(|p| p.0 <= t);
        if i == 0 || i == self.pieces.len() {
            // Before the first breakpoint or after the last the schedule is held.
            return self.linear(t);
        }
        let (start, c) = &self.pieces[i - 1];
        let s = t - start;
        let pos = |k: usize| c[k][0] + s * (c[k][1] + s * c[k][2]);
        Reference {
            position: [pos(0), pos(1), pos(2)],
            velocity: [0, 1, 2].map(|k| c[k][1] + 2.0 * c[k][2] * s),
            acceleration: [0, 1, 2].map(|k| 2.0 * c[k][2]),
            yaw: pos(3),
        }
    }

    /// `∫ [x y z ψ] dt` of the linear schedule from the first waypoint to `t` (exact: the
    /// integrals to the waypoints and a trapezoid; held values outside, negative before
    /// the first).
    fn antiderivative(&self, t: f64) -> [f64; 4] {
        let rows = &self.rows;
        let held = |i: usize, base: [f64; 4]| {
            let v = values(&rows[i]);
            [0, 1, 2, 3].map(|k| base[k] + v[k] * (t - rows[i].t))
        };
        match rows.partition_point(|w| w.t <= t) {
            0 => held(0, [0.0; 4]),
            n if n == rows.len() => held(n - 1, self.cumulative[n - 1]),
            i => {
                let (a, b) = (&rows[i - 1], &rows[i]);
                let (pa, pb) = (values(a), values(b));
                let f = (t - a.t) / (b.t - a.t);
                let base = self.cumulative[i - 1];
                [0, 1, 2, 3].map(|k| {
                    let value = pa[k] + f * (pb[k] - pa[k]);
                    base[k] + 0.5 * (pa[k] + value) * (t - a.t)
                })
            }
        }
    }

    /// The piecewise-linear reference at `t` (s).
    fn linear(&self, t: f64) -> Reference {
        let rows = &self.rows;
        let next = rows.partition_point(|w| w.t <= t);
        let hold = |w: &Waypoint| Reference {
            position: w.position,
            velocity: [0.0; 3],
            acceleration: [0.0; 3],
            yaw: w.yaw,
        };
        match (next < rows.len()).then_some(next) {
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

/// `[x, y, z, ψ]` of a waypoint.
fn values(w: &Waypoint) -> [f64; 4] {
    [w.position[0], w.position[1], w.position[2], w.yaw]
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
        assert!(sm.acceleration.iter().all(|a| a.abs() < 1e-9));
    }
}
