//! Target `structured`: a grasp built through the Rust API from `arbitrary` data (one of
//! the paper's Examples 1-6, then a chain of edits: values scaled or replaced by any f64,
//! fingers and joints removed or added, stiffness matrices resized, a finger placed on an
//! object outline), then everything a planner calls: evaluate (the `Evaluator` equals
//! `analyse`), sensitivities, report, drawing, a batch of one (the same verdict), and a
//! stability boundary on one key of the grasp written to a file and read back (which must
//! give the same grasp).

use arbitrary::Arbitrary;
use graspstab_core::analysis::validate;
use graspstab_core::batch::{evaluate_batch, BatchInputs};
use graspstab_core::boundary::{stability_boundaries, BoundaryOptions};
use graspstab_core::examples::yamada_example;
use graspstab_core::file::{grasp_to_toml, parse_str, ForcesMode};
use graspstab_core::placement::outline::OutlineAt;
use graspstab_core::placement::{PlaceOptions, Placer, TipAngle};
use graspstab_core::shape::Shape;
use graspstab_core::{ContactModel, Grasp, Joint, JointKind, Options, Pose};
use nalgebra::{DMatrix, Vector2};

use crate::oracles::{analyse_both, report_and_draw, same_but_rotations, Finding};

/// A number: mostly a small change of the value already there (so analyses succeed and
/// reach deep code), sometimes any f64 at all (NaN, infinities, subnormals, 1e300).
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Number {
    /// The old value times 1 + k/64.
    Scale(i8),
    /// This value.
    Raw(f64),
}

impl Number {
    fn apply(self, old: f64) -> f64 {
        match self {
            Number::Scale(k) => old * (1.0 + f64::from(k) / 64.0),
            Number::Raw(x) => x,
        }
    }
}

/// The field a [`Edit::Set`] changes.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Field {
    ObjectMass,
    ObjectComX,
    PoseX,
    PoseY,
    PoseAngle,
    GravityX,
    GravityY,
    Length,
    JointPosition(u8),
    JointMass(u8),
    JointComX(u8),
    JointOffsetX(u8),
    StiffnessEntry(u8),
    ForceX,
    ForceY,
    ObjectCurvature,
    Friction,
    BaseX,
    BaseAngle,
    TipRadius,
    TipAngle,
}

/// One change of the grasp, on finger `finger % n`.
#[derive(Arbitrary, Debug, Clone)]
pub enum Edit {
    Set {
        finger: u8,
        field: Field,
        value: Number,
    },
    RemoveFinger(u8),
    DuplicateFinger(u8),
    RemoveJoint {
        finger: u8,
        joint: u8,
    },
    AddJoint {
        finger: u8,
        prismatic: bool,
        position: Number,
    },
    /// The stiffness matrix becomes `rows × cols` of `value` on the diagonal.
    Stiffness {
        finger: u8,
        rows: u8,
        cols: u8,
        value: Number,
    },
    /// An n × n identity for n joints.
    ResizeStiffness(u8),
    SwitchContact(u8),
    FrameTip {
        finger: u8,
        curvature: Number,
    },
    Place(Placement),
}

/// An object outline.
#[derive(Arbitrary, Debug, Clone)]
pub enum ShapeSpec {
    Circle(f64),
    Ellipse(f64, f64),
    Stadium(f64, f64),
    Rectangle(f64, f64, f64),
    Polygon(Vec<[f64; 2]>, f64),
    Spline(Vec<[f64; 2]>),
}

impl ShapeSpec {
    fn build(&self) -> Option<Shape> {
        let capped = |p: &[[f64; 2]]| p.iter().take(12).copied().collect::<Vec<_>>();
        match self {
            ShapeSpec::Circle(r) => Shape::circle(*r),
            ShapeSpec::Ellipse(a, b) => Shape::ellipse(*a, *b),
            ShapeSpec::Stadium(l, r) => Shape::stadium(*l, *r),
            ShapeSpec::Rectangle(w, h, c) => Shape::rectangle(*w, *h, *c),
            ShapeSpec::Polygon(p, c) => Shape::polygon(&capped(p), *c),
            ShapeSpec::Spline(p) => Shape::spline(&capped(p)),
        }
        .ok()
    }
}

/// A finger placed on an outline (the placement moves its joints and sets κ_o).
#[derive(Arbitrary, Debug, Clone)]
pub struct Placement {
    finger: u8,
    shape: ShapeSpec,
    by_angle: bool,
    at: f64,
    solve_tip: bool,
    starts: u8,
}

/// The key a boundary is searched along, and its interval.
#[derive(Arbitrary, Debug, Clone)]
pub struct BoundarySpec {
    key: u8,
    from: Number,
    to: Number,
    samples: u8,
}

/// Boundary keys: any file's, and finger 0's.
const KEYS: [&str; 8] = [
    "object.mass",
    "gravity[1]",
    "object.pose.y",
    "finger[0].joint[0].position",
    "finger[*].joint[*].mass",
    "finger[0].stiffness[0][0]",
    "finger[0].contact.object_curvature",
    "forces.grip",
];

