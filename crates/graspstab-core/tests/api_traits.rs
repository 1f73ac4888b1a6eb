//! The public types a grasp planner holds or sends between threads are `Send + Sync`,
//! `Clone` and `Debug` (Rust API guidelines C-SEND-SYNC, C-COMMON-TRAITS): checked at
//! compile time, so a change that loses one fails here rather than in a user's build.

use graspstab_core::analysis::sensitivity::{FingerSensitivity, Sensitivity};
use graspstab_core::analysis::{FingerAnalysis, StabilityCondition};
use graspstab_core::batch::BatchResults;
use graspstab_core::boundary::{Boundaries, BoundaryOptions};
use graspstab_core::constant_force::ConstantForceAnalysis;
use graspstab_core::file::{FileError, GraspFile};
use graspstab_core::verify::{Comparison, VerifyOptions};
use graspstab_core::{
    Contact, Evaluator, Finger, Grasp, GraspAnalysis, GraspError, Joint, Object, Options, Pose,
};

fn shareable<T: Send + Sync + Clone + std::fmt::Debug + 'static>() {}

#[test]
fn planner_facing_types_are_send_sync_clone_debug() {
    shareable::<Pose>();
    shareable::<Joint>();
    shareable::<Contact>();
    shareable::<Finger>();
    shareable::<Object>();
    shareable::<Grasp>();
    shareable::<Options>();
    shareable::<Evaluator>();
    shareable::<GraspAnalysis>();
    shareable::<FingerAnalysis>();
    shareable::<StabilityCondition>();
    shareable::<Sensitivity>();
    shareable::<FingerSensitivity>();
    shareable::<BatchResults>();
    shareable::<GraspFile>();
    shareable::<FileError>();
    shareable::<GraspError>();
    shareable::<ConstantForceAnalysis>();
    shareable::<VerifyOptions>();
    shareable::<Comparison>();
    shareable::<BoundaryOptions>();
    shareable::<Boundaries>();
}

#[test]
fn errors_are_std_errors() {
    fn error<E: std::error::Error + Send + Sync + 'static>() {}
    error::<GraspError>();
    error::<FileError>();
}
