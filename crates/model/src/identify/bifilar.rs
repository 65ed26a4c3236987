//! The bifilar pendulum, eq. 29: `I = m g r² / (ω² a)`, with `r` the distance from the
//! centre of mass to each wire (m), `a` the wire length (m) and `ω` the angular frequency
//! of the oscillation (rad/s; the paper calls it the period, but its Table 1 gives rad/s).

/// A value with its standard uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Measured {
    /// The value.
    pub value: f64,
    /// Standard uncertainty (same unit; 0 when unknown).
    pub sigma: f64,
}

impl Measured {
    /// A value known exactly.
    pub fn exact(value: f64) -> Self {
        Self { value, sigma: 0.0 }
    }
}

/// A bifilar-pendulum measurement.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Bifilar {
    /// Mass (kg).
    pub mass: Measured,
    /// Centre of mass to each wire (m).
    pub r: Measured,
    /// Wire length (m).
    pub a: Measured,
    /// Angular frequency (rad/s).
    pub omega: Measured,
    /// Gravity (m/s²).
    pub gravity: f64,
}

/// The inertia (kg·m²) with its uncertainty, propagated to first order:
/// `(σ_I/I)² = (σ_m/m)² + (2σ_r/r)² + (σ_a/a)² + (2σ_ω/ω)²`.
pub fn inertia(b: &Bifilar) -> Measured {
    let i = b.mass.value * b.gravity * b.r.value.powi(2) / (b.omega.value.powi(2) * b.a.value);
    let rel = ((b.mass.sigma / b.mass.value).powi(2)
        + (2.0 * b.r.sigma / b.r.value).powi(2)
        + (b.a.sigma / b.a.value).powi(2)
        + (2.0 * b.omega.sigma / b.omega.value).powi(2))
    .sqrt();
    Measured {
        value: i,
        sigma: i * rel,
    }
}

/// The mass (kg) that eq. 29 implies for an inertia `i` (kg·m²) and a pendulum geometry.
pub fn implied_mass(i: f64, r: f64, a: f64, omega: f64, gravity: f64) -> f64 {
    i * omega * omega * a / (gravity * r * r)
}

/// The paper's Table 1: axis, r (m), ω (rad/s), a (m), inertia (kg·m²).
pub const PAPER_TABLE_1: [(&str, f64, f64, f64, f64); 3] = [
    ("Ixx", 0.287, 3.738, 0.316, 0.287),
    ("Iyy", 0.282, 3.717, 0.325, 0.314),
    ("Izz", 0.235, 5.180, 0.605, 0.147),
];

/// One row of Table 1 with the mass eq. 29 implies for it (the `identify inertia
/// --paper-table1` record).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Table1Row {
    /// Axis (`Ixx`, `Iyy`, `Izz`).
    pub axis: &'static str,
    /// Centre of mass to each wire (m).
    pub r: f64,
    /// Angular frequency (rad/s).
    pub omega: f64,
    /// Wire length (m).
    pub a: f64,
    /// The printed inertia (kg·m²).
    pub inertia: f64,
    /// The mass eq. 29 implies (kg).
    pub implied_mass: f64,
}

/// Table 1's rows with their implied masses at gravity `gravity` (m/s²).
pub fn table1_masses(gravity: f64) -> Vec<Table1Row> {
    PAPER_TABLE_1
        .iter()
        .map(|&(axis, r, omega, a, inertia)| Table1Row {
            axis,
            r,
            omega,
            a,
            inertia,
            implied_mass: implied_mass(inertia, r, a, omega, gravity),
        })
        .collect()
}

/// An inertia identification: the inertia and the angular frequency it came from, with
/// the damped-sine fit when a series gave the frequency (the `identify inertia` record).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct InertiaRecord {
    /// Inertia (kg·m²).
    pub inertia: f64,
    /// Its standard uncertainty (kg·m²).
    pub inertia_sigma: f64,
    /// Angular frequency (rad/s).
    pub omega: f64,
    /// Its standard uncertainty (rad/s).
    pub omega_sigma: f64,
    /// The fit of the oscillation, when a series was given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fit: Option<crate::identify::SineFit>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_1_rows_imply_different_masses() {
        let masses: Vec<f64> = PAPER_TABLE_1
            .iter()
            .map(|(_, r, w, a, i)| implied_mass(*i, *r, *a, *w, 9.81))
            .collect();
        // docs/model.md §10: about 1.6, 1.8 and 4.4 kg.
        for (m, want) in masses.iter().zip([1.57, 1.81, 4.40]) {
            assert!((m - want).abs() < 0.01, "{masses:?}");
        }
        // And eq. 29 gives back the inertia from the implied mass.
        let (_, r, w, a, i) = PAPER_TABLE_1[0];
        let b = Bifilar {
            mass: Measured::exact(masses[0]),
            r: Measured::exact(r),
            a: Measured::exact(a),
            omega: Measured::exact(w),
            gravity: 9.81,
        };
        assert!((inertia(&b).value - i).abs() < 1e-12);
    }

    #[test]
    fn uncertainty_propagates_to_first_order() {
        let b = Bifilar {
            mass: Measured {
                value: 1.8,
                sigma: 0.018,
            },
            r: Measured {
                value: 0.25,
                sigma: 0.0,
            },
            a: Measured {
                value: 0.5,
                sigma: 0.0,
            },
            omega: Measured {
                value: 4.0,
                sigma: 0.04,
            },
            gravity: 9.81,
        };
        let i = inertia(&b);
        // 1 % in m and 1 % in ω (counted twice): √(1 + 4) % = 2.236 %.
        assert!((i.sigma / i.value - 0.05f64.sqrt() / 10.0).abs() < 1e-12);
        // Against a finite difference of eq. 29 in ω.
        let h = 1e-6;
        let plus = inertia(&Bifilar {
            omega: Measured::exact(4.0 + h),
            ..b
        })
        .value;
        let minus = inertia(&Bifilar {
            omega: Measured::exact(4.0 - h),
            ..b
        })
        .value;
        let d_domega = (plus - minus) / (2.0 * h);
        assert!((d_domega.abs() * 0.04 / i.value - 0.02).abs() < 1e-8);
    }
}