/// The whole structured input.
#[derive(Arbitrary, Debug, Clone)]
pub struct Input {
    example: u8,
    mass: Number,
    edits: Vec<Edit>,
    boundary: Option<BoundarySpec>,
}

fn pick(n: usize, i: u8) -> Option<usize> {
    (n > 0).then(|| usize::from(i) % n)
}

fn set(g: &mut Grasp, finger: u8, field: Field, value: Number) {
    let f = |x: &mut f64| *x = value.apply(*x);
    match field {
        Field::ObjectMass => f(&mut g.object.mass),
        Field::ObjectComX => f(&mut g.object.com.x),
        Field::PoseX => g.object.pose = with_xya(&g.object.pose, 0, value),
        Field::PoseY => g.object.pose = with_xya(&g.object.pose, 1, value),
        Field::PoseAngle => g.object.pose = with_xya(&g.object.pose, 2, value),
        Field::GravityX => f(&mut g.gravity.x),
        Field::GravityY => f(&mut g.gravity.y),
        Field::Length => g.length = Some(value.apply(g.length.unwrap_or(0.05))),
        _ => {
            let Some(k) = pick(g.fingers.len(), finger) else {
                return;
            };
            let fi = &mut g.fingers[k];
            let joint = |j: u8| pick(fi.joints.len(), j);
            match field {
                Field::JointPosition(j) => {
                    if let Some(j) = joint(j) {
                        f(&mut fi.joints[j].position)
                    }
                }
                Field::JointMass(j) => {
                    if let Some(j) = joint(j) {
                        f(&mut fi.joints[j].mass)
                    }
                }
                Field::JointComX(j) => {
                    if let Some(j) = joint(j) {
                        f(&mut fi.joints[j].com.x)
                    }
                }
                Field::JointOffsetX(j) => {
                    if let Some(j) = joint(j) {
                        let o = fi.joints[j].offset;
                        fi.joints[j].offset = with_xya(&o, 0, value);
                    }
                }
                Field::StiffnessEntry(i) => {
                    if let Some(i) = pick(fi.stiffness.len(), i) {
                        f(&mut fi.stiffness[i]);
                    }
                }
                Field::ForceX => f(&mut fi.contact.force.x),
                Field::ForceY => f(&mut fi.contact.force.y),
                Field::ObjectCurvature => f(&mut fi.contact.object_curvature),
                Field::Friction => fi.contact.friction = Some(value.apply(0.5)),
                Field::BaseX => fi.base = with_xya(&fi.base, 0, value),
                Field::BaseAngle => fi.base = with_xya(&fi.base, 2, value),
                Field::TipRadius | Field::TipAngle => {
                    if let graspstab_core::Fingertip::Round {
                        contact_angle,
                        radius,
                        ..
                    } = &mut fi.tip
                    {
                        if matches!(field, Field::TipRadius) {
                            f(radius)
                        } else {
                            f(contact_angle)
                        }
                    }
                }
                _ => {}
            }
        }
    }
}

/// `pose` with its x (0), y (1) or angle (2) changed.
fn with_xya(pose: &Pose, which: usize, value: Number) -> Pose {
    let t = pose.translation();
    let mut xya = [t.x, t.y, pose.angle()];
    xya[which] = value.apply(xya[which]);
    Pose::new(xya[0], xya[1], xya[2])
}

fn edit(g: &mut Grasp, e: &Edit) {
    let nf = g.fingers.len();
    match e {
        Edit::Set {
            finger,
            field,
            value,
        } => set(g, *finger, *field, *value),
        Edit::RemoveFinger(k) => {
            if let Some(k) = pick(nf, *k) {
                g.fingers.remove(k);
            }
        }
        Edit::DuplicateFinger(k) => {
            if let Some(k) = pick(nf, *k).filter(|_| nf < 6) {
                let copy = g.fingers[k].clone();
                g.fingers.push(copy);
            }
        }
        Edit::RemoveJoint { finger, joint } => {
            if let Some(k) = pick(nf, *finger) {
                if let Some(l) = pick(g.fingers[k].joints.len(), *joint) {
                    g.fingers[k].joints.remove(l);
                }
            }
        }
        Edit::AddJoint {
            finger,
            prismatic,
            position,
        } => {
            if let Some(k) = pick(nf, *finger).filter(|&k| g.fingers[k].joints.len() < 7) {
                let kind = if *prismatic {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                };
                g.fingers[k].joints.push(Joint {
                    kind,
                    offset: Pose::new(0.01, 0.0, 0.0),
                    position: position.apply(0.1),
                    mass: 0.01,
                    com: Vector2::new(0.005, 0.0),
                    inertia: None,
                    torque_limit: None,
                    limits: None,
                });
            }
        }
        Edit::Stiffness {
            finger,
            rows,
            cols,
            value,
        } => {
            if let Some(k) = pick(nf, *finger) {
                let (r, c) = (usize::from(rows % 9), usize::from(cols % 9));
                let v = value.apply(1.0);
                g.fingers[k].stiffness =
                    DMatrix::from_fn(r, c, |i, j| if i == j { v } else { 0.0 });
            }
        }
        Edit::ResizeStiffness(k) => {
            if let Some(k) = pick(nf, *k) {
                let n = g.fingers[k].joints.len();
                g.fingers[k].stiffness = DMatrix::identity(n, n);
            }
        }
        Edit::SwitchContact(k) => {
            if let Some(k) = pick(nf, *k) {
                let c = &mut g.fingers[k].contact.model;
                *c = match c {
                    ContactModel::Rolling => ContactModel::Sliding,
                    ContactModel::Sliding => ContactModel::Rolling,
                };
            }
        }
        Edit::FrameTip { finger, curvature } => {
            if let Some(k) = pick(nf, *finger) {
                let fi = &mut g.fingers[k];
                fi.tip = graspstab_core::Fingertip::Frame {
                    frame: fi.tip.contact_frame(),
                    curvature: curvature.apply(fi.tip.curvature()),
                };
            }
        }
        Edit::Place(p) => place(g, p),
    }
}

