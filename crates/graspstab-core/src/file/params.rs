//! [`GraspFile::get`] and [`GraspFile::set`]: every number of a grasp file by its key path.

use super::error::{closest, unknown_key_reason, FileError};
use super::ranges::{self, Ranged};
use super::{ForcesMode, GraspFile};
use crate::error::Shown;
use crate::model::{Fingertip, Grasp, JointKind};
use crate::placement::grasp::{FingerPlace, PlacementRecord};
use crate::placement::outline::OutlineAt;
use crate::placement::snap::SnapRecord;
use crate::se2::Pose;

type Res<T> = Result<T, FileError>;

/// An index in a key path: `[3]` or `[*]`.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Index {
    One(usize),
    All,
}

/// One segment of a key path: `joint[2]` → name `joint`, indices `[2]`.
#[derive(Clone, Debug)]
struct Segment<'k> {
    name: &'k str,
    indices: Vec<Index>,
}

fn parse_key(key: &str) -> Option<Vec<Segment<'_>>> {
    key.split('.')
        .map(|part| {
            let (name, mut rest) = part.find('[').map_or((part, ""), |i| part.split_at(i));
            let mut indices = Vec::new();
            while !rest.is_empty() {
                let close = rest.find(']')?;
                let inner = rest.get(1..close)?.trim();
                indices.push(if inner == "*" {
                    Index::All
                } else {
                    Index::One(inner.parse().ok()?)
                });
                rest = rest.get(close + 1..)?;
            }
            (!name.is_empty()).then_some(Segment { name, indices })
        })
        .collect()
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum PoseField {
    X,
    Y,
    Angle,
    AngleDeg,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum PoseOf {
    Object,
    Base(usize),
    Offset(usize, usize),
    TipOffset(usize),
    TipFrame(usize),
}

/// One number of the grasp file (finger and joint indices 0-based here).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Target {
    Gravity(usize),
    ObjectMass,
    ObjectCom(usize),
    Pose(PoseOf, PoseField),
    Grip,
    FingerStiffness(usize, usize, usize),
    Position(usize, usize),
    /// The position of a revolute joint in degrees.
    PositionDeg(usize, usize),
    JointStiffness(usize, usize),
    JointMass(usize, usize),
    JointCom(usize, usize, usize),
    ContactAngle(usize, bool),
    Radius(usize),
    Curvature(usize),
    ObjectCurvature(usize),
    Force(usize, usize),
    Friction(usize),
    /// `finger[k].place.at.angle` (or `_deg` when true).
    PlaceAngle(usize, bool),
    /// `finger[k].place.at.s`.
    PlaceS(usize),
    /// `finger[k].place.tip_angle` (or `_deg` when true).
    PlaceTipAngle(usize, bool),
}

const TOP: &[&str] = &["gravity", "object", "forces", "finger"];
const OBJECT: &[&str] = &["mass", "com", "pose"];
const FORCES: &[&str] = &["grip"];
const FINGER: &[&str] = &["base", "stiffness", "joint", "tip", "place", "contact"];
const PLACE: &[&str] = &["at", "tip_angle", "tip_angle_deg"];
const AT: &[&str] = &["angle", "angle_deg", "s"];
const JOINT: &[&str] = &[
    "position",
    "position_deg",
    "stiffness",
    "mass",
    "com",
    "offset",
];
const ROUND_TIP: &[&str] = &["offset", "contact_angle", "contact_angle_deg", "radius"];
const FRAME_TIP: &[&str] = &["frame", "curvature"];
const CONTACT: &[&str] = &["object_curvature", "force", "friction"];
const POSE: &[&str] = &["x", "y", "angle", "angle_deg"];

/// Resolves a key pattern against the current grasp into concrete targets.
struct Resolver<'a> {
    key: &'a str,
    file: &'a GraspFile,
}

