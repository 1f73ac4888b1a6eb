//! Rotational stability of a rigid body under constant contact forces
//! (Svinin, Kaneko, Tsuji): the stiffness tensor K, the decomposition of contact forces
//! into gravity-balancing and internal parts, the virtual-spring parameters α_ij and the
//! stability conditions in terms of them.

pub mod decomposition;

pub use decomposition::{planar_gravity_part, planar_internal_part};
