//! The unit-free stability margin: H scaled by a characteristic length.
//!
//! H (eq 40) mixes N/m (translations), N (coupling) and N·m/rad (rotation), so "the
//! smallest eigenvalue" and any tolerance on it depend on the units. With a length L
//! (m) and D = diag(1, 1, 1/L), the *scaled stiffness* D H D is all in N/m: it is H for
//! the displacement (x_o, y_o, L·ζ_o), the rotation measured by the arc length it moves
//! a point at distance L. D H D and H are congruent, so they have the same numbers of
//! positive, zero and negative eigenvalues (Sylvester's law of inertia): no stability
//! boundary moves, only the tolerance test becomes unit-free. The **stability margin**
//! is the smallest scaled eigenvalue ([`super::GraspAnalysis::margin`]).
//!
//! L is, in this order ([`resolve_length`]): [`super::Options::length`] (the command
//! line's `--length`); the grasp's own [`crate::model::Grasp::length`] (the file key
//! `length`); the size R of the object's shape when it has one ([`crate::shape::Shape::size`],
//! the largest distance from the object-frame origin to the outline); else
//! [`contact_length`], the largest distance from the object-frame origin to a contact
//! point (1 m when every contact is at the origin).
//!
//! ```
//! use graspstab_core::analysis::margin::{contact_length, scaled_eigenvalues};
//! use graspstab_core::analysis::{analyse, Options};
//! let g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
//! let a = analyse(&g, &Options::default()).unwrap();
//! let l = contact_length(&g); // the fingertips touch the stadium 2 cm from its centre
//! assert!((l - 0.02).abs() < 1e-12);
//! assert_eq!(a.length, l);
//! assert_eq!(a.scaled_eigenvalues, scaled_eigenvalues(&a.stiffness, l));
//! assert!(a.margin() < 0.0); // Example 1 at m_o = 0.5 kg tips over
//! ```

use nalgebra::{Matrix3, Vector3};

use super::Options;
use crate::model::Grasp;

/// The ascending eigenvalues of D H D, D = diag(1, 1, 1/`length`), all in N/m.
///
/// ```
/// use graspstab_core::analysis::margin::scaled_eigenvalues;
/// use nalgebra::Matrix3;
/// // 400 N/m in x and y, 0.04 N·m/rad in rotation: at L = 1 cm the rotation is as stiff
/// // as the translations.
/// let h = Matrix3::from_diagonal(&nalgebra::Vector3::new(400.0, 400.0, 0.04));
/// let s = scaled_eigenvalues(&h, 0.01);
/// assert!((s - nalgebra::Vector3::new(400.0, 400.0, 400.0)).norm() < 1e-9);
/// ```
pub fn scaled_eigenvalues(h: &Matrix3<f64>, length: f64) -> Vector3<f64> {
    scaled_eigen(h, length).0
}

/// D H D for D = diag(1, 1, 1/`length`).
pub fn scaled_stiffness(h: &Matrix3<f64>, length: f64) -> Matrix3<f64> {
    let mut m = *h;
    for i in 0..3 {
        m[(i, 2)] /= length;
        m[(2, i)] /= length;
    }
    m
}

/// Eigenvalues (ascending) and unit eigenvectors (columns, in (x, y, L·ζ)) of D H D, as
/// [`crate::linalg`] orders and signs those of H.
#[inline]
pub(crate) fn scaled_eigen(h: &Matrix3<f64>, length: f64) -> (Vector3<f64>, Matrix3<f64>) {
    crate::linalg::sorted_eigen3(&scaled_stiffness(h, length))
}

/// The largest distance (m) from the object-frame origin to a contact point, from the
/// fingers' forward kinematics (0 for a grasp without fingers).
///
/// ```
/// use graspstab_core::analysis::margin::contact_length;
/// let g = graspstab_core::examples::yamada_example(1, 0.0).unwrap();
/// // Table 2's stadium: semicircle centres at x = ±1 cm, radius 1 cm, touched at its ends.
/// assert!((contact_length(&g) - 0.02).abs() < 1e-12);
/// ```
pub fn contact_length(grasp: &Grasp) -> f64 {
    let inverse = grasp.object.pose.inverse();
    grasp
        .fingers
        .iter()
        .map(|f| {
            let contact = f.for_each_link_frame(|_, _| ());
            (inverse * contact).translation().norm()
        })
        .fold(0.0, f64::max)
}

/// The length L of the scaled eigenvalues for `grasp` under `options`: `options.length`,
/// else `grasp.length`, else [`contact_length`] (1 m when that is 0).
///
/// ```
/// use graspstab_core::analysis::margin::{contact_length, resolve_length};
/// use graspstab_core::analysis::Options;
/// let mut g = graspstab_core::examples::yamada_example(1, 0.0).unwrap();
/// assert_eq!(resolve_length(&g, &Options::default()), contact_length(&g));
/// g.length = Some(0.05);
/// assert_eq!(resolve_length(&g, &Options::default()), 0.05);
/// let cli = Options { length: Some(0.1), ..Options::default() };
/// assert_eq!(resolve_length(&g, &cli), 0.1);
/// ```
pub fn resolve_length(grasp: &Grasp, options: &Options) -> f64 {
    resolve_length_with(grasp, options, || contact_length(grasp))
}

/// [`resolve_length`] with the contact length computed by `contact` (the analysis passes
/// the distances it already has) only when it is needed.
#[inline]
pub(crate) fn resolve_length_with(
    grasp: &Grasp,
    options: &Options,
    contact: impl FnOnce() -> f64,
) -> f64 {
    if let Some(l) = options.length {
        return l;
    }
    if let Some(l) = grasp.length {
        return l;
    }
    if let Some(shape) = &grasp.object.shape {
        // R, the largest distance from the object origin to the outline (stored).
        return shape.size();
    }
    let l = contact();
    if l > 0.0 && l.is_finite() {
        l
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaled_eigenvalues_have_the_signs_of_the_eigenvalues_and_the_scaled_quadratic_form() {
        // An indefinite H with coupling: D H D and H share the inertia, and the scaled
        // eigenvalues are those of H with the third row and column divided by L.
        let h = Matrix3::new(300.0, 5.0, -17.0, 5.0, 2000.0, 0.3, -17.0, 0.3, 0.6);
        for l in [1e-3, 0.03, 1.0, 40.0] {
            let s = scaled_eigenvalues(&h, l);
            let (e, _) = crate::linalg::sorted_eigen3(&h);
            for i in 0..3 {
                assert_eq!(s[i].signum(), e[i].signum(), "L = {l}");
            }
            // Against nalgebra's own solver on the explicitly scaled matrix.
            let d = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.0 / l));
            let mut reference: Vec<f64> = (d * h * d)
                .symmetric_eigenvalues()
                .iter()
                .copied()
                .collect();
            reference.sort_by(f64::total_cmp);
            for i in 0..3 {
                assert!((s[i] - reference[i]).abs() <= 1e-12 * s.amax(), "L = {l}");
            }
        }
    }

    #[test]
    fn a_pure_rotation_is_scaled_by_one_over_l_squared() {
        let h = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
        let s = scaled_eigenvalues(&h, 0.5);
        assert_eq!(s, Vector3::new(1.0, 2.0, 12.0));
    }
}
