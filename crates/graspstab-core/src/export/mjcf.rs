//! The MJCF writer: bodies, joints, springs, inertias, geoms and contact pairs of the
//! exported model (the conventions are in the module documentation of [`crate::export`]).

use std::fmt::Write;

use nalgebra::{SymmetricEigen, Vector2};

use super::inertia::{
    link_inertia, link_inverse_weight, object_inertia, object_inverse_weight, object_size,
    placeholder_mass, tip_reference_point,
};
use super::outline::{outline_solids, Solid};
use super::patch::{surface_patch, Patch};
use super::MjcfOptions;
use crate::analysis::advice::required_friction;
use crate::analysis::{analyse, GraspAnalysis, Options};
use crate::error::GraspError;
use crate::model::{ContactModel, Finger, Grasp, JointKind};
use crate::se2::Pose;

/// Iterations of MuJoCo's noslip post-processing (the friction of rolling contacts made
/// hard) and the solver tolerances written into `<option>`.
const NOSLIP_ITERATIONS: u32 = 100;
const SOLVER_ITERATIONS: u32 = 200;
const SOLVER_TOLERANCE: f64 = 1e-12;
/// The outline's half-thickness along MuJoCo's y, relative to the shape's size R.
const HALF_THICKNESS: f64 = 0.5;
/// The rotation taking a MuJoCo cylinder's axis (its z) to MuJoCo's y: −90° about x.
const CYLINDER_ALONG_Y: &str = "0.7071067811865476 -0.7071067811865476 0 0";

/// The MuJoCo model of `grasp` as MJCF text (see [`crate::export`]).
///
/// Errors: the grasp's own analysis errors, a grasp out of equilibrium (the model would
/// not start at rest), a concave fingertip, a concave object patch of an object without
/// an outline, and options that are not finite and positive
/// ([`GraspError::NotExportable`] names which).
///
/// ```
/// use graspstab_core::export::{to_mjcf, MjcfOptions};
/// let grasp = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// let xml = to_mjcf(&grasp, &MjcfOptions::default()).unwrap();
/// // the springs hold the analysis's joint torques at qpos = 0
/// assert!(xml.contains(r#"<joint name="finger-1/joint1" type="hinge""#));
/// assert!(xml.contains(r#"<pair name="finger-1/contact""#));
/// ```
pub fn to_mjcf(grasp: &Grasp, options: &MjcfOptions) -> Result<String, GraspError> {
    check_options(options)?;
    let analysis = analyse(grasp, &Options::default())?;
    if !analysis.equilibrium {
        return Err(GraspError::NotExportable {
            what: "the grasp".into(),
            reason: format!(
                "it is not in equilibrium (wrench G = [{:e}, {:e}, {:e}]), so the model would \
                 not start at rest; balance the contact forces (forces.mode = \"balance\")",
                analysis.wrench.x, analysis.wrench.y, analysis.wrench.z
            ),
        });
    }
    for (f, a) in grasp.fingers.iter().zip(&analysis.fingers) {
        let Some(mu) = f.contact.friction_or(options.friction) else {
            continue;
        };
        let needed = required_friction([a.force.x, a.force.y]).unwrap_or(f64::INFINITY);
        // Round-off of a force put on the cone's edge (the optimiser's) is not a slip.
        if needed > mu * (1.0 + 1e-9) {
            let source = match f.contact.friction {
                Some(_) => "its `friction`",
                None => "the export's mu (the file gives no `friction`)",
            };
            return Err(GraspError::NotExportable {
                what: format!("finger '{}'", f.name),
                reason: format!(
                    "its contact force needs mu >= {needed:.6} to roll without slipping, above \
                     {source} = {mu}: the model would slip at once; give `friction` or a \
                     larger mu"
                ),
            });
        }
    }
    Writer::new(grasp, &analysis, options)?.write()
}

fn check_options(o: &MjcfOptions) -> Result<(), GraspError> {
    let checks = [
        ("damping ratio", o.damping_ratio, true),
        ("contact stiffness", o.contact_stiffness, false),
        ("contact damping ratio", o.contact_damping_ratio, true),
        ("timestep", o.timestep.unwrap_or(1.0), false),
        ("friction coefficient", o.friction, true),
    ];
    for (name, v, zero_ok) in checks {
        if !v.is_finite() || v < 0.0 || (!zero_ok && v == 0.0) {
            return Err(GraspError::NotExportable {
                what: format!("the {name}"),
                reason: format!(
                    "{v} must be a finite number {}",
                    if zero_ok { ">= 0" } else { "> 0" }
                ),
            });
        }
    }
    let d = o.contact_impedance;
    if !(d > 0.0 && d < 1.0) {
        return Err(GraspError::NotExportable {
            what: "the contact impedance".into(),
            reason: format!("{d} must be in (0, 1)"),
        });
    }
    Ok(())
}