impl Resolver<'_> {
    fn error(&self, reason: impl Into<String>) -> FileError {
        FileError {
            file: self.file.origin.clone(),
            line: None,
            column: None,
            key: self.key.to_owned(),
            reason: reason.into(),
        }
    }

    fn unknown(&self, name: &str, known: &[&str]) -> FileError {
        self.error(unknown_key_reason(name, known))
    }

    fn grasp(&self) -> &Grasp {
        &self.file.grasp
    }

    /// Expands one index over `0..len`; `base` is 1 for tables (`finger[1]`), 0 for arrays.
    fn expand(&self, seg: &Segment, which: usize, len: usize, base: usize) -> Res<Vec<usize>> {
        let idx = match seg.indices.get(which) {
            Some(i) => *i,
            None => {
                return Err(self.error(format!(
                    "`{}` needs an index: `{}[{}]` (or `[*]` for all)",
                    seg.name, seg.name, base
                )))
            }
        };
        match idx {
            Index::All => Ok((0..len).collect()),
            Index::One(i) if i >= base && i - base < len => Ok(vec![i - base]),
            Index::One(i) => Err(self.error(format!(
                "index {i} of `{}` is out of range: valid are {base}..={}",
                seg.name,
                len + base - 1
            ))),
        }
    }

    fn no_index(&self, seg: &Segment) -> Res<()> {
        if seg.indices.is_empty() {
            Ok(())
        } else {
            Err(self.error(format!("`{}` takes no index", seg.name)))
        }
    }

    fn indices_count(&self, seg: &Segment, n: usize) -> Res<()> {
        if seg.indices.len() == n {
            return Ok(());
        }
        let example = match (seg.name, n) {
            ("finger" | "joint", _) => format!("`{}[1]`", seg.name),
            (_, 2) => format!("`{}[0][1]`", seg.name),
            _ => format!("`{}[0]`", seg.name),
        };
        let count = if n == 1 { "one index" } else { "two indices" };
        Err(self.error(format!(
            "`{}` needs {count}, e.g. {example} (`[*]` for all), got {}",
            seg.name,
            seg.indices.len()
        )))
    }

    fn leaf<'s>(&self, segs: &'s [Segment<'s>], known: &[&str]) -> Res<&'s Segment<'s>> {
        match segs {
            [one] => Ok(one),
            [] => Err(self.error(format!(
                "the key names a table, not a number: add one of {}",
                known.join(", ")
            ))),
            [_, extra, ..] => Err(self.error(format!(
                "`{}` has no sub-key `{}`",
                segs[0].name, extra.name
            ))),
        }
    }

    fn pose_field(&self, segs: &[Segment], of: PoseOf) -> Res<Vec<Target>> {
        let seg = self.leaf(segs, POSE)?;
        self.no_index(seg)?;
        let field = match seg.name {
            "x" => PoseField::X,
            "y" => PoseField::Y,
            "angle" => PoseField::Angle,
            "angle_deg" => PoseField::AngleDeg,
            other => return Err(self.unknown(other, POSE)),
        };
        Ok(vec![Target::Pose(of, field)])
    }

    fn resolve(&self, segs: &[Segment]) -> Res<Vec<Target>> {
        let Some((head, rest)) = segs.split_first() else {
            return Err(self.error("empty key"));
        };
        match head.name {
            "gravity" => {
                self.indices_count(head, 1)?;
                self.no_rest(rest)?;
                Ok(self
                    .expand(head, 0, 2, 0)?
                    .into_iter()
                    .map(Target::Gravity)
                    .collect())
            }
            "object" => {
                self.no_index(head)?;
                let seg = rest
                    .first()
                    .ok_or_else(|| self.error("add `.mass`, `.com[i]` or `.pose.x|y|angle`"))?;
                match seg.name {
                    "mass" => {
                        self.no_index(seg)?;
                        self.no_rest(&rest[1..])?;
                        Ok(vec![Target::ObjectMass])
                    }
                    "com" => {
                        self.indices_count(seg, 1)?;
                        self.no_rest(&rest[1..])?;
                        Ok(self
                            .expand(seg, 0, 2, 0)?
                            .into_iter()
                            .map(Target::ObjectCom)
                            .collect())
                    }
                    "pose" => {
                        self.no_index(seg)?;
                        self.pose_field(&rest[1..], PoseOf::Object)
                    }
                    other => Err(self.unknown(other, OBJECT)),
                }
            }
            "forces" => {
                self.no_index(head)?;
                let seg = self.leaf(rest, FORCES)?;
                match seg.name {
                    "grip" => {
                        self.no_index(seg)?;
                        Ok(vec![Target::Grip])
                    }
                    other => Err(self.unknown(other, FORCES)),
                }
            }
            "finger" => {
                self.indices_count(head, 1)?;
                let mut ks = self.expand(head, 0, self.grasp().fingers.len(), 1)?;
                if head.indices == [Index::All] && rest.first().is_some_and(|s| s.name == "place") {
                    // `finger[*].place.…`: the placed fingers.
                    ks.retain(|&k| self.file.is_placed(k));
                    if ks.is_empty() {
                        return Err(self.error(
                            "no finger of this grasp is placed (none has `[finger.place]`)",
                        ));
                    }
                }
                let mut out = Vec::new();
                for k in ks {
                    out.extend(self.finger(k, rest)?);
                }
                Ok(out)
            }
            other => Err(self.unknown(other, TOP)),
        }
    }

    fn no_rest(&self, rest: &[Segment]) -> Res<()> {
        match rest.first() {
            None => Ok(()),
            Some(s) => Err(self.error(format!("a number has no sub-key `{}`", s.name))),
        }
    }

    fn finger(&self, k: usize, rest: &[Segment]) -> Res<Vec<Target>> {
        let finger = self
            .grasp()
            .fingers
            .get(k)
            .ok_or_else(|| self.error(format!("there is no finger[{}]", k + 1)))?;
        let n = finger.joints.len();
        let seg = rest
            .first()
            .ok_or_else(|| self.error(format!("add one of {}", FINGER.join(", "))))?;
        let tail = &rest[1..];
        match seg.name {
            "base" => {
                self.no_index(seg)?;
                self.pose_field(tail, PoseOf::Base(k))
            }
            "stiffness" => {
                self.indices_count(seg, 2)?;
                self.no_rest(tail)?;
                let mut out = Vec::new();
                for i in self.expand(seg, 0, n, 0)? {
                    for j in self.expand(seg, 1, n, 0)? {
                        out.push(Target::FingerStiffness(k, i, j));
                    }
                }
                Ok(out)
            }
            "joint" => {
                self.indices_count(seg, 1)?;
                let mut out = Vec::new();
                for l in self.expand(seg, 0, n, 1)? {
                    out.extend(self.joint(k, l, tail)?);
                }
                Ok(out)
            }
            "tip" => {
                self.no_index(seg)?;
                self.tip(k, tail)
            }
            "place" => {
                self.no_index(seg)?;
                self.place(k, tail)
            }
            "contact" => {
                self.no_index(seg)?;
                let leaf = self.leaf(tail, CONTACT)?;
                match leaf.name {
                    "object_curvature" => {
                        self.no_index(leaf)?;
                        Ok(vec![Target::ObjectCurvature(k)])
                    }
                    "friction" => {
                        self.no_index(leaf)?;
                        Ok(vec![Target::Friction(k)])
                    }
                    "force" => {
                        self.indices_count(leaf, 1)?;
                        Ok(self
                            .expand(leaf, 0, 2, 0)?
                            .into_iter()
                            .map(|i| Target::Force(k, i))
                            .collect())
                    }
                    other => Err(self.unknown(other, CONTACT)),
                }
            }
            other => Err(self.unknown(other, FINGER)),
        }
    }

    fn joint(&self, k: usize, l: usize, rest: &[Segment]) -> Res<Vec<Target>> {
        let seg = rest
            .first()
            .ok_or_else(|| self.error(format!("add one of {}", JOINT.join(", "))))?;
        let tail = &rest[1..];
        if seg.name == "offset" {
            self.no_index(seg)?;
            return self.pose_field(tail, PoseOf::Offset(k, l));
        }
        self.no_rest(tail)?;
        match seg.name {
            "position_deg" => {
                self.no_index(seg)?;
                let kind = self
                    .grasp()
                    .fingers
                    .get(k)
                    .and_then(|f| f.joints.get(l))
                    .map(|j| j.kind);
                if kind != Some(JointKind::Revolute) {
                    return Err(self.error(format!(
                        "finger[{}].joint[{}] is prismatic: its position is a length, set `position` (m)",
                        k + 1,
                        l + 1
                    )));
                }
                Ok(vec![Target::PositionDeg(k, l)])
            }
            "position" | "stiffness" | "mass" => {
                self.no_index(seg)?;
                Ok(vec![match seg.name {
                    "position" => Target::Position(k, l),
                    "stiffness" => Target::JointStiffness(k, l),
                    _ => Target::JointMass(k, l),
                }])
            }
            "com" => {
                self.indices_count(seg, 1)?;
                Ok(self
                    .expand(seg, 0, 2, 0)?
                    .into_iter()
                    .map(|i| Target::JointCom(k, l, i))
                    .collect())
            }
            other => Err(self.unknown(other, JOINT)),
        }
    }

    fn place(&self, k: usize, rest: &[Segment]) -> Res<Vec<Target>> {
        if !self.file.is_placed(k) {
            return Err(self.error(format!(
                "finger[{}] is not placed (it has no `[finger.place]`)",
                k + 1
            )));
        }
        let seg = rest
            .first()
            .ok_or_else(|| self.error(format!("add one of {}", PLACE.join(", "))))?;
        self.no_index(seg)?;
        let tail = &rest[1..];
        match seg.name {
            "at" => {
                let leaf = self.leaf(tail, AT)?;
                self.no_index(leaf)?;
                Ok(vec![match leaf.name {
                    "angle" => Target::PlaceAngle(k, false),
                    "angle_deg" => Target::PlaceAngle(k, true),
                    "s" => Target::PlaceS(k),
                    other => return Err(self.unknown(other, AT)),
                }])
            }
            "tip_angle" | "tip_angle_deg" => {
                self.no_rest(tail)?;
                Ok(vec![Target::PlaceTipAngle(k, seg.name == "tip_angle_deg")])
            }
            other => Err(self.unknown(other, PLACE)),
        }
    }

    fn tip(&self, k: usize, rest: &[Segment]) -> Res<Vec<Target>> {
        let round = matches!(
            self.grasp().fingers.get(k).map(|f| f.tip),
            Some(Fingertip::Round { .. })
        );
        let seg = rest.first().ok_or_else(|| self.error("add a tip key"))?;
        let tail = &rest[1..];
        let known = if round { ROUND_TIP } else { FRAME_TIP };
        if !known.contains(&seg.name) {
            let other_form = if round { FRAME_TIP } else { ROUND_TIP };
            if other_form.contains(&seg.name) {
                return Err(self.error(format!(
                    "finger[{}] has a {} tip; its keys are {}",
                    k + 1,
                    if round { "round" } else { "frame + curvature" },
                    known.join(", ")
                )));
            }
            return Err(self.unknown(seg.name, known));
        }
        self.no_index(seg)?;
        match seg.name {
            "offset" => self.pose_field(tail, PoseOf::TipOffset(k)),
            "frame" => self.pose_field(tail, PoseOf::TipFrame(k)),
            name => {
                self.no_rest(tail)?;
                Ok(vec![match name {
                    "contact_angle" => Target::ContactAngle(k, false),
                    "contact_angle_deg" => Target::ContactAngle(k, true),
                    "radius" => Target::Radius(k),
                    _ => Target::Curvature(k),
                }])
            }
        }
    }
}

