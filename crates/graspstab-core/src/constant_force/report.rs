//! The JSON report of a constant-force analysis (`graspstab forces`, Python).

use serde::Serialize;

use crate::constant_force::analysis::ConstantForceAnalysis;
use crate::constant_force::input::{ConstantForceInput, Load};
use crate::error::Result;

/// The report `format` value of [`ConstantForceReport`].
const REPORT_FORMAT: &str = "graspstab-constant-force-report/1";

/// The JSON report of one constant-force file: its name, file, how the load was given,
/// and every field of [`ConstantForceAnalysis`] at the top level (`K`, `eigenvalues`,
/// `f_G`, `f_I`, `alpha`, `K_G`, `K_I`, `gamma`, `verdict`, ...).
///
/// ```
/// let text = "format = 1\nmass = 0.1\ngravity = [0.0, -9.8]\n\
///     [[contact]]\npoint = [0.02, 0.0]\nforce = [-10.0, 0.49]\n\
///     [[contact]]\npoint = [-0.02, 0.0]\nforce = [10.0, 0.49]\n";
/// # #[cfg(feature = "toml")] {
/// let report = graspstab_core::constant_force::analyse_toml(text, "squeeze.toml").unwrap();
/// let json = serde_json::to_value(&report).unwrap();
/// assert_eq!(json["given"], "forces");
/// assert!((json["K"][0][0].as_f64().unwrap() + 0.4).abs() < 1e-15);
/// assert_eq!(json["verdict"]["stable"], false);
/// # }
/// ```
#[derive(Clone, Debug, Serialize)]
pub struct ConstantForceReport {
    /// `graspstab-constant-force-report/1`.
    pub format: &'static str,
    /// The file's `name`, if any.
    pub name: Option<String>,
    /// The file name as given (the `origin`).
    pub file: String,
    /// `forces` or `alpha`: how the file gave the load.
    pub given: &'static str,
    /// The analysis.
    #[serde(flatten)]
    pub analysis: ConstantForceAnalysis,
}

impl ConstantForceReport {
    /// Analyses `input` ([`ConstantForceInput::analyse`]) and wraps the result; `origin`
    /// names the source (a file name, `-`, or e.g. `python`).
    ///
    /// ```
    /// use graspstab_core::constant_force::{ConstantForceInput, ConstantForceReport, Load};
    /// use nalgebra::{DMatrix, DVector};
    /// let input = ConstantForceInput {
    ///     name: Some("pull".into()), dim: 2, mass: 0.0, gravity: DVector::zeros(2),
    ///     points: DMatrix::from_row_slice(2, 2, &[0.02, 0.0, -0.02, 0.0]),
    ///     load: Load::Alpha { alpha: DVector::from_vec(vec![0.4]), pairs: None },
    /// };
    /// let r = ConstantForceReport::new(&input, "python").unwrap();
    /// assert_eq!((r.given, r.name.as_deref()), ("alpha", Some("pull")));
    /// assert!(r.analysis.verdict.stable);
    /// ```
    pub fn new(input: &ConstantForceInput, origin: &str) -> Result<Self> {
        Ok(ConstantForceReport {
            format: REPORT_FORMAT,
            name: input.name.clone(),
            file: origin.to_string(),
            given: match input.load {
                Load::Forces(_) => "forces",
                Load::Alpha { .. } => "alpha",
            },
            analysis: input.analyse()?,
        })
    }
}
