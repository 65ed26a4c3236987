//! Reference problems with published Lyapunov spectra, which every integrator and
//! estimator is run against (the diffsol way).
//!
//! | system | parameters | spectrum |
//! |---|---|---|
//! | [`Lorenz`] | σ = 10, ρ = 28, β = 8/3 | 0.9056, 0, −14.5723 (Viswanath 1998, sum −(σ+1+β)) |
//! | [`Rossler`] | a = b = 0.2, c = 5.7 | 0.0714, 0, −5.3943 (Sprott 2003) |
//! | [`Henon`] | a = 1.4, b = 0.3 | 0.41922, −1.62319 (Sprott 2003, sum ln b) |
//! | [`Logistic`] | r = 4 | ln 2 (exact) |
//! | [`Linear`] | matrix A | real parts of the eigenvalues of A (exact) |
//! | [`Lorenz96`] | N = 40, F = 8 | λ1 ≈ 1.7 (Karimi & Paul 2010); sum −N (exact: trace J = −N) |

use crate::error::RhsError;
use crate::scalar::Scalar;
use crate::system::{Flow, Map};

/// The Lorenz (1963) flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lorenz {
    /// Prandtl number σ.
    pub sigma: f64,
    /// Rayleigh number ρ.
    pub rho: f64,
    /// Geometric factor β.
    pub beta: f64,
}

impl Default for Lorenz {
    fn default() -> Self {
        Self {
            sigma: 10.0,
            rho: 28.0,
            beta: 8.0 / 3.0,
        }
    }
}

impl Flow for Lorenz {
    fn dim(&self) -> usize {
        3
    }
    #[inline]
    fn rhs<T: Scalar>(&self, _t: f64, s: &[T], d: &mut [T]) -> Result<(), RhsError> {
        let (x, y, z) = (s[0], s[1], s[2]);
        d[0] = (y - x) * self.sigma;
        d[1] = x * (-z + self.rho) - y;
        d[2] = x * y - z * self.beta;
        Ok(())
    }
}

/// Lorenz's 1996 model, `dx_i/dt = (x_{i+1} − x_{i−2}) x_{i−1} − x_i + F`, indices
/// periodic: `trace J = −N` everywhere, so the full spectrum sums to `−N`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lorenz96 {
    /// Number of variables N (at least 4).
    pub n: usize,
    /// Forcing F.
    pub forcing: f64,
}

impl Default for Lorenz96 {
    fn default() -> Self {
        Self {
            n: 40,
            forcing: 8.0,
        }
    }
}

impl Flow for Lorenz96 {
    fn dim(&self) -> usize {
        self.n
    }
    #[inline]
    fn rhs<T: Scalar>(&self, _t: f64, x: &[T], d: &mut [T]) -> Result<(), RhsError> {
        let n = self.n;
        for i in 0..n {
            let (p, m1, m2) = (x[(i + 1) % n], x[(i + n - 1) % n], x[(i + n - 2) % n]);
            d[i] = (p - m2) * m1 - x[i] + self.forcing;
        }
        Ok(())
    }
    /// Row `i` reads `x_{i-2}, x_{i-1}, x_i, x_{i+1}` (periodic): four non-zeros a row.
    fn sparsity(&self) -> Option<crate::sparse::Sparsity> {
        let n = self.n;
        let rows: Vec<Vec<usize>> = (0..n)
            .map(|i| vec![(i + n - 2) % n, (i + n - 1) % n, (i + 1) % n])
            .collect();
        let pattern = crate::sparse::Pattern::from_rows(&rows).ok()?;
        Some(crate::sparse::Sparsity::natural(pattern))
    }
}

/// The Rössler (1976) flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rossler {
    /// Parameter a.
    pub a: f64,
    /// Parameter b.
    pub b: f64,
    /// Parameter c.
    pub c: f64,
}

impl Default for Rossler {
    fn default() -> Self {
        Self {
            a: 0.2,
            b: 0.2,
            c: 5.7,
        }
    }
}

impl Flow for Rossler {
    fn dim(&self) -> usize {
        3
    }
    #[inline]
    fn rhs<T: Scalar>(&self, _t: f64, s: &[T], d: &mut [T]) -> Result<(), RhsError> {
        let (x, y, z) = (s[0], s[1], s[2]);
        d[0] = -y - z;
        d[1] = x + y * self.a;
        d[2] = z * (x - self.c) + self.b;
        Ok(())
    }
}