fn pose_get(p: &Pose, field: PoseField) -> f64 {
    match field {
        PoseField::X => p.translation().x,
        PoseField::Y => p.translation().y,
        PoseField::Angle => p.angle(),
        PoseField::AngleDeg => p.angle().to_degrees(),
    }
}

fn pose_set(p: &mut Pose, field: PoseField, v: f64) {
    let (t, a) = (p.translation(), p.angle());
    *p = match field {
        PoseField::X => Pose::new(v, t.y, a),
        PoseField::Y => Pose::new(t.x, v, a),
        PoseField::Angle => Pose::new(t.x, t.y, v),
        PoseField::AngleDeg => Pose::new(t.x, t.y, v.to_radians()),
    };
}

impl GraspFile {
    fn targets(&self, key: &str) -> Res<Vec<Target>> {
        let resolver = Resolver { key, file: self };
        let segs = parse_key(key).ok_or_else(|| {
            resolver.error("malformed key: write it as in the file, e.g. `finger[1].joint[2].mass` (`[*]` for all)")
        })?;
        resolver.resolve(&segs).map_err(|mut e| {
            if let Some(top) = segs.first().map(|s| s.name) {
                if !TOP.contains(&top) && !e.reason.contains("did you mean") {
                    e.reason = unknown_key_reason(top, TOP);
                }
            }
            e
        })
    }

