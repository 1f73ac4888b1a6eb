//! [`GraspFile::to_toml`]: a complete grasp file (format 1) for a grasp.

use std::fmt::Write;

use super::{ForcesMode, GraspFile};
use crate::model::{Finger, Fingertip, Grasp};
use crate::placement::grasp::FingerPlace;
use crate::placement::outline::OutlineAt;
use crate::se2::Pose;

/// An f64 as TOML: Rust's shortest round-trip form (`0.1`, `1e-7`, `-0.0`) is valid TOML.
pub(super) fn num(v: f64) -> String {
    format!("{v:?}")
}

pub(super) fn string(s: &str) -> String {
    toml::Value::String(s.to_owned()).to_string()
}

/// The angle to write for the rotation of `p`: of the few floats next to `atan2` (or next
/// to it ± k·2π, k ≤ 4, for angles given outside (−π, π]: a `set` of −9.44 rad is
/// atan2 − 2·2π), one whose `(cos, sin)` is exactly the stored rotation, so that reading
/// the file back gives the same pose bit for bit (there nearly always is one; otherwise
/// `atan2` itself).
fn exact_angle(p: &Pose) -> f64 {
    let c = p.unit_complex();
    let (re, im) = (c.re, c.im);
    let a = p.angle();
    let tau = std::f64::consts::TAU;
    let turns = [0.0, -1.0, 1.0, -2.0, 2.0, -3.0, 3.0, -4.0, 4.0];
    for start in turns.map(|k| a + k * tau) {
        let (mut up, mut down) = (start, start);
        for _ in 0..8 {
            for x in [up, down] {
                let (s, co) = x.sin_cos();
                if s == im && co == re {
                    return x;
                }
            }
            up = next_toward(up, f64::INFINITY);
            down = next_toward(down, f64::NEG_INFINITY);
        }
    }
    a
}

/// The neighbouring float of `x` in the direction of `to` (finite, non-NaN `x`).
pub(super) fn next_toward(x: f64, to: f64) -> f64 {
    if x == 0.0 {
        let tiny = f64::from_bits(1);
        return if to > 0.0 { tiny } else { -tiny };
    }
    let bits = x.to_bits();
    let up = (to > x) == (x > 0.0);
    f64::from_bits(if up { bits + 1 } else { bits - 1 })
}

fn pose(p: &Pose) -> String {
    let t = p.translation();
    format!(
        "{{ x = {}, y = {}, angle = {} }}",
        num(t.x),
        num(t.y),
        num(exact_angle(p))
    )
}

fn vec2(x: f64, y: f64) -> String {
    format!("[{}, {}]", num(x), num(y))
}

impl GraspFile {
    /// A complete grasp file for this grasp. Reading it back gives the same grasp, bit for
    /// bit: numbers are written in Rust's shortest round-trip form and poses as
    /// `{ x, y, angle }` with an angle whose cosine and sine are the stored rotation.
    /// A diagonal joint stiffness is written per joint, any other as the full matrix. In balance mode the forces are left out (they are
    /// solved again on reading); the object pose is always written, so a defaulted pose
    /// stays where it was. A placed finger is written with its `[finger.place]` and the
    /// file's initial guesses (so it is placed again, to the same posture, on reading);
    /// [`GraspFile::to_explicit_toml`] writes the solved postures instead.
    ///
    /// ```
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-2.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// let again = graspstab_core::file::parse_str(&file.to_toml(), "copy.toml").unwrap();
    /// assert_eq!(again.forces, file.forces);
    /// assert_eq!(again.grasp.fingers[1].joints, file.grasp.fingers[1].joints);
    /// ```
    pub fn to_toml(&self) -> String {
        let placed: Vec<Option<Placed>> = (0..self.grasp.fingers.len())
            .map(|k| {
                let place = self.places.get(k).copied().flatten()?;
                let guess = self.template.as_ref()?.fingers.get(k)?;
                Some((place, guess))
            })
            .collect();
        let snaps: Vec<bool> = (0..self.grasp.fingers.len())
            .map(|k| self.is_snapped(k))
            .collect();
        write_grasp(&self.grasp, self.forces, &placed, &snaps)
    }

