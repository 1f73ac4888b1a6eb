//! The planner's benchmark hand, shared by the `plan` bench and the `time_plan` example:
//! Example 1's two three-joint fingers (grip 10 N, m_o = 0) on an ellipse of semi-axes
//! 20 mm × 12 mm, each finger's outline position searched over an 80° arc around one end
//! (finger 1: −40°..40°, finger 2: 140°..220°), tip angles free.

use graspstab::examples::yamada_example;
use graspstab::plan::{FingerSearch, PositionSpan, SearchSpace, Span};
use graspstab::shape::Shape;
use graspstab::Grasp;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The template grasp and its search space.
pub fn hand_on_ellipse() -> (Grasp, SearchSpace) {
    let mut grasp = yamada_example(1, 0.0).expect("Example 1 is built in");
    grasp.object.shape = Some(Shape::ellipse(0.02, 0.012).expect("a valid ellipse"));
    let place = |lo: f64, hi: f64| {
        Some(FingerSearch {
            at: PositionSpan::Angle(Span::Range {
                lo: lo * DEG,
                hi: hi * DEG,
            }),
            tip_angle: None,
        })
    };
    let space = SearchSpace {
        fingers: vec![place(-40.0, 40.0), place(140.0, 220.0)],
        grip: Span::Fixed(10.0),
    };
    (grasp, space)
}