/// A number as MJCF reads it back to the same f64 (Rust's shortest round-trip form).
fn num(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x:?}")
}

/// A planar point (x, y) as MuJoCo's (x, 0, y).
fn pos3(p: &Vector2<f64>) -> String {
    format!("{} 0 {}", num(p.x), num(p.y))
}

/// The rotation by `angle` about (0, −1, 0) as a MuJoCo quaternion (w, x, y, z).
fn quat(angle: f64) -> String {
    let (s, c) = (0.5 * angle).sin_cos();
    format!("{} 0 {} 0", num(c), num(-s))
}

/// `pos` and `quat` attributes of a planar pose.
fn placement(p: &Pose) -> String {
    format!(
        r#"pos="{}" quat="{}""#,
        pos3(&p.translation()),
        quat(p.angle())
    )
}

/// XML attribute text with `&`, `<`, `>`, `"` and `'` escaped.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

struct Writer<'a> {
    grasp: &'a Grasp,
    analysis: &'a GraspAnalysis,
    options: &'a MjcfOptions,
    size: f64,
    placeholder: f64,
    /// Per finger: the fingertip patch (last link frame) and the object patch (object frame).
    patches: Vec<(Patch, Patch)>,
    /// Per finger: the object patch is concave and exported as its tangent plane.
    tangent_plane: Vec<bool>,
    /// Per finger: the contact's equilibrium depth, its pair's `margin` (m).
    depths: Vec<f64>,
    /// The object's outline (empty without a shape) and its half-thickness along y.
    outline: Vec<Solid>,
    half_thickness: f64,
    out: String,
}

impl<'a> Writer<'a> {
    fn new(
        grasp: &'a Grasp,
        analysis: &'a GraspAnalysis,
        options: &'a MjcfOptions,
    ) -> Result<Self, GraspError> {
        let size = object_size(grasp);
        let shape = grasp.object.shape.as_ref();
        let mut patches = Vec::with_capacity(grasp.fingers.len());
        let mut tangent_plane = Vec::with_capacity(grasp.fingers.len());
        for (f, a) in grasp.fingers.iter().zip(&analysis.fingers) {
            let what = format!("finger '{}'", f.name);
            let tip = surface_patch(
                &f.tip.contact_frame(),
                f.tip_curvature(),
                size,
                &what,
                "fingertip",
            )?;
            // A concave object patch has no primitive; with the outline it is its tangent
            // plane (the outline is the object's body, the plane only meets the fingertip).
            let concave = a.object_curvature < 0.0 && shape.is_some();
            let object = surface_patch(
                &a.object_contact_frame,
                if concave { 0.0 } else { a.object_curvature },
                size,
                &what,
                "object patch",
            )?;
            patches.push((tip, object));
            tangent_plane.push(concave);
        }
        let mut writer = Writer {
            grasp,
            analysis,
            options,
            size,
            placeholder: placeholder_mass(grasp),
            patches,
            tangent_plane,
            depths: Vec::new(),
            outline: shape.map(outline_solids).unwrap_or_default(),
            half_thickness: shape.map_or(0.0, |s| HALF_THICKNESS * s.size()),
            out: String::new(),
        };
        writer.depths = (0..grasp.fingers.len())
            .map(|k| writer.equilibrium_depth(k))
            .collect();
        Ok(writer)
    }

    /// The penetration at which MuJoCo's soft contact k carries the analysis's normal
    /// force −f_x at rest: its force is K r / ((1 − d) Â) (the steady state of the
    /// reference acceleration −k d r of `solref` (−K, −B), k = K/d², against the
    /// regularisation R = (1 − d)/d Â), Â = the two bodies' `body_invweight0`, so
    /// r = −f_x (1 − d) Â / K. 0 for a contact that does not press.
    fn equilibrium_depth(&self, k: usize) -> f64 {
        let f = &self.grasp.fingers[k];
        let load = -self.analysis.fingers[k].force.x;
        if !(load > 0.0) {
            return 0.0;
        }
        let (object_mass, _) = self.body_mass(self.grasp.object.mass);
        let masses: Vec<f64> = f.joints.iter().map(|j| self.body_mass(j.mass).0).collect();
        let inertias: Vec<f64> = (0..f.joints.len())
            .map(|l| link_inertia(f, l, masses[l], self.size))
            .collect();
        let Some(tip) = link_inverse_weight(f, &masses, &inertias) else {
            return 0.0;
        };
        let d = self.options.contact_impedance;
        load * (1.0 - d) * (object_inverse_weight(object_mass) + tip)
            / self.options.contact_stiffness
    }

