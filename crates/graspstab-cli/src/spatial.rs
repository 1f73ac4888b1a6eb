//! Format 2 (spatial) grasp files in `graspstab eval` and `graspstab check`: the JSON
//! report (`SpatialReport`, with the margin's breakdown and the plausibility warnings) and
//! the human summary, with the neutral and blocked directions in words.

use std::fmt::Write as _;

use graspstab_core::file::spatial::SpatialGraspFile;
use graspstab_core::file::{FileError, ForcesMode};
use graspstab_core::spatial::advice::REQUIRED_FRICTION_WARNING;
use graspstab_core::spatial::report::{describe_direction, SpatialReport, SpatialWhyReport};
use graspstab_core::spatial::SpatialReason;
use graspstab_core::spatial::{SolidShape, SpatialAnalysis};
use graspstab_core::Options;
use nalgebra::{Point3, Vector6};

use crate::commands::check::{
    equilibrium_line, finger_header, forces_words, located, tidy, warnings_section,
};
use crate::output::refuse_non_finite;
use crate::text::{list, num};

/// The analysis of a format 2 file and its report, with the margin's breakdown (when the
/// object is not held rigidly); refused when the report would hold a NaN or an infinity.
pub fn report_of(
    file: &SpatialGraspFile,
    options: &Options,
) -> Result<(SpatialAnalysis, SpatialReport), FileError> {
    let (analysis, report) =
        SpatialReport::analyse(&file.grasp, options).map_err(|e| file.locate(&e))?;
    refuse_non_finite(&report, &file.origin)?;
    Ok((analysis, report))
}

/// `graspstab check`'s summary of a format 2 file: the header, each finger's geometry,
/// force, torques, condition and friction, the equilibrium, the feasible and blocked
/// directions, the eigenvalues, the verdict with its reasons, the neutral directions in
/// words, the margin's breakdown and the warnings (the file's, then the plausibility
/// warnings at their keys' lines).
pub fn summary(
    file: &SpatialGraspFile,
    analysis: &SpatialAnalysis,
    report: &SpatialReport,
) -> String {
    let mut s = String::new();
    header(&mut s, file);
    for (k, f) in report.fingers.iter().enumerate() {
        finger_geometry(&mut s, file, k, true);
        let _ = writeln!(
            s,
            "  joint torques tau_s   {} (N m or N)",
            list(&f.joint_torques)
        );
        let condition = if f.stability_condition_eigenvalues.is_empty() {
            "none: no free motion at a fixed object (holds)".to_owned()
        } else {
            let verdict = if f.stable { "holds" } else { "FAILS" };
            format!(
                "eigenvalues {} ({verdict})",
                list(&f.stability_condition_eigenvalues)
            )
        };
        let _ = writeln!(s, "  stability condition   {condition}");
        let needs = match f.friction_ratio {
            Some(mu) => format!("needs mu >= {} (sqrt(f_y^2 + f_z^2)/(-f_x))", num(mu)),
            None => "needs: undefined, the finger does not press".into(),
        };
        let line = match (f.contact, f.friction, f.friction_ratio) {
            ("sliding", _, _) => "none: a sliding contact is frictionless".to_owned(),
            (_, Some(mu), Some(ratio)) => format!(
                "sqrt(f_y^2 + f_z^2)/|f_x| = {} vs mu = {} ({})",
                num(ratio),
                num(mu),
                if outside_cone(analysis, k) {
                    "OUTSIDE the cone"
                } else {
                    "inside the cone"
                }
            ),
            (_, Some(mu), None) => format!("{needs}; mu = {}", num(mu)),
            (_, None, _) => format!(
                "{needs}; no `friction` given: assumed not to slip (warned above mu = {})",
                num(REQUIRED_FRICTION_WARNING)
            ),
        };
        let _ = writeln!(s, "  friction              {line}");
    }
    stiffness_section(&mut s, report);
    let mut warnings: Vec<String> = file.warnings.iter().map(|w| w.to_string()).collect();
    warnings.extend(located(&file.origin, &report.warnings, |key| {
        file.position(key)
    }));
    for (k, f) in report.fingers.iter().enumerate() {
        if !f.presses {
            warnings.push(format!(
                "finger[{}] '{}' does not press on the object (f_x = {} N)",
                k + 1,
                f.name,
                num(f.force[0])
            ));
        }
    }
    warnings_section(&mut s, &warnings);
    s
}

