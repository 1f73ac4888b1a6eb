//! Test helpers for spatial grasps: the planar embedding of grasp-file format 2 (the
//! contract "The planar embedding") built directly in Rust, independent of the file layer,
//! and small comparisons.
#![allow(dead_code)]
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use graspstab_core::model::{ContactModel, Fingertip, Grasp, JointKind};
use graspstab_core::se2::Pose;
use graspstab_core::spatial::model::*;
use nalgebra::{
    DMatrix, Isometry3, Matrix6, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3,
};

/// The shipped format 2 examples, `examples/spatial/*.toml`, sorted.
pub fn spatial_example_files() -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/spatial");
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

/// (x, y, angle) → (x, y, 0, Rot_z(angle)).
pub fn pose3(p: &Pose) -> Isometry3<f64> {
    let t = p.translation();
    Isometry3::from_parts(
        Translation3::new(t.x, t.y, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), p.angle()),
    )
}

/// An extra joint about an in-plane axis ("odd"), appended at the base of each finger.
#[derive(Clone, Copy, Debug)]
pub struct OddJoint {
    /// Axis in the base frame (in-plane).
    pub axis: [f64; 3],
    /// Its stiffness (N·m/rad).
    pub stiffness: f64,
}

/// The embedding E(P, O) of a planar grasp with out-of-plane curvature `kz` at every
/// contact (None: k_z = κ_o) and optionally one odd joint per finger at its base.
/// `None` when a tip cannot be embedded (a flat or concave explicit pad).
pub fn embed(planar: &Grasp, kz: Option<f64>, odd: Option<OddJoint>) -> Option<SpatialGrasp> {
    let mut fingers = Vec::new();
    for f in &planar.fingers {
        let mut joints = Vec::new();
        if let Some(o) = odd {
            let axis = Unit::new_normalize(Vector3::from(o.axis));
            joints.push(SpatialJoint::new(
                JointKind::Revolute,
                Isometry3::identity(),
                axis,
                0.0,
            ));
        }
        for j in &f.joints {
            let axis = match j.kind {
                JointKind::Revolute => Vector3::z_axis(),
                JointKind::Prismatic => Vector3::x_axis(),
            };
            let mut sj = SpatialJoint::new(j.kind, pose3(&j.offset), axis, j.position);
            sj.mass = j.mass;
            sj.com = Vector3::new(j.com.x, j.com.y, 0.0);
            joints.push(sj);
        }
        let tip = match f.tip {
            Fingertip::Round {
                offset,
                contact_angle,
                radius,
            } => {
                let a = contact_angle + offset.angle();
                let c = offset.translation();
                SphereTip::new(
                    Vector3::new(c.x, c.y, 0.0),
                    radius,
                    Unit::new_normalize(Vector3::new(a.cos(), a.sin(), 0.0)),
                )
            }
            Fingertip::Frame { frame, curvature } => {
                if !(curvature > 0.0) {
                    return None;
                }
                let r = 1.0 / curvature;
                let x = Vector3::new(frame.angle().cos(), frame.angle().sin(), 0.0);
                let o = frame.translation();
                SphereTip::new(
                    Vector3::new(o.x, o.y, 0.0) - x * r,
                    r,
                    Unit::new_normalize(x),
                )
            }
        };
        let c = &f.contact;
        let mut contact = SpatialContact::new(c.model, [c.force.x, c.force.y, 0.0]);
        contact.friction = c.friction;
        let n = joints.len();
        let mut stiffness = DMatrix::zeros(n, n);
        let shift = usize::from(odd.is_some());
        if let Some(o) = odd {
            stiffness[(0, 0)] = o.stiffness;
        }
        stiffness
            .view_mut((shift, shift), (f.joints.len(), f.joints.len()))
            .copy_from(&f.stiffness);
        let mut sf = SpatialFinger::new(f.name.clone(), pose3(&f.base), joints, tip, contact);
        sf.stiffness = stiffness;
        // The in-plane tangent (Σ_Lok's y axis) in the object frame.
        let frame = sf.contact_frame();
        let object = pose3(&planar.object.pose);
        let t = object.rotation.inverse() * (frame.rotation * -Vector3::y());
        sf.contact.object_curvature = Some(ObjectCurvature::Principal {
            k1: c.object_curvature,
            k2: kz.unwrap_or(c.object_curvature),
            direction: t,
        });
        fingers.push(sf);
    }
    let o = &planar.object;
    let mut object = SpatialObject::new(o.mass, pose3(&o.pose));
    object.com = Vector3::new(o.com.x, o.com.y, 0.0);
    let mut g = SpatialGrasp::new([planar.gravity.x, planar.gravity.y, 0.0], object, fingers);
    g.name = planar.name.clone();
    g.length = planar.length;
    Some(g)
}

/// Indices of the planar directions (x, y, θ_z) and the odd ones (z, θ_x, θ_y) in ε.
pub const EVEN: [usize; 3] = [0, 1, 5];
/// See [`EVEN`].
pub const ODD: [usize; 3] = [2, 3, 4];