    fn pose_ref(&self, of: PoseOf) -> Option<Pose> {
        let g = &self.grasp;
        match of {
            PoseOf::Object => Some(g.object.pose),
            PoseOf::Base(k) => g.fingers.get(k).map(|f| f.base),
            PoseOf::Offset(k, l) => g.fingers.get(k)?.joints.get(l).map(|j| j.offset),
            PoseOf::TipOffset(k) => match g.fingers.get(k)?.tip {
                Fingertip::Round { offset, .. } => Some(offset),
                Fingertip::Frame { .. } => None,
            },
            PoseOf::TipFrame(k) => match g.fingers.get(k)?.tip {
                Fingertip::Frame { frame, .. } => Some(frame),
                Fingertip::Round { .. } => None,
            },
        }
    }

    fn pose_mut(&mut self, of: PoseOf) -> Option<&mut Pose> {
        let g = &mut self.grasp;
        match of {
            PoseOf::Object => Some(&mut g.object.pose),
            PoseOf::Base(k) => g.fingers.get_mut(k).map(|f| &mut f.base),
            PoseOf::Offset(k, l) => g
                .fingers
                .get_mut(k)?
                .joints
                .get_mut(l)
                .map(|j| &mut j.offset),
            PoseOf::TipOffset(k) => match &mut g.fingers.get_mut(k)?.tip {
                Fingertip::Round { offset, .. } => Some(offset),
                Fingertip::Frame { .. } => None,
            },
            PoseOf::TipFrame(k) => match &mut g.fingers.get_mut(k)?.tip {
                Fingertip::Frame { frame, .. } => Some(frame),
                Fingertip::Round { .. } => None,
            },
        }
    }

    fn value(&self, t: Target) -> Option<f64> {
        let g = &self.grasp;
        let f = |k: usize| g.fingers.get(k);
        match t {
            Target::Gravity(i) => g.gravity.get(i).copied(),
            Target::ObjectMass => Some(g.object.mass),
            Target::ObjectCom(i) => g.object.com.get(i).copied(),
            Target::Pose(of, field) => self.pose_ref(of).map(|p| pose_get(&p, field)),
            Target::Grip => match self.forces {
                ForcesMode::Balance { grip } => Some(grip),
                ForcesMode::Explicit => None,
            },
            Target::FingerStiffness(k, i, j) => f(k)?.stiffness.get((i, j)).copied(),
            Target::Position(k, l) => f(k)?.joints.get(l).map(|j| j.position),
            Target::PositionDeg(k, l) => f(k)?.joints.get(l).map(|j| j.position.to_degrees()),
            Target::JointStiffness(k, l) => f(k)?.stiffness.get((l, l)).copied(),
            Target::JointMass(k, l) => f(k)?.joints.get(l).map(|j| j.mass),
            Target::JointCom(k, l, i) => f(k)?.joints.get(l)?.com.get(i).copied(),
            Target::ContactAngle(k, deg) => match f(k)?.tip {
                Fingertip::Round { contact_angle, .. } => Some(if deg {
                    contact_angle.to_degrees()
                } else {
                    contact_angle
                }),
                Fingertip::Frame { .. } => None,
            },
            Target::Radius(k) => match f(k)?.tip {
                Fingertip::Round { radius, .. } => Some(radius),
                Fingertip::Frame { .. } => None,
            },
            Target::Curvature(k) => match f(k)?.tip {
                Fingertip::Frame { curvature, .. } => Some(curvature),
                Fingertip::Round { .. } => None,
            },
            Target::ObjectCurvature(k) => Some(f(k)?.contact.object_curvature),
            Target::Force(k, i) => f(k)?.contact.force.get(i).copied(),
            Target::Friction(k) => f(k)?.contact.friction,
            Target::PlaceAngle(..) | Target::PlaceS(_) | Target::PlaceTipAngle(..) => {
                self.place_value(t)
            }
        }
    }