    /// The explicit file of this grasp (what `graspstab place` writes): every placed
    /// finger written with its solved joint positions, θ_k as `contact_angle` and κ_o as
    /// `object_curvature`, without `[finger.place]`; the object pose and shape kept.
    /// It evaluates exactly like this file, and so does it with `[object.shape]` removed:
    /// when the file gives no `length`, the shape's size R (the length of the scaled
    /// eigenvalues with a shape) is written as `length`.
    ///
    /// ```
    /// use graspstab_core::Options;
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/yamada-example-1-stadium.toml");
    /// let file = graspstab_core::file::load(std::path::Path::new(path)).unwrap();
    /// let explicit = graspstab_core::file::parse_str(&file.to_explicit_toml(), "out.toml").unwrap();
    /// assert!(explicit.placements().iter().all(Option::is_none));
    /// let (a, b) = (file.analyse(&Options::default()).unwrap(), explicit.analyse(&Options::default()).unwrap());
    /// assert_eq!(a.stiffness, b.stiffness);
    /// assert_eq!(a.scaled_eigenvalues, b.scaled_eigenvalues);
    /// ```
    pub fn to_explicit_toml(&self) -> String {
        let mut grasp = self.grasp.clone();
        if grasp.length.is_none() {
            grasp.length = grasp.object.shape.as_ref().map(|s| s.size());
        }
        grasp_to_toml(&grasp, self.forces)
    }
}

/// A placed finger to write: its placement and its initial guesses (the template's
/// finger).
type Placed<'a> = (FingerPlace, &'a Finger);

/// A complete grasp file for `grasp` with forces given as `forces` says, like
/// [`GraspFile::to_toml`]: for a grasp built or changed in code rather than read from a
/// file. In explicit mode its contact forces are written as they are, so reading the file
/// back gives the same grasp bit for bit.
///
/// ```
/// use graspstab_core::file::{grasp_to_toml, parse_str, ForcesMode};
/// let grasp = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
/// let file = parse_str(&grasp_to_toml(&grasp, ForcesMode::Explicit), "copy.toml").unwrap();
/// assert_eq!(file.grasp.fingers, grasp.fingers);
/// assert_eq!(file.grasp.object, grasp.object);
/// ```
pub fn grasp_to_toml(g: &Grasp, forces: ForcesMode) -> String {
    write_grasp(g, forces, &[], &[])
}

/// The file of `g`; `placed[k]`, when given, writes finger k as placed, and `snaps[k]`
/// with `snap = true`.
fn write_grasp(g: &Grasp, forces: ForcesMode, placed: &[Option<Placed>], snaps: &[bool]) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail: the results of writeln! are ignored below.
    let _ = writeln!(
        out,
        "# grasp file written by graspstab (format 1, docs/grasp-files.md)"
    );
    let _ = writeln!(out, "format = 1");
    let _ = writeln!(out, "name = {}", string(&g.name));
    let _ = writeln!(out, "gravity = {}", vec2(g.gravity.x, g.gravity.y));
    if let Some(l) = g.length {
        let _ = writeln!(out, "length = {}", num(l));
    }
    let _ = writeln!(out, "\n[object]");
    let _ = writeln!(out, "mass = {}", num(g.object.mass));
    let _ = writeln!(out, "com = {}", vec2(g.object.com.x, g.object.com.y));
    let _ = writeln!(out, "pose = {}", pose(&g.object.pose));
    if let Some(i) = g.object.inertia {
        let _ = writeln!(out, "inertia = {}", num(i));
    }
    if let Some(shape) = &g.object.shape {
        super::parse::shape::write_shape(&mut out, shape);
    }
    let _ = writeln!(out, "\n[forces]");
    match forces {
        ForcesMode::Explicit => {
            let _ = writeln!(out, "mode = \"explicit\"");
        }
        ForcesMode::Balance { grip } => {
            let _ = writeln!(out, "mode = \"balance\"\ngrip = {}", num(grip));
        }
    }
    for (k, f) in g.fingers.iter().enumerate() {
        let snap = snaps.get(k).copied().unwrap_or(false);
        write_finger(&mut out, f, forces, placed.get(k).copied().flatten(), snap);
    }
    out
}

