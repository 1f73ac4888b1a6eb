//! Fingers on an object outline: the geometry checks of a grasp whose object has a
//! [`Shape`](crate::shape::Shape) ([`geometry`]).
//!
//! ```
//! use graspstab_core::placement::geometry::check_geometry;
//! use graspstab_core::shape::Shape;
//! // The paper's Example 1 is a stadium of two 1 cm semicircles 2 cm apart.
//! let mut grasp = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
//! grasp.object.shape = Some(Shape::stadium(0.02, 0.01).unwrap());
//! check_geometry(&grasp).unwrap(); // both fingertips touch it, nothing enters it
//! ```

pub mod geometry;