    /// A `place` key's value: as given, else the placement's (the ray angle of the
    /// contact point when `at` is an `s`, its `s` when it is an angle, the solved θ_k).
    fn place_value(&self, t: Target) -> Option<f64> {
        let (k, deg) = match t {
            Target::PlaceAngle(k, deg) | Target::PlaceTipAngle(k, deg) => (k, deg),
            Target::PlaceS(k) => (k, false),
            _ => return None,
        };
        let place = self.places.get(k).copied().flatten()?;
        let record = self.records.get(k).and_then(Option::as_ref);
        let angle = |a: f64| if deg { a.to_degrees() } else { a };
        match (t, place.at) {
            (Target::PlaceAngle(..), OutlineAt::Angle(a)) => Some(angle(a)),
            (Target::PlaceAngle(..), OutlineAt::S(_)) => {
                record.map(|r| angle(r.contact_point.y.atan2(r.contact_point.x)))
            }
            (Target::PlaceS(_), OutlineAt::S(s)) => Some(s),
            (Target::PlaceS(_), OutlineAt::Angle(_)) => record.map(|r| r.s),
            _ => place
                .tip_angle
                .or_else(|| record.and_then(|r| r.tip_angle))
                .map(angle),
        }
    }

    /// Writes one value; `None` when the target does not exist in this grasp.
    fn write(&mut self, t: Target, v: f64) -> Option<()> {
        if let Target::Pose(of, field) = t {
            pose_set(self.pose_mut(of)?, field, v);
            return Some(());
        }
        match t {
            Target::PlaceAngle(k, deg) => {
                let place = self.places.get_mut(k)?.as_mut()?;
                place.at = OutlineAt::Angle(if deg { v.to_radians() } else { v });
                return Some(());
            }
            Target::PlaceS(k) => {
                self.places.get_mut(k)?.as_mut()?.at = OutlineAt::S(v);
                return Some(());
            }
            Target::PlaceTipAngle(k, deg) => {
                if !matches!(self.grasp.fingers.get(k)?.tip, Fingertip::Round { .. }) {
                    return None;
                }
                self.places.get_mut(k)?.as_mut()?.tip_angle =
                    Some(if deg { v.to_radians() } else { v });
                return Some(());
            }
            _ => {}
        }
        if let Target::Grip = t {
            return match &mut self.forces {
                ForcesMode::Balance { grip } => {
                    *grip = v;
                    Some(())
                }
                ForcesMode::Explicit => None,
            };
        }
        let g = &mut self.grasp;
        let slot: &mut f64 = match t {
            Target::Gravity(i) => g.gravity.get_mut(i)?,
            Target::ObjectMass => &mut g.object.mass,
            Target::ObjectCom(i) => g.object.com.get_mut(i)?,
            Target::FingerStiffness(k, i, j) => {
                let s = &mut g.fingers.get_mut(k)?.stiffness;
                // Keep the matrix symmetric: a key names one entry and its mirror.
                *s.get_mut((j, i))? = v;
                s.get_mut((i, j))?
            }
            Target::Position(k, l) => &mut g.fingers.get_mut(k)?.joints.get_mut(l)?.position,
            Target::PositionDeg(k, l) => {
                g.fingers.get_mut(k)?.joints.get_mut(l)?.position = v.to_radians();
                return Some(());
            }
            Target::JointStiffness(k, l) => g.fingers.get_mut(k)?.stiffness.get_mut((l, l))?,
            Target::JointMass(k, l) => &mut g.fingers.get_mut(k)?.joints.get_mut(l)?.mass,
            Target::JointCom(k, l, i) => g.fingers.get_mut(k)?.joints.get_mut(l)?.com.get_mut(i)?,
            Target::ContactAngle(k, deg) => match &mut g.fingers.get_mut(k)?.tip {
                Fingertip::Round { contact_angle, .. } => {
                    *contact_angle = if deg { v.to_radians() } else { v };
                    return Some(());
                }
                Fingertip::Frame { .. } => return None,
            },
            Target::Radius(k) => match &mut g.fingers.get_mut(k)?.tip {
                Fingertip::Round { radius, .. } => radius,
                Fingertip::Frame { .. } => return None,
            },
            Target::Curvature(k) => match &mut g.fingers.get_mut(k)?.tip {
                Fingertip::Frame { curvature, .. } => curvature,
                Fingertip::Round { .. } => return None,
            },
            Target::ObjectCurvature(k) => &mut g.fingers.get_mut(k)?.contact.object_curvature,
            Target::Force(k, i) => g.fingers.get_mut(k)?.contact.force.get_mut(i)?,
            Target::Friction(k) => {
                g.fingers.get_mut(k)?.contact.friction = Some(v);
                return Some(());
            }
            Target::Pose(..)
            | Target::Grip
            | Target::PlaceAngle(..)
            | Target::PlaceS(_)
            | Target::PlaceTipAngle(..) => return None,
        };
        *slot = v;
        Some(())
    }

