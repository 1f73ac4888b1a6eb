//! Example-1-like batch inputs shared by the `evaluate` bench and the `time_evaluate`
//! example: joint positions within ±0.05 rad of the paper's, object mass 0-1 kg, link
//! masses 0.02-0.06 kg, grip 10 N, from a fixed-seed xorshift64* generator.

use graspstab::batch::BatchInputs;
use graspstab::Grasp;

/// The per-sample values, owned.
pub struct Samples {
    pub positions: Vec<f64>,
    pub object_mass: Vec<f64>,
    pub link_masses: Vec<f64>,
    pub grip: Vec<f64>,
}

impl Samples {
    /// `n` samples around the joint positions of `grasp`.
    pub fn new(grasp: &Grasp, n: usize) -> Self {
        let base: Vec<f64> = grasp
            .fingers
            .iter()
            .flat_map(|f| f.joints.iter().map(|j| j.position))
            .collect();
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = move || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut positions = Vec::with_capacity(n * base.len());
        let mut link_masses = Vec::with_capacity(n * base.len());
        let mut object_mass = Vec::with_capacity(n);
        for _ in 0..n {
            positions.extend(base.iter().map(|q| q + 0.1 * (uniform() - 0.5)));
            link_masses.extend(base.iter().map(|_| 0.02 + 0.04 * uniform()));
            object_mass.push(uniform());
        }
        Samples {
            positions,
            object_mass,
            link_masses,
            grip: vec![10.0; n],
        }
    }

    /// Positions and masses varied, the template's contact forces kept.
    pub fn fixed_forces(&self) -> BatchInputs<'_> {
        BatchInputs {
            joint_positions: Some(&self.positions),
            object_mass: Some(&self.object_mass),
            link_masses: Some(&self.link_masses),
            grip: None,
        }
    }

    /// Positions and masses varied, forces re-balanced with a 10 N grip per sample.
    pub fn balanced(&self) -> BatchInputs<'_> {
        BatchInputs {
            grip: Some(&self.grip),
            ..self.fixed_forces()
        }
    }
}
