//! [`SpatialGraspFile::to_toml`]: a complete format 2 grasp file for a spatial grasp.

use std::fmt::Write;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use super::SpatialGraspFile;
use crate::file::write::{next_toward, num, string};
use crate::file::ForcesMode;
use crate::model::JointKind;
use crate::spatial::embed::yaw;
use crate::spatial::model::{ObjectCurvature, SolidShape, SpatialFinger, SpatialGrasp};

fn vec3(v: &Vector3<f64>) -> String {
    format!("[{}, {}, {}]", num(v.x), num(v.y), num(v.z))
}

/// An angle a with `rpy = [0, 0, a]` reading back to exactly `q`, when `q` is a rotation
/// about z whose (w, z) one of the floats next to 2·atan2(z, w) reproduces.
fn exact_yaw(q: &UnitQuaternion<f64>) -> Option<f64> {
    if q.i != 0.0 || q.j != 0.0 {
        return None;
    }
    let start = 2.0 * q.k.atan2(q.w);
    let (mut up, mut down) = (start, start);
    for _ in 0..8 {
        for a in [up, down] {
            let y = yaw(a);
            if y.w == q.w && y.k == q.k {
                return Some(a);
            }
        }
        up = next_toward(up, f64::INFINITY);
        down = next_toward(down, f64::NEG_INFINITY);
    }
    None
}

/// A pose as `{ xyz = .., rpy = [0, 0, a] }` for a rotation about z that reads back
/// exactly, else `{ xyz = .., quat = [w, x, y, z] }` (the identity rotation left out).
fn pose(p: &Isometry3<f64>) -> String {
    let q = &p.rotation;
    let xyz = vec3(&p.translation.vector);
    if *q == UnitQuaternion::identity() {
        return format!("{{ xyz = {xyz} }}");
    }
    match exact_yaw(q) {
        Some(a) => format!("{{ xyz = {xyz}, rpy = [0.0, 0.0, {}] }}", num(a)),
        None => format!(
            "{{ xyz = {xyz}, quat = [{}, {}, {}, {}] }}",
            num(q.w),
            num(q.i),
            num(q.j),
            num(q.k)
        ),
    }
}

impl SpatialGraspFile {
    /// A complete format 2 file for this grasp that reads back to the same grasp, bit for
    /// bit: numbers in Rust's shortest round-trip form, rotations about z as
    /// `rpy = [0, 0, a]` when an `a` gives the stored quaternion exactly, else as `quat`;
    /// unit vectors as stored (their norm is 1 to round-off, so they are not normalised
    /// again). In balance mode the forces are left out (solved again on reading); the
    /// object pose is always written.
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/spatial/ellipsoid-three-finger.toml");
    /// let file = graspstab_core::file::spatial::load(std::path::Path::new(path)).unwrap();
    /// let again = graspstab_core::file::spatial::parse_str(&file.to_toml(), "copy.toml").unwrap();
    /// assert_eq!(again.grasp, file.grasp);
    /// ```
    pub fn to_toml(&self) -> String {
        write_grasp(&self.grasp, self.forces)
    }
}

fn write_grasp(g: &SpatialGrasp, forces: ForcesMode) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "format = 2");
    if !g.name.is_empty() {
        let _ = writeln!(s, "name = {}", string(&g.name));
    }
    let _ = writeln!(s, "gravity = {}", vec3(&g.gravity));
    if let Some(l) = g.length {
        let _ = writeln!(s, "length = {}", num(l));
    }
    let _ = writeln!(s, "\n[object]\nmass = {}", num(g.object.mass));
    if g.object.com != Vector3::zeros() {
        let _ = writeln!(s, "com = {}", vec3(&g.object.com));
    }
    let _ = writeln!(s, "pose = {}", pose(&g.object.pose));
    if let Some(shape) = &g.object.shape {
        let _ = writeln!(s, "  [object.shape]");
        match shape {
            SolidShape::Sphere { radius } => {
                let _ = writeln!(s, "  type = \"sphere\"\n  radius = {}", num(*radius));
            }
            SolidShape::Ellipsoid { semi_axes } => {
                let _ = writeln!(
                    s,
                    "  type = \"ellipsoid\"\n  semi_axes = {}",
                    vec3(semi_axes)
                );
            }
            SolidShape::Cylinder { radius, length } => {
                let _ = writeln!(s, "  type = \"cylinder\"\n  radius = {}", num(*radius));
                if let Some(l) = length {
                    let _ = writeln!(s, "  length = {}", num(*l));
                }
            }
        }
    }
    if let ForcesMode::Balance { grip } = forces {
        let _ = writeln!(s, "\n[forces]\nmode = \"balance\"\ngrip = {}", num(grip));
    }
    for f in &g.fingers {
        write_finger(&mut s, f, forces);
    }
    s
}

fn write_finger(s: &mut String, f: &SpatialFinger, forces: ForcesMode) {
    let _ = writeln!(s, "\n[[finger]]\nname = {}", string(&f.name));
    let _ = writeln!(s, "base = {}", pose(&f.base));
    let n = f.joints.len();
    let diagonal = f.stiffness.shape() == (n, n)
        && (0..n).all(|i| (0..n).all(|j| i == j || f.stiffness[(i, j)] == 0.0));
    if !diagonal {
        let rows: Vec<String> = f
            .stiffness
            .row_iter()
            .map(|r| {
                let xs: Vec<String> = r.iter().map(|v| num(*v)).collect();
                format!("[{}]", xs.join(", "))
            })
            .collect();
        let _ = writeln!(s, "stiffness = [{}]", rows.join(", "));
    }
    for (l, j) in f.joints.iter().enumerate() {
        let kind = match j.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        let _ = writeln!(s, "  [[finger.joint]]\n  type = \"{kind}\"");
        if j.offset != Isometry3::identity() {
            let _ = writeln!(s, "  offset = {}", pose(&j.offset));
        }
        let _ = writeln!(s, "  axis = {}", vec3(&j.axis));
        let _ = writeln!(s, "  position = {}", num(j.position));
        if diagonal {
            let _ = writeln!(s, "  stiffness = {}", num(f.stiffness[(l, l)]));
        }
        if j.mass != 0.0 {
            let _ = writeln!(s, "  mass = {}", num(j.mass));
        }
        if j.com != Vector3::zeros() {
            let _ = writeln!(s, "  com = {}", vec3(&j.com));
        }
        if let Some(t) = j.torque_limit {
            let _ = writeln!(s, "  torque_limit = {}", num(t));
        }
    }
    let _ = writeln!(
        s,
        "  [finger.tip]\n  offset = {{ xyz = {} }}\n  radius = {}\n  contact_direction = {}",
        vec3(&f.tip.center),
        num(f.tip.radius),
        vec3(&f.tip.contact_direction)
    );
    let c = &f.contact;
    let _ = writeln!(s, "  [finger.contact]\n  model = \"{}\"", c.model.as_str());
    if forces == ForcesMode::Explicit {
        let _ = writeln!(s, "  force = {}", vec3(&c.force));
    }
    if let Some(mu) = c.friction {
        let _ = writeln!(s, "  friction = {}", num(mu));
    }
    match &c.object_curvature {
        None => {}
        Some(ObjectCurvature::Umbilic(k)) => {
            let _ = writeln!(s, "  object_curvature = {}", num(*k));
        }
        Some(ObjectCurvature::Principal { k1, k2, direction }) => {
            let _ = writeln!(
                s,
                "  object_curvature = [{}, {}]\n  object_curvature_direction = {}",
                num(*k1),
                num(*k2),
                vec3(direction)
            );
        }
    }
}