    fn missing_value(&self, key: &str, t: Target) -> FileError {
        let reason = match t {
            Target::Grip => "`forces.grip` exists only with forces.mode = \"balance\"".to_owned(),
            Target::Friction(k) => format!("finger[{}] gives no contact.friction", k + 1),
            Target::PlaceTipAngle(k, _) => format!(
                "finger[{}] has a frame + curvature tip: it is placed with its frame as given and has no tip angle",
                k + 1
            ),
            _ => "this key does not exist in this grasp".to_owned(),
        };
        FileError {
            file: self.origin.clone(),
            line: None,
            column: None,
            key: key.to_owned(),
            reason,
        }
    }

    /// The values of every number matching `key`, in file order. `key` is a key path as
    /// in the file, with 1-based `finger[k]`/`joint[l]`, 0-based array elements and `[*]`
    /// for all: `object.mass`, `gravity[1]`, `finger[*].joint[*].mass`,
    /// `finger[1].base.x`, `finger[1].joint[1].offset.angle`, `finger[1].tip.contact_angle`
    /// (or `_deg`), `finger[2].contact.force[0]`, `finger[1].stiffness[0][1]`, `forces.grip`.
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// assert_eq!(file.get("finger[*].joint[*].mass").unwrap(), vec![0.04; 6]);
    /// assert_eq!(file.get("forces.grip").unwrap(), vec![10.0]);
    /// assert!(file.get("finger[1].joint[1].mas").unwrap_err().reason.contains("did you mean `mass`?"));
    /// ```
    pub fn get(&self, key: &str) -> Result<Vec<f64>, FileError> {
        self.targets(key)?
            .into_iter()
            .map(|t| self.value(t).ok_or_else(|| self.missing_value(key, t)))
            .collect()
    }

    /// Sets every number matching `key` (see [`GraspFile::get`]) to `value` and returns how
    /// many were set. In balance mode the contact forces are solved again (setting
    /// `contact.force` is then an error); the object pose stays where it is, even when it
    /// was defaulted. The grasp is validated again; on any error nothing is changed and the
    /// error names `key` (its reason says which check failed, e.g. the balance).
    /// `finger[k].stiffness[i][j]` sets the entry and its mirror (the matrix stays
    /// symmetric); `finger[k].joint[l].stiffness` sets the diagonal entry.
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml");
    /// let mut file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// assert_eq!(file.set("object.mass", 1.0).unwrap(), 1);
    /// assert!((file.grasp.fingers[0].contact.force.y - 4.9).abs() < 1e-12); // re-balanced
    /// assert_eq!(file.set("finger[*].joint[*].mass", 0.0).unwrap(), 6);
    /// assert!(file.set("object.mass", -1.0).is_err());
    /// ```
    pub fn set(&mut self, key: &str, value: f64) -> Result<usize, FileError> {
        self.set_many(&[(key, value)])
    }

    /// Sets several keys together, in order, then solves the forces and validates once:
    /// all or nothing. Use it when the keys only make a valid grasp together (a sweep
    /// over two joint positions, say), where setting them one by one could pass through
    /// an invalid grasp. Returns how many numbers were set; an error names the key that
    /// was set and is to blame: when the final check fails, the set key it failed on, else
    /// a set key of the same finger, else the last one.
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml");
    /// let mut file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// let n = file.set_many(&[("object.mass", 0.2), ("forces.grip", 5.0)]).unwrap();
    /// assert_eq!(n, 2);
    /// assert!((file.grasp.fingers[0].contact.force.x + 5.0).abs() < 1e-12);
    /// // One bad value: nothing changes.
    /// assert!(file.set_many(&[("object.mass", 0.3), ("forces.grip", f64::NAN)]).is_err());
    /// assert_eq!(file.get("object.mass").unwrap(), vec![0.2]);
    /// ```
    pub fn set_many(&mut self, pairs: &[(&str, f64)]) -> Result<usize, FileError> {
        // Only the grasp, the forces and the placements change; keep them to undo a
        // failed set.
        let before = (
            self.grasp.clone(),
            self.forces,
            self.places.clone(),
            self.records.clone(),
            self.snap_records.clone(),
        );
        let restore = |file: &mut GraspFile, before: Saved| {
            (
                file.grasp,
                file.forces,
                file.places,
                file.records,
                file.snap_records,
            ) = before;
        };
        let mut count = 0;
        for &(key, value) in pairs {
            match self.write_key(key, value, true) {
                Ok(n) => count += n,
                Err(err) => {
                    restore(self, before);
                    return Err(err);
                }
            }
        }
        if pairs.is_empty() {
            return Ok(0);
        }
        if let Some(err) = self.curvature_set_on_outline(&before.0, pairs) {
            restore(self, before);
            return Err(err);
        }
        if let Err(mut err) = self.solve_and_validate(&mut false) {
            restore(self, before);
            // The error is about the new values, not the file's text: it names the key
            // that was set and is to blame (the one the check failed on, else one of the
            // same finger, else the last), and lists what was set.
            err.line = None;
            err.column = None;
            let blamed = blamed_key(pairs, &err.key);
            let set: Vec<String> = pairs
                .iter()
                .map(|(k, v)| format!("{k} = {}", Shown(*v)))
                .collect();
            let set = set.join(", ");
            err.reason = if err.key.is_empty() || err.key == blamed {
                format!("after setting {set}: {}", err.reason)
            } else {
                format!("after setting {set}: {}: {}", err.key, err.reason)
            };
            err.key = blamed.to_owned();
            return Err(err);
        }
        Ok(count)
    }

