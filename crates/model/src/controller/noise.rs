//! Sensor noise: white Gaussian samples held between sensor ticks, drawn from a
//! counter-based generator so that any time can be asked in any order (RK4 stages, threads)
//! and the same seed always gives the same numbers.

/// Noise on the measured position and attitude.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorNoise {
    /// Standard deviation of each position coordinate (m).
    pub position: f64,
    /// Standard deviation of each Euler angle (rad).
    pub attitude: f64,
    /// Sensor rate (Hz): a new sample every `1/rate` s, held in between.
    pub rate: f64,
    /// Seed.
    pub seed: u64,
    /// The samples of the first ticks, drawn once (see [`SensorNoise::tabulate`]).
    table: std::sync::Arc<Vec<[f64; 6]>>,
}

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A standard normal number from `(seed, channel, tick)` by Box–Muller.
fn normal(seed: u64, channel: u64, tick: i64) -> f64 {
    let key = splitmix(seed ^ splitmix(channel.wrapping_mul(0x1000_0000_01B3) ^ tick as u64));
    let a = splitmix(key);
    let b = splitmix(a);
    let u1 = ((a >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    let u2 = (b >> 11) as f64 / (1u64 << 53) as f64;
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

impl SensorNoise {
    /// Noise of standard deviations `position` (m) and `attitude` (rad) at `rate` (Hz).
    pub fn new(position: f64, attitude: f64, rate: f64, seed: u64) -> Self {
        Self {
            position,
            attitude,
            rate,
            seed,
            table: Default::default(),
        }
    }

    /// Draws the samples of `[0, duration]` once, so that [`SensorNoise::at`] looks them
    /// up (the same numbers, computed ahead).
    pub fn tabulate(mut self, duration: f64) -> Self {
        let ticks = (duration * self.rate).ceil() as i64 + 2;
        self.table = std::sync::Arc::new((0..ticks).map(|k| self.draw(k)).collect());
        self
    }

    fn draw(&self, tick: i64) -> [f64; 6] {
        std::array::from_fn(|c| {
            let sd = if c < 3 { self.position } else { self.attitude };
            if sd == 0.0 {
                0.0
            } else {
                sd * normal(self.seed, c as u64, tick)
            }
        })
    }

    /// The noise `[x, y, z, φ, θ, ψ]` (m, rad) at time `t` (s).
    pub fn at(&self, t: f64) -> [f64; 6] {
        let tick = (t * self.rate + 1e-9).floor() as i64;
        match usize::try_from(tick).ok().and_then(|k| self.table.get(k)) {
            Some(v) => *v,
            None => self.draw(tick),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_white_held_and_reproducible() {
        let n = SensorNoise::new(2.0, 0.0, 50.0, 3);
        let xs: Vec<f64> = (0..200_000).map(|k| n.at(k as f64 / 50.0)[0]).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        let lag1 = xs
            .windows(2)
            .map(|w| (w[0] - mean) * (w[1] - mean))
            .sum::<f64>()
            / (xs.len() as f64 * var);
        let kurt =
            xs.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / (xs.len() as f64 * var * var);
        // Standard errors: mean 2/√N ≈ 0.0045, variance ≈ 0.013, lag-1 0.0022, kurtosis 0.011.
        assert!(
            mean.abs() < 0.02 && (var - 4.0).abs() < 0.06,
            "{mean} {var}"
        );
        assert!(
            lag1.abs() < 0.01 && (kurt - 3.0).abs() < 0.05,
            "{lag1} {kurt}"
        );
        // Held within a tick, the same for the same seed, attitude off.
        assert_eq!(n.at(1.001), n.at(1.019));
        assert_ne!(n.at(1.001)[0], n.at(1.021)[0]);
        assert_eq!(n.at(7.0)[4], 0.0);
        let m = SensorNoise::new(2.0, 0.0, 50.0, 4);
        assert_ne!(n.at(1.0)[0], m.at(1.0)[0]);
        // The table holds the same numbers as drawing on demand.
        let tab = n.clone().tabulate(100.0);
        assert!((0..7000).all(|k| tab.at(k as f64 * 0.0173) == n.at(k as f64 * 0.0173)));
    }
}
