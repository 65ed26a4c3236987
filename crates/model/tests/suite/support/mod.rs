//! Typed scenarios for the model's tests: the presets changed in Rust, as a library user
//! changes them (the string overrides live at the CLI's edge).
#![allow(dead_code)]

use tetherlyap_model::scenario::{
    CableFile, ConstantTensionFile, FixedLengthFile, LumpedMassFile, RotorsFile, Scenario,
    ScenarioFile, TetherFile,
};

/// The `paper` preset changed by `change`, checked and built.
pub fn paper(change: impl FnOnce(&mut ScenarioFile)) -> Scenario {
    let mut f = ScenarioFile::paper();
    change(&mut f);
    f.build("test").unwrap()
}

/// The `paper-flight` preset changed by `change`, checked and built.
pub fn paper_flight(change: impl FnOnce(&mut ScenarioFile)) -> Scenario {
    let mut f = ScenarioFile::preset("paper-flight").unwrap();
    change(&mut f);
    f.build("test").unwrap()
}

/// The paper's cable material.
pub fn cable() -> CableFile {
    *ScenarioFile::paper().tether.cable().unwrap()
}

/// The paper's cable's weight per metre λ = ρ s g (N/m).
pub fn cable_weight() -> f64 {
    let c = cable();
    c.density * c.section_area * ScenarioFile::paper().environment.gravity
}

/// A winch holding `tension` (N).
pub fn constant_tension(tension: f64) -> TetherFile {
    TetherFile::ConstantTension(ConstantTensionFile {
        cable: cable(),
        tension,
    })
}

/// A fixed paid-out `length` (m) of stiffness `stiffness` (N).
pub fn fixed_length(length: f64, stiffness: f64) -> TetherFile {
    TetherFile::FixedLength(FixedLengthFile {
        cable: cable(),
        length,
        stiffness,
    })
}

/// A chain of `nodes` point masses, `length` (m), `stiffness` (N).
pub fn lumped_mass(length: f64, stiffness: f64, nodes: usize) -> TetherFile {
    TetherFile::LumpedMass(LumpedMassFile::new(cable(), length, stiffness, nodes))
}

/// An open-loop schedule of rows `[t (s), rpm1, rpm2, rpm3, rpm4]`.
pub fn schedule(rows: &[[f64; 5]]) -> Option<RotorsFile> {
    Some(RotorsFile {
        schedule: rows.iter().map(|r| r.to_vec()).collect(),
    })
}

/// No drag at all.
pub fn no_drag(f: &mut ScenarioFile) {
    f.vehicle.drag_linear = [0.0; 3];
    f.vehicle.drag_quadratic = [0.0; 3];
    f.vehicle.drag_rotational = [0.0; 3];
}

/// A 64-bit LCG's uniform deviates: the tests' reproducible random states.
pub struct Lcg(pub u64);

impl Lcg {
    /// Uniform on `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// `x` with every state from index 12 on (the cable's, the winch's) moved by a
    /// uniform deviate on `±by`, the rigid body's 12 kept.
    pub fn perturb_past_body(&mut self, x: &[f64], by: f64) -> Vec<f64> {
        x.iter()
            .enumerate()
            .map(|(i, v)| {
                if i >= 12 {
                    v + self.uniform(-by, by)
                } else {
                    *v
                }
            })
            .collect()
    }
}
