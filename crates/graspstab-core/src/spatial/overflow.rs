//! The input that makes a spatial analysis overflow, for [`GraspError::Overflow`]: valid,
//! finite inputs whose results do not fit in double precision (e.g. forces of 1e300 N)
//! are refused with the key of the largest one, as in format 1.

use super::model::{ObjectCurvature, SolidShape, SpatialGrasp};
use crate::error::GraspError;

/// The [`GraspError::Overflow`] for `quantity`, naming the input of largest magnitude
/// among those the results scale with (lengths, masses, forces, gravity, stiffness,
/// curvatures; not the bounded rotations and unit axes).
#[cold]
pub(crate) fn overflow_error(grasp: &SpatialGrasp, quantity: &str) -> GraspError {
    let (largest_key, largest_value) = largest_input(grasp);
    GraspError::Overflow {
        quantity: quantity.to_owned(),
        largest_key,
        largest_value,
    }
}

/// The key and value of the input of largest magnitude (see [`overflow_error`]).
fn largest_input(grasp: &SpatialGrasp) -> (String, f64) {
    let mut best = (String::new(), 0.0_f64);
    let mut see = |key: &dyn Fn() -> String, values: &[f64]| {
        for (i, v) in values.iter().enumerate() {
            if best.0.is_empty() || v.abs() > best.1.abs() {
                let k = key();
                best = if values.len() > 1 {
                    (format!("{k}[{i}]"), *v)
                } else {
                    (k, *v)
                };
            }
        }
    };
    let o = &grasp.object;
    see(&|| "gravity".into(), grasp.gravity.as_slice());
    see(&|| "object.mass".into(), &[o.mass]);
    see(&|| "object.com".into(), o.com.as_slice());
    see(
        &|| "object.pose.xyz".into(),
        o.pose.translation.vector.as_slice(),
    );
    match &o.shape {
        Some(SolidShape::Sphere { radius }) | Some(SolidShape::Cylinder { radius, .. }) => {
            see(&|| "object.shape.radius".into(), &[*radius])
        }
        Some(SolidShape::Ellipsoid { semi_axes }) => {
            see(&|| "object.shape.semi_axes".into(), semi_axes.as_slice())
        }
        None => {}
    }
    for (k, f) in grasp.fingers.iter().enumerate() {
        let fk = |s: &str| format!("finger[{}].{s}", k + 1);
        see(&|| fk("base.xyz"), f.base.translation.vector.as_slice());
        for (l, j) in f.joints.iter().enumerate() {
            let jk = |s: &str| format!("finger[{}].joint[{}].{s}", k + 1, l + 1);
            see(&|| jk("offset.xyz"), j.offset.translation.vector.as_slice());
            see(&|| jk("position"), &[j.position]);
            see(&|| jk("mass"), &[j.mass]);
            see(&|| jk("com"), j.com.as_slice());
        }
        see(&|| fk("stiffness"), f.stiffness.as_slice());
        see(&|| fk("tip.center"), f.tip.center.as_slice());
        see(&|| fk("tip.radius"), &[f.tip.radius]);
        see(&|| fk("contact.force"), f.contact.force.as_slice());
        match f.contact.object_curvature {
            Some(ObjectCurvature::Umbilic(c)) => see(&|| fk("contact.object_curvature"), &[c]),
            Some(ObjectCurvature::Principal { k1, k2, .. }) => {
                see(&|| fk("contact.object_curvature"), &[k1, k2])
            }
            None => {}
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_input_is_named() {
        let planar = crate::examples::yamada_example(1, 0.5).unwrap();
        let mut g = super::super::embed::embed(&planar, None).unwrap();
        g.fingers[1].contact.force.z = -3e299;
        let e = overflow_error(&g, "the spatial stiffness H").to_string();
        assert!(e.contains("finger[2].contact.force[2] = -3e299"), "{e}");
    }
}