/// The (x, y, θ_z) block.
pub fn even_block(h: &Matrix6<f64>) -> nalgebra::Matrix3<f64> {
    nalgebra::Matrix3::from_fn(|r, c| h[(EVEN[r], EVEN[c])])
}

/// The largest |entry| between even and odd directions.
pub fn cross_block(h: &Matrix6<f64>) -> f64 {
    let mut m: f64 = 0.0;
    for &e in &EVEN {
        for &o in &ODD {
            m = m.max(h[(e, o)].abs()).max(h[(o, e)].abs());
        }
    }
    m
}

/// A random rotation from three numbers in [0, 1) (uniform on SO(3), Shoemake).
pub fn rotation_from(u: [f64; 3]) -> Rotation3<f64> {
    let (a, b) = ((1.0 - u[0]).sqrt(), u[0].sqrt());
    let (t1, t2) = (
        2.0 * std::f64::consts::PI * u[1],
        2.0 * std::f64::consts::PI * u[2],
    );
    let q = nalgebra::Quaternion::new(b * t2.cos(), a * t1.sin(), a * t1.cos(), b * t2.sin());
    UnitQuaternion::from_quaternion(q).to_rotation_matrix()
}

/// A three-finger grasp of an ellipsoid by rolling fingers of three revolute joints with
/// skewed axes, link masses and a full stiffness, under gravity; forces arbitrary (not
/// balanced: the properties below hold off equilibrium too).
pub fn ellipsoid_grasp(model: ContactModel) -> SpatialGrasp {
    let semi = Vector3::new(0.04, 0.03, 0.025);
    let shape = SolidShape::Ellipsoid { semi_axes: semi };
    let object =
        SpatialObject::new(0.2, Isometry3::translation(0.01, -0.02, 0.005)).with_shape(shape);
    let mut object = object;
    object.com = Vector3::new(0.003, -0.002, 0.001);
    let dirs = [
        Vector3::new(1.0, 0.2, 0.1),
        Vector3::new(-0.5, 0.9, -0.2),
        Vector3::new(-0.4, -0.8, 0.3),
    ];
    let forces = [[-3.0, 0.4, -0.2], [-2.5, -0.1, 0.3], [-4.0, 0.2, 0.1]];
    let mut fingers = Vec::new();
    for (k, d) in dirs.iter().enumerate() {
        // The surface point along d and its outward normal (object frame).
        let p = d.component_div(&semi).normalize().component_mul(&semi);
        let n = p.component_div(&semi.component_mul(&semi)).normalize();
        let radius = 0.008;
        let centre_obj = p + n * radius;
        let centre = (object.pose * Point3::from(centre_obj)).coords;
        // A chain of three revolute joints with skewed axes, its base 8 cm away.
        let base_pos = centre + n * 0.08 + Vector3::new(0.0, 0.0, 0.01 * k as f64);
        let base = Isometry3::from_parts(
            Translation3::from(base_pos),
            UnitQuaternion::from_euler_angles(0.3 * k as f64, -0.2, 0.5 + k as f64),
        );
        let axes = [
            Vector3::new(0.1, 0.2, 1.0),
            Vector3::new(1.0, -0.3, 0.2),
            Vector3::new(0.2, 1.0, 0.4),
        ];
        let offsets = [
            Isometry3::identity(),
            Isometry3::from_parts(
                Translation3::new(0.03, 0.01, 0.0),
                UnitQuaternion::from_euler_angles(0.1, 0.2, -0.3),
            ),
            Isometry3::from_parts(
                Translation3::new(0.025, -0.005, 0.01),
                UnitQuaternion::from_euler_angles(-0.2, 0.1, 0.4),
            ),
        ];
        let joints: Vec<SpatialJoint> = (0..3)
            .map(|i| {
                let mut j = SpatialJoint::new(
                    JointKind::Revolute,
                    offsets[i],
                    Unit::new_normalize(axes[i]),
                    0.2 * i as f64 - 0.1,
                );
                j.mass = 0.02;
                j.com = Vector3::new(0.01, 0.002, -0.001);
                j
            })
            .collect();
        let tmp = SpatialFinger::new(
            "tmp",
            base,
            joints.clone(),
            SphereTip::new(Vector3::zeros(), radius, Vector3::x_axis()),
            SpatialContact::new(model, [0.0; 3]),
        );
        let last = tmp.last_link_frame();
        let centre_local = (last.inverse() * Point3::from(centre)).coords;
        let dir_world = -(object.pose.rotation * n);
        let dir_local = last.rotation.inverse() * dir_world;
        let tip = SphereTip::new(centre_local, radius, Unit::new_normalize(dir_local));
        let f = if model == ContactModel::Sliding {
            [forces[k][0], 0.0, 0.0]
        } else {
            forces[k]
        };
        let mut finger = SpatialFinger::new(
            format!("f{}", k + 1),
            base,
            joints,
            tip,
            SpatialContact::new(model, f),
        );
        finger.stiffness = nalgebra::DMatrix::from_row_slice(
            3,
            3,
            &[2.0, 0.3, 0.1, 0.3, 1.5, -0.2, 0.1, -0.2, 1.0],
        );
        fingers.push(finger);
    }
    SpatialGrasp::new([0.0, 0.0, -9.81], object, fingers)
}