/// Finger `f`; when `placed`, with its `[finger.place]`, the guesses' joint positions and
/// contact angle and no `object_curvature`; with `snap = true` when `snap` (its positions
/// are the snapped ones, so reading it back snaps by nothing).
fn write_finger(
    out: &mut String,
    f: &Finger,
    forces: ForcesMode,
    placed: Option<Placed>,
    snap: bool,
) {
    let _ = writeln!(out, "\n[[finger]]");
    let _ = writeln!(out, "name = {}", string(&f.name));
    let _ = writeln!(out, "base = {}", pose(&f.base));
    if snap {
        let _ = writeln!(out, "snap = true");
    }
    let diagonal = f.has_diagonal_stiffness();
    if !diagonal {
        let rows: Vec<String> = f
            .stiffness
            .row_iter()
            .map(|row| {
                let items: Vec<String> = row.iter().map(|v| num(*v)).collect();
                format!("[{}]", items.join(", "))
            })
            .collect();
        let _ = writeln!(out, "stiffness = [{}]", rows.join(", "));
    }
    for (l, j) in f.joints.iter().enumerate() {
        let position = placed
            .and_then(|(_, guess)| guess.joints.get(l))
            .map_or(j.position, |g| g.position);
        let _ = writeln!(out, "\n  [[finger.joint]]");
        let _ = writeln!(out, "  type = \"{}\"", j.kind.as_str());
        let _ = writeln!(out, "  offset = {}", pose(&j.offset));
        let _ = writeln!(out, "  position = {}", num(position));
        if diagonal {
            if let Some(s) = f.stiffness.get((l, l)) {
                let _ = writeln!(out, "  stiffness = {}", num(*s));
            }
        }
        let _ = writeln!(out, "  mass = {}", num(j.mass));
        let _ = writeln!(out, "  com = {}", vec2(j.com.x, j.com.y));
        if let Some(i) = j.inertia {
            let _ = writeln!(out, "  inertia = {}", num(i));
        }
        if let Some(l) = j.torque_limit {
            let _ = writeln!(out, "  torque_limit = {}", num(l));
        }
        if let Some([lower, upper]) = j.limits {
            let _ = writeln!(out, "  limits = {}", vec2(lower, upper));
        }
    }
    let _ = writeln!(out, "\n  [finger.tip]");
    match f.tip {
        Fingertip::Round {
            offset,
            contact_angle,
            radius,
        } => {
            let _ = writeln!(out, "  offset = {}", pose(&offset));
            match placed {
                // θ_k is place.tip_angle.
                Some((
                    FingerPlace {
                        tip_angle: Some(_), ..
                    },
                    _,
                )) => {}
                // The guess of the solved θ_k.
                Some((_, guess)) => {
                    if let Fingertip::Round { contact_angle, .. } = guess.tip {
                        let _ = writeln!(out, "  contact_angle = {}", num(contact_angle));
                    }
                }
                None => {
                    let _ = writeln!(out, "  contact_angle = {}", num(contact_angle));
                }
            }
            let _ = writeln!(out, "  radius = {}", num(radius));
        }
        Fingertip::Frame { frame, curvature } => {
            let _ = writeln!(out, "  frame = {}", pose(&frame));
            let _ = writeln!(out, "  curvature = {}", num(curvature));
        }
    }
    if let Some((place, _)) = placed {
        let _ = writeln!(out, "\n  [finger.place]");
        let _ = match place.at {
            OutlineAt::Angle(a) => writeln!(out, "  at = {{ angle = {} }}", num(a)),
            OutlineAt::S(s) => writeln!(out, "  at = {{ s = {} }}", num(s)),
        };
        if let Some(theta) = place.tip_angle {
            let _ = writeln!(out, "  tip_angle = {}", num(theta));
        }
    }
    let c = &f.contact;
    let _ = writeln!(out, "\n  [finger.contact]");
    let _ = writeln!(out, "  model = \"{}\"", c.model.as_str());
    if placed.is_none() {
        let _ = writeln!(out, "  object_curvature = {}", num(c.object_curvature));
    }
    if forces == ForcesMode::Explicit {
        let _ = writeln!(out, "  force = {}", vec2(c.force.x, c.force.y));
    }
    if let Some(mu) = c.friction {
        let _ = writeln!(out, "  friction = {}", num(mu));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_angles_reproduce_the_rotation_exactly() {
        for i in 0..4000 {
            let a = -6.4 + 12.8 * f64::from(i) / 4000.0 + 1e-3 * f64::from(i % 7);
            let p = Pose::new(0.0, 0.0, a);
            let again = Pose::new(0.0, 0.0, exact_angle(&p));
            assert_eq!(again, p, "angle {a}");
        }
        assert_eq!(exact_angle(&Pose::identity()), 0.0);
    }

    #[test]
    fn neighbouring_floats() {
        assert!(next_toward(1.0, 2.0) > 1.0 && next_toward(1.0, 0.0) < 1.0);
        assert!(next_toward(-1.0, 0.0) > -1.0 && next_toward(-1.0, -2.0) < -1.0);
        assert!(next_toward(0.0, 1.0) > 0.0 && next_toward(0.0, -1.0) < 0.0);
    }
}