/// The verdict found finger `k` outside its friction cone (with the verdict's tolerance).
fn outside_cone(analysis: &SpatialAnalysis, k: usize) -> bool {
    analysis
        .reasons
        .iter()
        .any(|r| matches!(r, SpatialReason::OutsideFrictionCone { finger, .. } if *finger == k))
}

/// What a format 2 file describes when its grasp cannot be analysed: the header and each
/// finger's geometry (with its force where the forces were solved), then a verdict line
/// announcing the error (on stderr).
pub fn geometry_only(file: &SpatialGraspFile) -> String {
    let mut s = String::new();
    header(&mut s, file);
    for k in 0..file.grasp.fingers.len() {
        finger_geometry(&mut s, file, k, file.solved);
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "verdict: none, the grasp cannot be analysed (the error follows on stderr)"
    );
    s
}

/// A 3-vector with round-off (relative to `scale`) shown as 0.
fn tidy3(v: &nalgebra::Vector3<f64>, scale: f64) -> String {
    list(&[tidy(v.x, scale), tidy(v.y, scale), tidy(v.z, scale)])
}

fn header(s: &mut String, file: &SpatialGraspFile) {
    let g = &file.grasp;
    let _ = writeln!(s, "file: {}", file.origin);
    if !g.name.is_empty() {
        let _ = writeln!(s, "name: {}", g.name);
    }
    let forces = forces_words(file.forces);
    let _ = writeln!(
        s,
        "format: 2 (spatial)    fingers: {}    forces: {forces}",
        g.fingers.len()
    );
    let _ = writeln!(
        s,
        "gravity: {} m/s^2 (base frame)",
        list(g.gravity.as_slice())
    );
    let o = &g.object;
    let shape = match o.shape {
        None => "no shape (curvatures at the contacts)".to_owned(),
        Some(SolidShape::Sphere { radius }) => format!("sphere of radius {} m", num(radius)),
        Some(SolidShape::Ellipsoid { semi_axes }) => {
            format!("ellipsoid of semi-axes {} m", list(semi_axes.as_slice()))
        }
        Some(SolidShape::Cylinder { radius, length }) => match length {
            Some(l) => format!("cylinder of radius {} m, length {} m", num(radius), num(l)),
            None => format!("cylinder of radius {} m, infinite", num(radius)),
        },
    };
    let _ = writeln!(
        s,
        "object: mass {} kg, centre of mass {} m (object frame), {shape}",
        num(o.mass),
        list(o.com.as_slice())
    );
    let p = o.pose.translation.vector;
    let (roll, pitch, yaw) = o.pose.rotation.euler_angles();
    let how = if file.pose_defaulted {
        "defaulted: centroid of the contact points, axes of the base"
    } else {
        "from the file"
    };
    let _ = writeln!(
        s,
        "object pose used: xyz = {} m, rpy = {} rad  [{how}]",
        tidy3(&p, p.norm()),
        list(&[tidy(roll, 1.0), tidy(pitch, 1.0), tidy(yaw, 1.0)])
    );
}

/// Finger `k`'s joints, tip, contact point and normal in the base and object frames,
/// where it meets the object's solid, and (when `with_force`) its contact force.
fn finger_geometry(s: &mut String, file: &SpatialGraspFile, k: usize, with_force: bool) {
    let finger = &file.grasp.fingers[k];
    let joints: Vec<_> = finger.joints.iter().map(|j| (j.kind, j.position)).collect();
    let tip = format!("tip radius {} m", num(finger.tip.radius));
    finger_header(s, k, &finger.name, &joints, finger.contact.model, &tip);
    let frame = finger.contact_frame();
    let pose = &file.grasp.object.pose;
    let point = frame.translation.vector;
    let in_object = (pose.inverse() * Point3::from(point)).coords;
    let normal = frame.rotation * nalgebra::Vector3::x();
    let size = point.norm().max(in_object.norm());
    let _ = writeln!(
        s,
        "  contact point         base frame {} m, finger normal {} (into the object)",
        tidy3(&point, size),
        tidy3(&normal, 1.0)
    );
    let _ = writeln!(
        s,
        "                        object frame {} m",
        tidy3(&in_object, size)
    );
    if let Some(Some(touch)) = file.surface.get(k) {
        let _ = writeln!(
            s,
            "  on the surface        nearest point {} m (object frame), {} m off it, normals {} rad apart",
            tidy3(&touch.point, size),
            num(touch.distance),
            num(touch.angle)
        );
    }
    if !with_force {
        let _ = writeln!(s, "  contact force Lf f    not solved (see the error)");
        return;
    }
    let source = match file.forces {
        ForcesMode::Explicit => "given",
        ForcesMode::Balance { .. } => "solved",
    };
    let f = finger.contact.force;
    let presses = if f.x < 0.0 { "presses" } else { "PULLS" };
    let scale = f.norm();
    let _ = writeln!(
        s,
        "  contact force Lf f    {} N ({source}; {presses})",
        tidy3(&f, scale)
    );
}

