//! The unit of a grasp-file key and the title of a sweep of it, for sweep plots (the
//! CLI's `sweep --plot` and Python's `sweep_plot` label their plots with them).

use super::GraspFile;
use crate::model::JointKind;

/// The SI unit of the numbers `key` addresses in `file` (`kg` for `object.mass`, `rad` or
/// `m` for a joint position depending on the joint kind, `""` for a pure number).
///
/// ```
/// use graspstab_core::file::{load, unit_of};
/// let file = load(std::path::Path::new("../../examples/three-finger-prismatic.toml")).unwrap();
/// assert_eq!(unit_of(&file, "object.mass"), "kg");
/// assert_eq!(unit_of(&file, "finger[*].joint[*].position"), "rad | m");
/// assert_eq!(unit_of(&file, "forces.grip"), "N");
/// ```
pub fn unit_of(file: &GraspFile, key: &str) -> String {
    let segments: Vec<&str> = key.split('.').collect();
    let last = segments
        .last()
        .map_or("", |s| s.split('[').next().unwrap_or(""));
    let joint_unit = |revolute: &str, prismatic: &str| -> String {
        let kinds = joint_kinds(file, key);
        let has = |k: JointKind| kinds.contains(&k);
        match (has(JointKind::Revolute), has(JointKind::Prismatic)) {
            (true, true) => format!("{revolute} | {prismatic}"),
            (false, true) => prismatic.into(),
            _ => revolute.into(),
        }
    };
    match last {
        "mass" => "kg".into(),
        "grip" | "force" => "N".into(),
        "gravity" => "m/s²".into(),
        "position" => joint_unit("rad", "m"),
        "stiffness" => joint_unit("N·m/rad", "N/m"),
        "angle" | "contact_angle" | "tip_angle" => "rad".into(),
        "angle_deg" | "contact_angle_deg" | "tip_angle_deg" | "position_deg" => "deg".into(),
        "object_curvature" | "curvature" => "1/m".into(),
        "x" | "y" | "radius" | "com" => "m".into(),
        _ => String::new(),
    }
}

/// The title of a sweep plot of `key`: "NAME: KEY varied", NAME the grasp's name, else
/// the file's origin.
///
/// ```
/// use graspstab_core::file::{load, sweep_title};
/// let file = load(std::path::Path::new("../../examples/yamada-example-1.toml")).unwrap();
/// assert_eq!(sweep_title(&file, "object.mass"), "yamada2015-example-1: object.mass varied");
/// ```
pub fn sweep_title(file: &GraspFile, key: &str) -> String {
    let name = if file.grasp.name.is_empty() {
        &file.origin
    } else {
        &file.grasp.name
    };
    format!("{name}: {key} varied")
}

/// The kinds of the joints a key like `finger[1].joint[*].position` (or
/// `finger[2].stiffness[0][1]`, all joints of the finger) addresses.
fn joint_kinds(file: &GraspFile, key: &str) -> Vec<JointKind> {
    let index = |segment: &str, name: &str| -> Option<Option<usize>> {
        let inner = segment
            .strip_prefix(name)?
            .strip_prefix('[')?
            .split(']')
            .next()?;
        Some(if inner == "*" {
            None
        } else {
            inner.parse::<usize>().ok().map(|i| i - 1)
        })
    };
    let segments: Vec<&str> = key.split('.').collect();
    let finger = segments
        .first()
        .and_then(|s| index(s, "finger"))
        .unwrap_or(None);
    let joint = segments
        .get(1)
        .and_then(|s| index(s, "joint"))
        .unwrap_or(None);
    file.grasp
        .fingers
        .iter()
        .enumerate()
        .filter(|(k, _)| finger.is_none_or(|f| f == *k))
        .flat_map(|(_, f)| {
            f.joints
                .iter()
                .enumerate()
                .filter(move |(l, _)| joint.is_none_or(|j| j == *l))
                .map(|(_, j)| j.kind)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(name: &str) -> GraspFile {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples")
            .join(name);
        crate::file::load(&path).unwrap()
    }

    #[test]
    fn units_follow_the_key_and_the_joint_kind() {
        let ex1 = file("yamada-example-1.toml");
        assert_eq!(unit_of(&ex1, "object.mass"), "kg");
        assert_eq!(unit_of(&ex1, "finger[*].joint[*].mass"), "kg");
        assert_eq!(unit_of(&ex1, "forces.grip"), "N");
        assert_eq!(unit_of(&ex1, "gravity[1]"), "m/s²");
        assert_eq!(unit_of(&ex1, "finger[1].joint[2].position"), "rad");
        assert_eq!(unit_of(&ex1, "finger[1].contact.object_curvature"), "1/m");
        assert_eq!(unit_of(&ex1, "finger[1].tip.radius"), "m");
        assert_eq!(unit_of(&ex1, "finger[1].base.x"), "m");
        assert_eq!(unit_of(&ex1, "finger[1].tip.contact_angle_deg"), "deg");
        let prismatic = file("three-finger-prismatic.toml");
        let kinds = joint_kinds(&prismatic, "finger[*].joint[*].position");
        assert!(kinds.contains(&JointKind::Prismatic));
        let mixed = unit_of(&prismatic, "finger[*].joint[*].position");
        assert_eq!(mixed, "rad | m");
        let one_prismatic = (1..=3)
            .flat_map(|k| (1..=3).map(move |l| format!("finger[{k}].joint[{l}].position")))
            .find(|key| unit_of(&prismatic, key) == "m");
        assert!(one_prismatic.is_some());
    }
}