/// The Hénon (1976) map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Henon {
    /// Parameter a.
    pub a: f64,
    /// Parameter b (the Jacobian determinant is −b).
    pub b: f64,
}

impl Default for Henon {
    fn default() -> Self {
        Self { a: 1.4, b: 0.3 }
    }
}

impl Map for Henon {
    fn dim(&self) -> usize {
        2
    }
    #[inline]
    fn next<T: Scalar>(&self, _n: u64, s: &[T], out: &mut [T]) {
        out[0] = -(s[0] * s[0]) * self.a + s[1] + 1.0;
        out[1] = s[0] * self.b;
    }
}

/// The logistic map `x ↦ r x (1 − x)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Logistic {
    /// Growth rate r.
    pub r: f64,
}

impl Default for Logistic {
    fn default() -> Self {
        Self { r: 4.0 }
    }
}

impl Map for Logistic {
    fn dim(&self) -> usize {
        1
    }
    #[inline]
    fn next<T: Scalar>(&self, _n: u64, s: &[T], out: &mut [T]) {
        out[0] = s[0] * (-s[0] + 1.0) * self.r;
    }
}

/// The linear flow `dx/dt = A x`: its exponents are the real parts of the eigenvalues.
#[derive(Debug, Clone, PartialEq)]
pub struct Linear {
    /// Dimension.
    pub n: usize,
    /// The matrix A, row-major `n × n`.
    pub a: Vec<f64>,
}

impl Flow for Linear {
    fn dim(&self) -> usize {
        self.n
    }
    fn rhs<T: Scalar>(&self, _t: f64, x: &[T], d: &mut [T]) -> Result<(), RhsError> {
        for i in 0..self.n {
            let mut s = T::from(0.0);
            for j in 0..self.n {
                s += x[j] * self.a[i * self.n + j];
            }
            d[i] = s;
        }
        Ok(())
    }
    /// The non-zeros of `A`, in the states' own order; a row that is a unit vector
    /// `e_v` (`ẋᵢ = x_v`) declares `i` a second-order state unless `v` is one itself.
    fn sparsity(&self) -> Option<crate::sparse::Sparsity> {
        let n = self.n;
        let rows: Vec<Vec<usize>> = (0..n)
            .map(|i| (0..n).filter(|&j| self.a[i * n + j] != 0.0).collect())
            .collect();
        let unit = |i: usize| match rows[i][..] {
            [v] if v != i && self.a[i * n + v] == 1.0 => Some(v),
            _ => None,
        };
        let pairs = (0..n)
            .filter_map(|i| unit(i).map(|v| (i, v)))
            .filter(|&(_, v)| unit(v).is_none())
            .collect();
        let pattern = crate::sparse::Pattern::from_rows(&rows).expect("columns are below n");
        let sparsity = crate::sparse::Sparsity::natural(pattern).with_second_order(pairs);
        Some(sparsity.expect("unit rows whose velocity is no position make valid pairs"))
    }
}

/// `n` independent samples uniform on [0, 1) from a 64-bit LCG with `seed`: the noise
/// series the time-series tests hold chaos against.
pub fn white_noise(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}

/// The x component of the Lorenz attractor sampled every `dt` (RK4 at that step), `n`
/// samples after a transient of 100 time units from (1, 1, 1): the standard test series
/// for time-series estimators (λ1 = 0.906 per time unit).
pub fn lorenz_x(n: usize, dt: f64) -> Vec<f64> {
    use crate::integrate::{Rk4, StateOnly, Stepper};
    let sys = Lorenz::default();
    let (mut x, mut t, mut discard) = (vec![1.0, 1.0, 1.0], 0.0, 0.0);
    let mut stepper = Rk4::new(dt);
    let mut run = |t: &mut f64, x: &mut Vec<f64>, to: f64| {
        stepper
            .advance(
                &mut StateOnly::new(&sys),
                t,
                x,
                to,
                &mut discard,
                f64::INFINITY,
            )
            .expect("the Lorenz flow is bounded");
    };
    run(&mut t, &mut x, 100.0);
    (0..n)
        .map(|i| {
            run(&mut t, &mut x, 100.0 + (i + 1) as f64 * dt);
            x[0]
        })
        .collect()
}