fn place(g: &mut Grasp, p: &Placement) {
    let (Some(k), Some(shape)) = (pick(g.fingers.len(), p.finger), p.shape.build()) else {
        return;
    };
    let at = if p.by_angle {
        OutlineAt::Angle(p.at)
    } else {
        OutlineAt::S(p.at)
    };
    let tip = if p.solve_tip {
        TipAngle::Solve
    } else {
        TipAngle::Keep
    };
    let options = PlaceOptions {
        starts: 1 + usize::from(p.starts % 4),
        ..PlaceOptions::default()
    };
    let mut placer = Placer::new(options);
    let finger = g.fingers[k].clone();
    if let Ok(placed) = placer.place_on_outline(&finger, &shape, &g.object.pose, at, tip) {
        placed.apply_to(&mut g.fingers[k]);
    }
}

/// The grasp of `input`, or `None` when its example does not exist.
pub fn build(input: &Input) -> Option<Grasp> {
    let example = 1 + input.example % 6;
    let mass = input.mass.apply(0.1);
    let mut g = yamada_example(example, if mass.is_finite() { mass.abs() } else { 0.1 }).ok()?;
    for e in input.edits.iter().take(12) {
        edit(&mut g, e);
    }
    Some(g)
}

/// Runs every oracle on the grasp of `input`.
pub fn run(input: &Input) -> Finding {
    let Some(g) = build(input) else {
        return Ok(());
    };
    let analysis = analyse_both(&g)?;
    if let Some(a) = &analysis {
        report_and_draw(&g, a)?;
    }
    // A batch of one sample (the grasp's own mass): the verdict of the evaluation.
    let mass = [g.object.mass];
    let inputs = BatchInputs {
        object_mass: Some(&mass),
        ..BatchInputs::default()
    };
    match (evaluate_batch(&g, &inputs, &Options::default()), &analysis) {
        (Ok(b), Some(a)) if b.len != 1 || b.stable[0] != a.stable() || b.errors[0].is_some() => {
            return Err(format!(
                "batch of one: stable {:?}, error {:?}; evaluate: stable {}",
                b.stable,
                b.errors,
                a.stable()
            ));
        }
        (Ok(b), None) if b.len == 1 && b.errors[0].is_none() => {
            return Err("batch of one is Ok where evaluate fails".into());
        }
        (Err(e), Some(_)) => return Err(format!("batch of a valid grasp fails: {e}")),
        _ => {}
    }
    // The writer's promise (read back bit for bit) is for valid grasps; an invalid one (a
    // stiffness matrix of the wrong shape, say) has no file form and may come back changed.
    if validate(&g, None).is_err() {
        return Ok(());
    }
    let text = grasp_to_toml(&g, ForcesMode::Explicit);
    let Ok(file) = parse_str(&text, "structured.toml") else {
        return Ok(());
    };
    if file.grasp != g && !same_but_rotations(&g, &file.grasp) {
        return Err(format!(
            "written and read back, another grasp:\n{g:?}\n{:?}\n{text}",
            file.grasp
        ));
    }
    if let Some(b) = &input.boundary {
        let key = KEYS[usize::from(b.key) % KEYS.len()];
        let Ok(start) = file.get(key) else {
            return Ok(());
        };
        let start = start.first().copied().unwrap_or(1.0);
        let (from, to) = (b.from.apply(start), b.to.apply(start));
        let options = BoundaryOptions {
            samples: 2 + usize::from(b.samples % 7),
            tolerance: 1e-3,
            ..BoundaryOptions::default()
        };
        if let Ok(found) = stability_boundaries(&file, key, from, to, &options) {
            for edge in &found.boundaries {
                let inside = found.lower <= edge.value && edge.value <= found.upper;
                if !inside || edge.below.state == edge.above.state {
                    return Err(format!("boundary {edge:?} of {key} in [{from}, {to}]"));
                }
                finite(&edge.below.eigenvalues)?;
                finite(&edge.above.eigenvalues)?;
            }
        }
    }
    Ok(())
}

fn finite(e: &Option<[f64; 3]>) -> Finding {
    match e {
        Some(v) if !v.iter().all(|x| x.is_finite()) => Err(format!("boundary eigenvalues {v:?}")),
        _ => Ok(()),
    }
}
