//! Writes the drawings and sweep plots of Yamada 2015, Examples 1-6, to a folder
//! (default `docs/gallery`): `example-N.svg` (the grasp at m_o = 0.5 kg with its
//! translational stiffness ellipse) and `example-N-sweep.svg` (object mass 0..1 kg;
//! for Example 6 the link mass 0..0.1 kg at m_o = 0.5 kg, as in Fig 8).
//!
//! Run: `cargo run --release --example gallery -- [OUT_DIR]` (or `scripts/gallery.sh`);
//! with `PNG=1` also a PNG of every picture.

use std::path::PathBuf;

use std::f64::consts::{FRAC_PI_2, PI};

use graspstab_core::draw::{self, DrawOptions};
use graspstab_core::examples::{yamada_example, yamada_example_with};
use graspstab_core::{analyse, forces, ContactModel, Options};
use graspstab_core::{Contact, Finger, Fingertip, Grasp, Joint, JointKind, Object, Pose};
use nalgebra::Vector2;

/// m_o of the grasp drawings (kg).
const DRAWN_MASS: f64 = 0.5;
/// Grip of the n-joint grasp (N).
const GRIP: f64 = 10.0;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "docs/gallery".into()),
    );
    std::fs::create_dir_all(&out)?;
    let options = Options::default();
    let masses: Vec<f64> = (0..=50).map(|i| i as f64 / 50.0).collect();
    for n in 1..=6u8 {
        let grasp = yamada_example(n, DRAWN_MASS)?;
        let analysis = analyse(&grasp, &options)?;
        let picture = DrawOptions {
            stiffness: true,
            title: Some(format!(
                "Yamada 2015, Example {n}: m_o = {DRAWN_MASS} kg ({})",
                if analysis.stable() {
                    "stable"
                } else {
                    "unstable"
                }
            )),
            ..Default::default()
        };
        let svg = draw::grasp_svg(&grasp, Some(&analysis), &picture)?;
        write(&out, &format!("example-{n}.svg"), &svg)?;
        let plot = if n == 6 {
            let link_masses: Vec<f64> = (0..=50).map(|i| 0.1 * i as f64 / 50.0).collect();
            draw::sweep(
                "Yamada 2015, Example 6: Example 1 with m_o = 0.5 kg, link mass m_kl varied",
                "m_kl",
                "kg",
                link_masses,
                |m| yamada_example_with(6, DRAWN_MASS, m, ContactModel::Rolling),
                &options,
            )?
        } else {
            draw::sweep(
                format!("Yamada 2015, Example {n}: object mass m_o varied"),
                "m_o",
                "kg",
                masses.clone(),
                |m| yamada_example(n, m),
                &options,
            )?
        };
        write(
            &out,
            &format!("example-{n}-sweep.svg"),
            &draw::sweep_svg(&plot)?,
        )?;
    }
    let grasp = n_joint_grasp(DRAWN_MASS)?;
    let analysis = analyse(&grasp, &options)?;
    let picture = DrawOptions {
        stiffness: true,
        ..Default::default()
    };
    write(
        &out,
        "n-joint.svg",
        &draw::grasp_svg(&grasp, Some(&analysis), &picture)?,
    )?;
    let plot = draw::sweep(
        "A two-joint and a four-joint finger: object mass m_o varied",
        "m_o",
        "kg",
        masses,
        n_joint_grasp,
        &options,
    )?;
    write(&out, "n-joint-sweep.svg", &draw::sweep_svg(&plot)?)?;
    Ok(())
}

/// A two-joint finger (the configuration of Yamada's earlier work [22]) and a redundant
/// four-joint finger with a prismatic joint, touching the object at (±0.02, 0.07) m with
/// horizontal contact normals, holding an object of mass `mass` with the grip [`GRIP`]. Unit joint stiffness;
/// with these springs the object is unstable in rotation (λ1 < 0) at every mass.
fn n_joint_grasp(mass: f64) -> graspstab_core::Result<Grasp> {
    let revolute = |offset: f64, q: f64| {
        Joint::new(JointKind::Revolute, Pose::new(offset, 0.0, 0.0), q)
            .with_mass(0.02, [0.015, 0.0])
    };
    let (radius, tip_offset) = (0.005, 0.03);
    let tip = |angle: f64| Fingertip::Round {
        offset: Pose::new(tip_offset, 0.0, 0.0),
        contact_angle: angle,
        radius,
    };
    let contact = Contact::new(ContactModel::Rolling, 100.0, [-10.0, 0.0]);
    let (half, height) = (0.02, 0.07);
    // Two joints: base, link 0.045 m, tip centre at (half + radius, height).
    let base = Vector2::new(0.035, 0.0);
    let (q1, q2) = reach(
        base,
        0.0,
        Vector2::new(half + radius, height),
        0.045,
        tip_offset,
        1.0,
    );
    let two = Finger::new(
        "two-joint",
        Pose::new(base.x, base.y, 0.0),
        vec![revolute(0.0, q1), revolute(0.045, q2)],
        tip(PI - q1 - q2),
        contact,
    );
    // Four joints: the first two chosen, the last two reach the tip centre.
    let base = Vector2::new(-0.045, 0.0);
    let (q0, stroke) = (FRAC_PI_2 - 0.25, 0.012);
    let third = base + (0.02 + stroke + 0.01) * Vector2::new(q0.cos(), q0.sin());
    let (q3, q4) = reach(
        third,
        q0,
        Vector2::new(-half - radius, height),
        0.025,
        tip_offset,
        -1.0,
    );
    let four = Finger::new(
        "four-joint",
        Pose::new(base.x, base.y, 0.0),
        vec![
            revolute(0.0, q0),
            Joint::new(JointKind::Prismatic, Pose::new(0.02, 0.0, 0.0), stroke)
                .with_mass(0.02, [0.0, 0.0]),
            revolute(0.01, q3),
            revolute(0.025, q4),
        ],
        tip(-(q0 + q3 + q4)),
        contact,
    );
    let mut grasp = Grasp::new(
        [0.0, -9.8],
        Object::new(mass, Pose::new(0.0, height, 0.0)),
        vec![two, four],
    );

    grasp.name = "n-joint fingers".into();
    forces::balance(&mut grasp, GRIP)?;
    Ok(grasp)
}

/// Joint angles of a planar two-link chain at `joint` (frame angle `angle` before it)
/// with links `l1`, `l2` that put the chain's end at `target`; `elbow` (±1) picks the
/// bending direction.
fn reach(
    joint: Vector2<f64>,
    angle: f64,
    target: Vector2<f64>,
    l1: f64,
    l2: f64,
    elbow: f64,
) -> (f64, f64) {
    let d = target - joint;
    let cos_b = ((d.norm_squared() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let b = elbow * cos_b.acos();
    let a = d.y.atan2(d.x) - (l2 * b.sin()).atan2(l1 + l2 * b.cos()) - angle;
    (a, b)
}

/// Writes `svg` as `dir/name`, and with `PNG=1` in the environment a PNG of it beside it
/// (at display size, for a quick look; not committed).
fn write(dir: &std::path::Path, name: &str, svg: &str) -> Result<(), Box<dyn std::error::Error>> {
    let path = dir.join(name);
    std::fs::write(&path, svg)?;
    println!("wrote {}", path.display());
    if std::env::var("PNG").as_deref() == Ok("1") {
        let png = path.with_extension("png");
        std::fs::write(&png, draw::svg_to_png(svg, 1.0)?)?;
        println!("wrote {}", png.display());
    }
    Ok(())
}