    /// The body mass of a file mass and whether the body must be made weightless.
    fn body_mass(&self, mass: f64) -> (f64, bool) {
        if mass > 0.0 {
            (mass, false)
        } else {
            (self.placeholder, true)
        }
    }

    fn timestep(&self) -> f64 {
        self.options
            .timestep
            .unwrap_or(0.2 / self.options.contact_stiffness.sqrt())
    }

    fn write(mut self) -> Result<String, GraspError> {
        let g = self.grasp;
        let name = if g.name.is_empty() { "grasp" } else { &g.name };
        let timestep = self.timestep();
        let extent = 4.0 * self.size.max(self.grasp_extent());
        let o = &mut self.out;
        let _ = writeln!(o, r#"<mujoco model="{}">"#, esc(name));
        let _ = writeln!(
            o,
            "  <!-- Written by graspstab: the grasp in MuJoCo's x-z plane (grasp y = MuJoCo z), \
             hinges about (0, -1, 0), qpos = 0 at the file's equilibrium. -->"
        );
        let _ = writeln!(o, r#"  <compiler angle="radian" autolimits="true"/>"#);
        let _ = writeln!(
            o,
            r#"  <option timestep="{}" gravity="{}" integrator="Euler" cone="elliptic" solver="Newton" iterations="{SOLVER_ITERATIONS}" tolerance="{}" noslip_iterations="{NOSLIP_ITERATIONS}" noslip_tolerance="{}"/>"#,
            num(timestep),
            pos3(&g.gravity),
            num(SOLVER_TOLERANCE),
            num(SOLVER_TOLERANCE),
        );
        let _ = writeln!(
            o,
            r#"  <statistic center="{}" extent="{}"/>"#,
            pos3(&g.object.pose.translation()),
            num(extent)
        );
        self.write_meshes();
        let o = &mut self.out;
        let _ = writeln!(o, "  <worldbody>");
        let _ = writeln!(
            o,
            r#"    <light name="light" pos="{}" dir="0 1 0" directional="true"/>"#,
            format_args!(
                "{} {} {}",
                num(g.object.pose.translation().x),
                num(-extent),
                num(g.object.pose.translation().y)
            )
        );
        self.write_object();
        for k in 0..g.fingers.len() {
            self.write_finger(k);
        }
        self.out.push_str("  </worldbody>\n");
        self.write_pairs();
        self.write_tendons();
        self.out.push_str("</mujoco>\n");
        Ok(self.out)
    }

    /// The largest distance of a finger base from the object frame origin (for the view).
    fn grasp_extent(&self) -> f64 {
        let c = self.grasp.object.pose.translation();
        self.grasp
            .fingers
            .iter()
            .map(|f| (f.base.translation() - c).norm())
            .fold(0.0, f64::max)
    }

    fn write_object(&mut self) {
        let g = self.grasp;
        let (mass, weightless) = self.body_mass(g.object.mass);
        let inertia = object_inertia(g, mass, self.size);
        let o = &mut self.out;
        let _ = writeln!(
            o,
            r#"    <body name="object" {}{}>"#,
            placement(&g.object.pose),
            if weightless { r#" gravcomp="1""# } else { "" }
        );
        let _ = writeln!(
            o,
            r#"      <inertial pos="{}" mass="{}" diaginertia="{i} {i} {i}"/>"#,
            pos3(&g.object.com),
            num(mass),
            i = num(inertia)
        );
        // ζ times the critical damping of the analysis's |H_ii| with the object's own mass
        // (its inertia about the object origin for the rotation)
        let h = &self.analysis.stiffness;
        let com = g.object.com.norm_squared();
        let masses = [mass, mass, inertia + mass * com];
        let damping: Vec<String> = (0..3)
            .map(|i| num(self.options.damping_ratio * 2.0 * (h[(i, i)].abs() * masses[i]).sqrt()))
            .collect();
        for (i, (name, kind, axis)) in [
            ("object_x", "slide", "1 0 0"),
            ("object_y", "slide", "0 0 1"),
            ("object_zeta", "hinge", "0 -1 0"),
        ]
        .into_iter()
        .enumerate()
        {
            let _ = writeln!(
                o,
                r#"      <joint name="{name}" type="{kind}" pos="0 0 0" axis="{axis}" damping="{}"/>"#,
                damping[i]
            );
        }
        let _ = writeln!(
            o,
            r#"      <site name="object/origin" pos="0 0 0" size="{}"/>"#,
            num(0.05 * self.size)
        );
        let _ = writeln!(
            o,
            r#"      <site name="object/com" pos="{}" size="{}" rgba="0.9 0.2 0.2 1"/>"#,
            pos3(&g.object.com),
            num(0.05 * self.size)
        );
        self.write_outline();
        for (k, f) in g.fingers.iter().enumerate() {
            let patch = self.patches[k].1;
            let name = format!("object/patch-{}", esc(&f.name));
            if self.tangent_plane[k] {
                let _ = writeln!(
                    self.out,
                    "      <!-- finger '{}': the outline is concave at the contact (kappa_o = {} 1/m); \
                     no MuJoCo primitive is concave, so its patch is the tangent plane: MuJoCo sees \
                     kappa_o = 0 there -->",
                    esc(&f.name),
                    num(self.analysis.fingers[k].object_curvature)
                );
            }
            self.write_patch(&name, &patch, "0.3 0.5 0.8 0.6", "      ");
            let contact = self.analysis.fingers[k].object_contact_frame.translation();
            let _ = writeln!(
                self.out,
                r#"      <site name="object/contact-{}" pos="{}" size="{}"/>"#,
                esc(&f.name),
                pos3(&contact),
                num(0.03 * self.size)
            );
        }
        self.out.push_str("    </body>\n");
    }

    /// The outline's meshes (its convex prisms), in `<asset>`: each section at y = ±h.
    fn write_meshes(&mut self) {
        let h = self.half_thickness;
        let mut meshes = String::new();
        for (i, solid) in self.outline.iter().enumerate() {
            if let Solid::Prism { vertices } = solid {
                let vertex: Vec<String> = vertices
                    .iter()
                    .flat_map(|v| [-h, h].map(|y| format!("{} {} {}", num(v.x), num(y), num(v.y))))
                    .collect();
                let _ = writeln!(
                    meshes,
                    r#"    <mesh name="object/outline-{}" vertex="{}"/>"#,
                    i + 1,
                    vertex.join("  ")
                );
            }
        }
        if !meshes.is_empty() {
            self.out.push_str("  <asset>\n");
            self.out.push_str(&meshes);
            self.out.push_str("  </asset>\n");
        }
    }

    /// The object's outline: `object/outline-1` ... (what collides with the fingertips are
    /// the patches, through the pairs; the outline collides with what a user adds, since
    /// every geom of the model has contype = conaffinity = 0 but these).
    fn write_outline(&mut self) {
        let h = num(self.half_thickness);
        let o = &mut self.out;
        let common = r#"contype="1" conaffinity="1" rgba="0.3 0.5 0.8 1""#;
        for (i, solid) in self.outline.iter().enumerate() {
            let name = format!("object/outline-{}", i + 1);
            let _ = match solid {
                Solid::Cylinder { centre, radius } => writeln!(
                    o,
                    r#"      <geom name="{name}" type="cylinder" pos="{}" quat="{CYLINDER_ALONG_Y}" size="{} {h}" {common}/>"#,
                    pos3(centre),
                    num(*radius)
                ),
                Solid::Ellipsoid { semi_axes: [a, b] } => writeln!(
                    o,
                    r#"      <geom name="{name}" type="ellipsoid" pos="0 0 0" size="{} {h} {}" {common}/>"#,
                    num(*a),
                    num(*b)
                ),
                Solid::Box { centre, half_size } => writeln!(
                    o,
                    r#"      <geom name="{name}" type="box" pos="{}" size="{} {h} {}" {common}/>"#,
                    pos3(centre),
                    num(half_size[0]),
                    num(half_size[1])
                ),
                Solid::Prism { .. } => writeln!(
                    o,
                    r#"      <geom name="{name}" type="mesh" mesh="{name}" {common}/>"#
                ),
            };
        }
    }

    fn write_patch(&mut self, name: &str, patch: &Patch, rgba: &str, indent: &str) {
        // With an outline the patches are hidden by default (geom group 3 of the viewer).
        let group = if self.outline.is_empty() {
            ""
        } else {
            r#" group="3""#
        };
        let o = &mut self.out;
        match *patch {
            Patch::Circle { centre, radius } => {
                let _ = writeln!(
                    o,
                    r#"{indent}<geom name="{name}" type="sphere" pos="{}" size="{}" contype="0" conaffinity="0"{group} rgba="{rgba}"/>"#,
                    pos3(&centre),
                    num(radius)
                );
            }
            Patch::Flat {
                frame,
                half_length,
                half_depth,
            } => {
                let _ = writeln!(
                    o,
                    r#"{indent}<geom name="{name}" type="box" pos="{}" quat="{}" size="{} {} {}" contype="0" conaffinity="0"{group} rgba="{rgba}"/>"#,
                    pos3(&patch.centre()),
                    quat(frame.angle()),
                    num(half_depth),
                    num(half_length),
                    num(half_length)
                );
            }
        }
    }

    /// Joint l's own inertia about its axis with the finger alone (for the damping):
    /// everything beyond the joint, at the file's configuration.
    fn joint_inertia(&self, finger: &Finger, l: usize) -> f64 {
        let mut frames = Vec::with_capacity(finger.joints.len());
        finger.for_each_link_frame(|_, f| frames.push(*f));
        let axis_at = frames[l].translation();
        (l..finger.joints.len())
            .map(|m| {
                let j = &finger.joints[m];
                let (mass, _) = self.body_mass(j.mass);
                match finger.joints[l].kind {
                    JointKind::Prismatic => mass,
                    JointKind::Revolute => {
                        let c = frames[m].transform_point(&j.com);
                        link_inertia(finger, m, mass, self.size)
                            + mass * (c - axis_at).norm_squared()
                    }
                }
            })
            .sum()
    }

    fn write_finger(&mut self, k: usize) {
        let f = &self.grasp.fingers[k];
        let a = &self.analysis.fingers[k];
        let name = esc(&f.name);
        let n = f.joints.len();
        let diagonal = f.has_diagonal_stiffness();
        let mut indent = String::from("    ");
        for (l, j) in f.joints.iter().enumerate() {
            let parent = if l == 0 { f.base } else { Pose::identity() };
            let frame = parent * j.offset * j.kind.motion(j.position);
            let (mass, weightless) = self.body_mass(j.mass);
            let inertia = link_inertia(f, l, mass, self.size);
            let s = f.stiffness[(l, l)];
            let damping = self.options.damping_ratio * 2.0 * (s * self.joint_inertia(f, l)).sqrt();
            let o = &mut self.out;
            let _ = writeln!(
                o,
                r#"{indent}<body name="{name}/link{}" {}{}>"#,
                l + 1,
                placement(&frame),
                if weightless { r#" gravcomp="1""# } else { "" }
            );
            indent.push_str("  ");
            let _ = writeln!(
                o,
                r#"{indent}<inertial pos="{}" mass="{}" diaginertia="{i} {i} {i}"/>"#,
                pos3(&j.com),
                num(mass),
                i = num(inertia)
            );
            let (kind, axis) = match j.kind {
                JointKind::Revolute => ("hinge", "0 -1 0"),
                JointKind::Prismatic => ("slide", "1 0 0"),
            };
            let spring = if diagonal {
                format!(
                    r#" stiffness="{}" springref="{}""#,
                    num(s),
                    num(-a.spring_preload[l])
                )
            } else {
                String::new()
            };
            let _ = writeln!(
                o,
                r#"{indent}<joint name="{name}/joint{}" type="{kind}" pos="0 0 0" axis="{axis}"{spring} damping="{}"/>"#,
                l + 1,
                num(damping)
            );
            // the link drawn from its joint to the next joint (or the fingertip)
            let end = if l + 1 < n {
                f.joints[l + 1].offset.translation()
            } else {
                tip_reference_point(&f.tip)
            };
            if end.norm() > 0.0 {
                let _ = writeln!(
                    o,
                    r#"{indent}<geom name="{name}/link{}" type="capsule" fromto="0 0 0 {}" size="{}" contype="0" conaffinity="0" rgba="0.6 0.6 0.6 1"/>"#,
                    l + 1,
                    pos3(&end),
                    num(0.04 * self.size)
                );
            }
        }
        let tip = self.patches[k].0;
        self.write_patch(
            &format!("{name}/tip"),
            &tip,
            "0.9 0.6 0.3 1",
            &indent.clone(),
        );
        let contact = f.tip.contact_frame().translation();
        let _ = writeln!(
            self.out,
            r#"{indent}<site name="{name}/contact" pos="{}" size="{}"/>"#,
            pos3(&contact),
            num(0.03 * self.size)
        );
        for _ in 0..n {
            indent.truncate(indent.len() - 2);
            let _ = writeln!(self.out, "{indent}</body>");
        }
    }

    fn write_pairs(&mut self) {
        let o = &mut self.out;
        let k = self.options.contact_stiffness;
        let b = 2.0 * self.options.contact_damping_ratio * k.sqrt();
        let d = self.options.contact_impedance;
        let _ = writeln!(o, "  <contact>");
        for (f, depth) in self.grasp.fingers.iter().zip(&self.depths) {
            let name = esc(&f.name);
            // margin: the equilibrium depth, so that the contact carries its force at rest
            let common = format!(
                r#"name="{name}/contact" geom1="{name}/tip" geom2="object/patch-{name}" solref="{} {}" solimp="{d} {d} 0.001 0.5 2" margin="{}" gap="0""#,
                num(-k),
                num(-b),
                num(*depth),
                d = num(d)
            );
            match f.contact.model {
                ContactModel::Rolling => {
                    let mu = f.contact.friction.unwrap_or(self.options.friction);
                    let _ = writeln!(
                        o,
                        r#"    <pair {common} condim="3" friction="{m} {m} 0 0 0"/>"#,
                        m = num(mu)
                    );
                }
                ContactModel::Sliding => {
                    let _ = writeln!(o, r#"    <pair {common} condim="1"/>"#);
                }
            }
        }
        let _ = writeln!(o, "  </contact>");
    }

    /// One fixed tendon spring per eigenvector of each full (non-diagonal) S_k.
    fn write_tendons(&mut self) {
        let mut body = String::new();
        for (f, a) in self.grasp.fingers.iter().zip(&self.analysis.fingers) {
            if f.has_diagonal_stiffness() {
                continue;
            }
            let name = esc(&f.name);
            let eig = SymmetricEigen::new(f.stiffness.clone());
            for (j, lambda) in eig.eigenvalues.iter().enumerate() {
                let v = eig.eigenvectors.column(j);
                let rest = -v.dot(&a.spring_preload);
                let _ = writeln!(
                    body,
                    r#"    <fixed name="{name}/spring{}" stiffness="{}" springlength="{}">"#,
                    j + 1,
                    num(*lambda),
                    num(rest)
                );
                for (l, c) in v.iter().enumerate() {
                    let _ = writeln!(
                        body,
                        r#"      <joint joint="{name}/joint{}" coef="{}"/>"#,
                        l + 1,
                        num(*c)
                    );
                }
                body.push_str("    </fixed>\n");
            }
        }
        if !body.is_empty() {
            self.out.push_str("  <tendon>\n");
            self.out.push_str(&body);
            self.out.push_str("  </tendon>\n");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rotates v by the unit quaternion (w, x, y, z).
    fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
        let [w, x, y, z] = q;
        let u = [x, y, z];
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        let t = cross(u, v).map(|c| 2.0 * c);
        let ut = cross(u, t);
        [0, 1, 2].map(|i| v[i] + w * t[i] + ut[i])
    }

    #[test]
    fn quaternions_turn_the_plane_counter_clockwise_as_the_file() {
        for angle in [0.3, -1.2, 2.9] {
            let q: Vec<f64> = quat(angle).split(' ').map(|s| s.parse().unwrap()).collect();
            let x = rotate([q[0], q[1], q[2], q[3]], [1.0, 0.0, 0.0]);
            let z = rotate([q[0], q[1], q[2], q[3]], [0.0, 0.0, 1.0]);
            // planar u1 = (cos, sin) and u2 = (-sin, cos), in MuJoCo (x, 0, y)
            let (s, c) = angle.sin_cos();
            for (got, want) in [(x, [c, 0.0, s]), (z, [-s, 0.0, c])] {
                for i in 0..3 {
                    assert!(
                        (got[i] - want[i]).abs() < 1e-15,
                        "{angle}: {got:?} vs {want:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn numbers_read_back_to_the_same_f64() {
        for x in [0.1, 1.0 / 3.0, -2.5e-17, 6.02e23, 0.0, -0.0] {
            assert_eq!(num(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(num(-0.0), "0.0");
        assert_eq!(esc(r#"a<b&"c'"#), "a&lt;b&amp;&quot;c&apos;");
    }
}