    /// Writes `value` to every number matching `key`, without solving or validating; with
    /// `ranged`, refuses a value outside the key's own range as the reader does
    /// ([`ranges::check`]).
    fn write_key(&mut self, key: &str, value: f64, ranged: bool) -> Result<usize, FileError> {
        let targets = self.targets(key)?;
        let refuse = |reason: String| FileError {
            file: self.origin.clone(),
            line: None,
            column: None,
            key: key.to_owned(),
            reason,
        };
        if matches!(self.forces, ForcesMode::Balance { .. })
            && targets.iter().any(|t| matches!(t, Target::Force(..)))
        {
            return Err(refuse("contact forces are solved with forces.mode = \"balance\"; change `forces.grip` or the grasp instead".into()));
        }
        if let Some(reason) = targets.iter().find_map(|&t| self.placement_output(t)) {
            return Err(refuse(reason));
        }
        if !value.is_finite() {
            return Err(refuse(format!(
                "the value is not a finite number ({value})"
            )));
        }
        if let Some(reason) = targets.iter().find_map(|&t| {
            range_of(t)
                .filter(|_| ranged)
                .and_then(|what| ranges::check(what, value).err())
        }) {
            return Err(refuse(reason));
        }
        for &t in &targets {
            if self.write(t, value).is_none() {
                return Err(self.missing_value(key, t));
            }
        }
        Ok(targets.len())
    }

    /// Why `t` cannot be set: it is a result of a finger's placement (the joint positions
    /// and θ_k of a placed finger).
    fn placement_output(&self, t: Target) -> Option<String> {
        let (k, what) = match t {
            Target::Position(k, _) | Target::PositionDeg(k, _) => (k, "its joint positions are"),
            Target::ContactAngle(k, _) => (k, "its tip angle θ_k is"),
            _ => return None,
        };
        if !self.is_placed(k) {
            return None;
        }
        let f = format!("finger[{}]", k + 1);
        Some(format!(
            "{f} is placed on the object's outline (`[finger.place]`): {what} results of the placement, not inputs; vary `{f}.place.at.angle` (or `.angle_deg`, `.s`), `{f}.place.tip_angle` or `object.pose.*` instead"
        ))
    }

    /// Whether `key` can be given to [`GraspFile::set`]: how many numbers it addresses,
    /// or the error `set` gives for the key itself, whatever the value (an unknown key,
    /// the joint position of a placed finger, a contact force in balance mode...).
    /// Whether a given value makes a valid grasp is not checked. Front ends call it
    /// before a sweep or a boundary search.
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1-stadium.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// assert_eq!(file.settable("finger[1].place.at.angle_deg").unwrap(), 1);
    /// let e = file.settable("finger[1].joint[2].position").unwrap_err();
    /// assert!(e.reason.contains("vary `finger[1].place.at.angle`"), "{}", e.reason);
    /// ```
    pub fn settable(&self, key: &str) -> Result<usize, FileError> {
        let mut probe = self.clone();
        probe.write_key(key, 0.0, false)
    }

    /// Every concrete numeric key of this grasp, in file order (for listing parameters).
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// assert!(file.keys().contains(&"finger[2].joint[3].position".to_owned()));
    /// ```
    pub fn keys(&self) -> Vec<String> {
        let mut out = vec![
            "gravity[0]".into(),
            "gravity[1]".into(),
            "object.mass".into(),
        ];
        out.extend(["object.com[0]", "object.com[1]"].map(String::from));
        out.extend(["x", "y", "angle"].map(|p| format!("object.pose.{p}")));
        if matches!(self.forces, ForcesMode::Balance { .. }) {
            out.push("forces.grip".into());
        }
        for (k, f) in self.grasp.fingers.iter().enumerate() {
            let fk = format!("finger[{}]", k + 1);
            out.extend(["x", "y", "angle"].map(|p| format!("{fk}.base.{p}")));
            let n = f.joints.len();
            for i in 0..n {
                for j in 0..n {
                    out.push(format!("{fk}.stiffness[{i}][{j}]"));
                }
            }
            let placed = self.is_placed(k);
            for l in 0..n {
                let jk = format!("{fk}.joint[{}]", l + 1);
                out.extend(["x", "y", "angle"].map(|p| format!("{jk}.offset.{p}")));
                if !placed {
                    out.push(format!("{jk}.position"));
                }
                out.extend(["stiffness", "mass", "com[0]", "com[1]"].map(|p| format!("{jk}.{p}")));
            }
            match f.tip {
                Fingertip::Round { .. } => {
                    out.extend(["x", "y", "angle"].map(|p| format!("{fk}.tip.offset.{p}")));
                    if !placed {
                        out.push(format!("{fk}.tip.contact_angle"));
                    }
                    out.push(format!("{fk}.tip.radius"));
                }
                Fingertip::Frame { .. } => {
                    out.extend(["x", "y", "angle"].map(|p| format!("{fk}.tip.frame.{p}")));
                    out.push(format!("{fk}.tip.curvature"));
                }
            }
            if let Some(place) = self.places.get(k).copied().flatten() {
                out.push(match place.at {
                    OutlineAt::Angle(_) => format!("{fk}.place.at.angle"),
                    OutlineAt::S(_) => format!("{fk}.place.at.s"),
                });
                if matches!(f.tip, Fingertip::Round { .. }) {
                    out.push(format!("{fk}.place.tip_angle"));
                }
            } else {
                out.push(format!("{fk}.contact.object_curvature"));
            }
            if self.forces == ForcesMode::Explicit {
                out.extend(["force[0]", "force[1]"].map(|p| format!("{fk}.contact.{p}")));
            }
            if f.contact.friction.is_some() {
                out.push(format!("{fk}.contact.friction"));
            }
        }
        out
    }

