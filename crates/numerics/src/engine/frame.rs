//! The initial tangent frame of a spectrum run: the identity, a seeded random orthonormal
//! frame, or one given by the caller.
//!
//! A full frame (`k = n`) may start anywhere: the volume of every leading `j`-dimensional
//! subspace grows at a sum of `j` distinct exponents (Oseledets), so the sorted spectrum does
//! not depend on it. A partial frame does: the first `k` unit vectors of a system with
//! invariant coordinate subspaces (a decoupled channel, a symmetric vehicle) never turn
//! towards the fastest directions, and give `k` exponents that need not be the largest. A
//! random frame lies in no such subspace with probability one, so a partial spectrum starts
//! from one unless the caller asks for the identity (the paper's channel exponents need it).

use crate::linalg::Householder;

/// Seed of the random frame when none is given.
pub const DEFAULT_FRAME_SEED: u64 = 1;

/// Which initial frame a run starts from.
#[derive(Debug, Clone, PartialEq)]
pub enum InitialFrame {
    /// The identity for a full spectrum, a random frame of this seed for fewer exponents.
    Auto {
        /// Seed of the random frame (default [`DEFAULT_FRAME_SEED`]).
        seed: u64,
    },
    /// The first `k` unit vectors (the paper's channel exponents).
    Identity,
    /// A random orthonormal frame: Gaussian columns from `seed`, orthonormalised.
    Random {
        /// Seed of the generator (the same seed gives the same frame on every machine).
        seed: u64,
    },
    /// The caller's frame, column-major `n × k` (used as given).
    Given(Vec<f64>),
}

/// The frame a run started from, as reported (serialised as `"identity"`,
/// `"random (seed S)"` or `"given"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameUsed {
    /// The first `k` unit vectors.
    Identity,
    /// A random orthonormal frame of this seed.
    Random {
        /// Its seed.
        seed: u64,
    },
    /// The caller's frame.
    Given,
}

impl FrameUsed {
    /// As reported: `identity`, `random (seed S)` or `given`.
    pub fn label(self) -> String {
        match self {
            FrameUsed::Identity => "identity".into(),
            FrameUsed::Random { seed } => format!("random (seed {seed})"),
            FrameUsed::Given => "given".into(),
        }
    }
}

impl serde::Serialize for FrameUsed {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        ser.serialize_str(&self.label())
    }
}

impl Default for InitialFrame {
    /// [`InitialFrame::Auto`] with [`DEFAULT_FRAME_SEED`].
    fn default() -> Self {
        InitialFrame::Auto {
            seed: DEFAULT_FRAME_SEED,
        }
    }
}

impl InitialFrame {
    /// What this choice is for `k` of `n` exponents.
    pub fn resolve(&self, n: usize, k: usize) -> FrameUsed {
        match self {
            InitialFrame::Auto { .. } if k == n => FrameUsed::Identity,
            InitialFrame::Auto { seed } => FrameUsed::Random { seed: *seed },
            InitialFrame::Identity => FrameUsed::Identity,
            InitialFrame::Random { seed } => FrameUsed::Random { seed: *seed },
            InitialFrame::Given(_) => FrameUsed::Given,
        }
    }

    /// The frame, column-major `n × k` (a given frame must have `n k` entries: checked by
    /// the settings' validation).
    pub fn build(&self, n: usize, k: usize) -> Vec<f64> {
        match (self, self.resolve(n, k)) {
            (InitialFrame::Given(f), _) => f.clone(),
            (_, FrameUsed::Random { seed }) => random_frame(n, k, seed),
            _ => identity_frame(n, k),
        }
    }
}

/// The first `k` unit vectors of `R^n`, column-major.
pub fn identity_frame(n: usize, k: usize) -> Vec<f64> {
    let mut q = vec![0.0; n * k];
    for j in 0..k {
        q[j * n + j] = 1.0;
    }
    q
}

/// A random orthonormal `n × k` frame (column-major): independent standard normal entries
/// (SplitMix64 and Box–Muller), orthonormalised by Householder QR with a positive diagonal,
/// which makes it Haar-distributed on the Stiefel manifold.
pub fn random_frame(n: usize, k: usize, seed: u64) -> Vec<f64> {
    let mut a = gaussians(n * k, seed);
    let mut r = vec![0.0; k];
    Householder::new(n, k).factor(&mut a, &mut r);
    a
}

/// `count` independent standard normal numbers from `seed` (SplitMix64 and Box–Muller):
/// the same on every machine.
pub fn gaussians(count: usize, seed: u64) -> Vec<f64> {
    let mut state = seed;
    let mut uniform = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        // In (0, 1]: never 0, so the logarithm below is finite.
        ((z >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    };
    let mut a = Vec::with_capacity(count + 1);
    while a.len() < count {
        let (u1, u2) = (uniform(), uniform());
        let radius = (-2.0 * u1.ln()).sqrt();
        let angle = std::f64::consts::TAU * u2;
        a.push(radius * angle.cos());
        a.push(radius * angle.sin());
    }
    a.truncate(count);
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_random_frame_is_orthonormal_reproducible_and_off_the_axes() {
        for (n, k) in [(1, 1), (3, 1), (5, 3), (12, 12), (40, 7)] {
            let q = random_frame(n, k, 7);
            assert_eq!(q, random_frame(n, k, 7), "same seed, same frame");
            assert_ne!(q, random_frame(n, k, 8), "another seed, another frame");
            for i in 0..k {
                for j in 0..k {
                    let dot: f64 = (0..n).map(|r| q[i * n + r] * q[j * n + r]).sum();
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!(
                        (dot - want).abs() < 1e-13,
                        "n {n} k {k}: <q{i}, q{j}> = {dot}"
                    );
                }
            }
            if n > 1 {
                // No column lies in a coordinate subspace.
                assert!(q.iter().all(|v| v.abs() > 1e-12), "n {n} k {k}");
            }
        }
    }

    #[test]
    fn the_frame_chosen_by_auto_is_the_identity_only_for_a_full_frame() {
        let auto = InitialFrame::default();
        assert_eq!(auto.resolve(4, 4), FrameUsed::Identity);
        assert_eq!(
            auto.resolve(4, 2),
            FrameUsed::Random {
                seed: DEFAULT_FRAME_SEED
            }
        );
        assert_eq!(InitialFrame::Identity.build(3, 2), identity_frame(3, 2));
        assert_eq!(auto.build(4, 2), random_frame(4, 2, DEFAULT_FRAME_SEED));
        assert_eq!(
            InitialFrame::Auto { seed: 5 }.build(4, 2),
            random_frame(4, 2, 5)
        );
        assert_eq!(FrameUsed::Random { seed: 3 }.label(), "random (seed 3)");
    }

    #[test]
    fn random_columns_are_unbiased() {
        // Haar: each entry of a unit column has mean 0 and variance 1/n.
        let (n, draws) = (4, 4000);
        let (mut mean, mut var) = (0.0, 0.0);
        for seed in 0..draws {
            let q = random_frame(n, 1, seed);
            mean += q[2];
            var += q[2] * q[2];
        }
        mean /= draws as f64;
        var /= draws as f64;
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((var - 0.25).abs() < 0.02, "{var}");
    }
}