/// A D-scaled direction of the report in words.
fn words(d: &[f64; 6], length: f64) -> String {
    describe_direction(&Vector6::from_column_slice(d), length)
}

fn stiffness_section(s: &mut String, report: &SpatialReport) {
    equilibrium_line(s, &report.wrench, 3, "N, N m", report.equilibrium);
    let l = report.length;
    let _ = writeln!(
        s,
        "feasible directions: {} of 6 (the fingers follow them without slipping)",
        report.free_dimension
    );
    if report.blocked_directions.is_empty() {
        let _ = writeln!(s, "blocked directions: none");
    } else {
        let _ = writeln!(
            s,
            "blocked directions (held rigidly by the rolling contacts):"
        );
        for d in &report.blocked_directions {
            let _ = writeln!(s, "  - {}", words(d, l));
        }
    }
    if report.free_dimension == 0 {
        let _ = writeln!(
            s,
            "stiffness: none to analyse, the contacts hold the object rigidly"
        );
    } else {
        let _ = writeln!(
            s,
            "eigenvalues of H on the feasible directions: {} (ascending)",
            list(&report.eigenvalues)
        );
        let _ = writeln!(
            s,
            "scaled eigenvalues (D H D, D = diag(1, 1, 1, 1/L, 1/L, 1/L), L = {} m): {} N/m (ascending)",
            num(l),
            list(&report.scaled_eigenvalues)
        );
        let _ = writeln!(
            s,
            "margin (smallest scaled eigenvalue): {} N/m",
            num(report.scaled_eigenvalues[0])
        );
    }
    if report.neutral_directions.is_empty() {
        let _ = writeln!(s, "neutral directions: none");
    } else {
        let _ = writeln!(s, "neutral directions (zero stiffness):");
        for n in &report.neutral_directions {
            let _ = writeln!(
                s,
                "  - {} (scaled eigenvalue {} N/m)",
                n.name,
                num(n.scaled_eigenvalue)
            );
        }
    }
    if report.stable {
        let held = if report.free_dimension == 0 {
            " (held rigidly)"
        } else {
            ""
        };
        let _ = writeln!(s, "verdict: stable{held}");
    } else {
        let _ = writeln!(s, "verdict: NOT stable");
        for r in &report.reasons {
            let _ = writeln!(s, "  - {}", r.message);
        }
    }
    if let Some(why) = &report.why {
        why_section(s, why, l);
    }
}

/// The margin split by finger and by term.
fn why_section(s: &mut String, why: &SpatialWhyReport, length: f64) {
    let _ = writeln!(
        s,
        "why: margin {} N/m along {}; its parts (N/m):",
        num(why.margin),
        words(&why.direction, length)
    );
    let _ = writeln!(s, "  object gravity        {}", num(why.object_gravity));
    for f in &why.fingers {
        let _ = writeln!(
            s,
            "  finger '{}': joint springs {}, link gravity {}, contact force {} (finger) + {} (object), contact curvature {}, rolling {}; total {}",
            f.name,
            num(f.joint_springs),
            num(f.link_gravity),
            num(f.contact_force_finger),
            num(f.contact_force_object),
            num(f.contact_curvature),
            num(f.rolling),
            num(f.total)
        );
    }
    let _ = writeln!(s, "  sum                   {}", num(why.total));
}