    /// The key of [`GraspFile::keys`] closest to `key`, however far (for messages of
    /// callers that take keys).
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// assert_eq!(file.suggest_key("object.mas").as_deref(), Some("object.mass"));
    /// ```
    pub fn suggest_key(&self, key: &str) -> Option<String> {
        let keys = self.keys();
        let refs: Vec<&str> = keys.iter().map(String::as_str).collect();
        closest(key, &refs).map(str::to_owned)
    }
}

/// The range of its own that a target's value must be in, as the reader checks it
/// ([`ranges::check`]); `None` for a number with no range of its own.
fn range_of(t: Target) -> Option<Ranged> {
    match t {
        Target::Grip => Some(Ranged::Grip),
        Target::JointStiffness(..) => Some(Ranged::JointStiffness),
        Target::PlaceS(_) => Some(Ranged::PlaceS),
        _ => None,
    }
}

/// What [`GraspFile::set_many`] keeps to undo a failed set.
type Saved = (
    Grasp,
    ForcesMode,
    Vec<Option<FingerPlace>>,
    Vec<Option<PlacementRecord>>,
    Vec<Option<SnapRecord>>,
);

/// The key of `pairs` to blame for a check that failed on `failed`: the same key, else a
/// key addressing the same finger (`finger[2].…` or `finger[*].…`), else the last key set.
fn blamed_key<'a>(pairs: &[(&'a str, f64)], failed: &str) -> &'a str {
    pairs
        .iter()
        .find(|(k, _)| *k == failed)
        .or_else(|| pairs.iter().find(|(k, _)| addresses_finger_of(k, failed)))
        .or(pairs.last())
        .map_or("", |(k, _)| k)
}

/// Whether key `set` addresses the finger that key `failed` is about.
fn addresses_finger_of(set: &str, failed: &str) -> bool {
    let finger = |key| parse_key(key).and_then(|segs| segs.into_iter().next());
    match (finger(set), finger(failed)) {
        (Some(s), Some(f)) => {
            s.name == "finger"
                && f.name == "finger"
                && (s.indices == f.indices || s.indices == [Index::All])
        }
        _ => false,
    }
}

impl GraspFile {
    /// An error if a set changed the κ_o of a finger that takes it from the object's
    /// outline (it would be replaced by the outline's).
    fn curvature_set_on_outline(&self, before: &Grasp, pairs: &[(&str, f64)]) -> Option<FileError> {
        let k = (0..self.grasp.fingers.len()).find(|&k| {
            self.curvature_from_shape(k)
                && self.grasp.fingers[k].contact.object_curvature.to_bits()
                    != before.fingers[k].contact.object_curvature.to_bits()
        })?;
        let key = pairs
            .iter()
            .map(|(key, _)| *key)
            .find(|key| key.contains("object_curvature"))
            .unwrap_or(pairs[pairs.len() - 1].0);
        Some(FileError {
            file: self.origin.clone(),
            line: None,
            column: None,
            key: key.to_owned(),
            reason: format!(
                "finger[{}]'s object curvature comes from the object's shape (the file does not give it); vary the shape or the contact's position instead",
                k + 1
            ),
        })
    }
}

#[cfg(test)]
#[path = "set_roundtrip.rs"]
mod set_roundtrip;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blames_the_failed_key_else_its_finger_else_the_last() {
        let pairs = [
            ("finger[1].contact.object_curvature", -300.0),
            ("finger[2].contact.object_curvature", 100.0),
        ];
        assert_eq!(
            blamed_key(&pairs, "finger[1].contact.object_curvature"),
            pairs[0].0
        );
        assert_eq!(
            blamed_key(&pairs, "finger[2].joint[1].position"),
            pairs[1].0
        );
        assert_eq!(blamed_key(&pairs, "object.mass"), pairs[1].0);
        assert_eq!(blamed_key(&[], "object.mass"), "");
    }

    #[test]
    fn parses_key_paths() {
        let segs = parse_key("finger[*].joint[2].com[0]").unwrap();
        assert_eq!(segs.len(), 3);
        assert_eq!(segs[0].indices, vec![Index::All]);
        assert_eq!(segs[1].indices, vec![Index::One(2)]);
        assert_eq!(segs[2].name, "com");
        assert!(parse_key("finger[x].mass").is_none());
        assert!(parse_key("finger[1.mass").is_none());
        assert!(parse_key("a..b").is_none());
    }
}
