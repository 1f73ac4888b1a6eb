//! The MuJoCo export of an object with an outline (docs/mujoco.md): every example with a
//! shape exports to MJCF that parses as XML with the expected geoms, and the exported
//! object's cross-section in the plane of motion, read back from the MJCF's geoms and
//! mesh vertices, is within 1e-3 R of the outline (sampled both ways).

mod file_support;

use file_support::{example, example_files, file_name};
use graspstab_core::export::{to_mjcf, MjcfOptions};
use graspstab_core::file::{load, parse_str};
use graspstab_core::model::Grasp;
use graspstab_core::shape::Shape;
use nalgebra::Vector2;

/// The documented distance, relative to the shape's size R.
const TOLERANCE: f64 = 1e-3;

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace().map(|x| x.parse().unwrap()).collect()
}

/// A cross-section in the plane y = 0 of one exported solid, in the object frame.
enum Section {
    Disc(Vector2<f64>, f64),
    Ellipse(f64, f64),
    Rect(Vector2<f64>, [f64; 2]),
    /// A convex polygon: the mesh vertices projected on the plane (they come in ±y pairs).
    Convex(Vec<Vector2<f64>>),
}

impl Section {
    fn contains(&self, p: &Vector2<f64>) -> bool {
        match self {
            Section::Disc(c, r) => (p - c).norm() <= *r,
            Section::Ellipse(a, b) => (p.x / a).powi(2) + (p.y / b).powi(2) <= 1.0,
            Section::Rect(c, h) => (p.x - c.x).abs() <= h[0] && (p.y - c.y).abs() <= h[1],
            Section::Convex(v) => {
                let n = v.len();
                (0..n).all(|i| {
                    let (a, b) = (v[i], v[(i + 1) % n]);
                    (b - a).perp(&(p - a)) >= 0.0
                })
            }
        }
    }

    /// Points of the section's boundary (about `n` of them).
    fn boundary(&self, n: usize) -> Vec<Vector2<f64>> {
        let angles = (0..n).map(move |i| std::f64::consts::TAU * i as f64 / n as f64);
        match self {
            Section::Disc(c, r) => angles
                .map(|t| c + Vector2::new(t.cos(), t.sin()) * *r)
                .collect(),
            Section::Ellipse(a, b) => angles
                .map(|t| Vector2::new(a * t.cos(), b * t.sin()))
                .collect(),
            Section::Rect(c, h) => {
                let corners = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
                    .map(|(sx, sy)| c + Vector2::new(sx * h[0], sy * h[1]));
                polygon_points(&corners, n)
            }
            Section::Convex(v) => polygon_points(v, n),
        }
    }
}

fn polygon_points(v: &[Vector2<f64>], n: usize) -> Vec<Vector2<f64>> {
    let per_edge = (n / v.len()).max(4);
    (0..v.len())
        .flat_map(|i| {
            let (a, b) = (v[i], v[(i + 1) % v.len()]);
            (0..per_edge).map(move |k| a + (b - a) * (k as f64 / per_edge as f64))
        })
        .collect()
}

/// The counter-clockwise convex hull of points (monotone chain).
fn hull(mut pts: Vec<Vector2<f64>>) -> Vec<Vector2<f64>> {
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    let mut lower: Vec<Vector2<f64>> = Vec::new();
    for p in &pts {
        while lower.len() >= 2
            && (lower[lower.len() - 1] - lower[lower.len() - 2]).perp(&(p - lower[lower.len() - 1]))
                <= 0.0
        {
            lower.pop();
        }
        lower.push(*p);
    }
    let mut upper: Vec<Vector2<f64>> = Vec::new();
    for p in pts.iter().rev() {
        while upper.len() >= 2
            && (upper[upper.len() - 1] - upper[upper.len() - 2]).perp(&(p - upper[upper.len() - 1]))
                <= 0.0
        {
            upper.pop();
        }
        upper.push(*p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The exported outline's sections (the object body's `object/outline-*` geoms), with the
/// kinds of geom met, checked for their placement conventions on the way.
fn outline_sections(xml: &str) -> (Vec<Section>, Vec<String>) {
    let doc = roxmltree::Document::parse(xml).expect("the MJCF is XML");
    let meshes: std::collections::HashMap<&str, Vec<f64>> = doc
        .descendants()
        .filter(|n| n.has_tag_name("mesh"))
        .map(|n| {
            (
                n.attribute("name").unwrap(),
                numbers(n.attribute("vertex").unwrap()),
            )
        })
        .collect();
    let object = doc
        .descendants()
        .find(|n| n.has_tag_name("body") && n.attribute("name") == Some("object"))
        .expect("the object body");
    let mut sections = Vec::new();
    let mut kinds = Vec::new();
    for g in object.children().filter(|n| n.has_tag_name("geom")) {
        let name = g.attribute("name").unwrap();
        if !name.starts_with("object/outline-") {
            // the patches collide only through the pairs and are hidden by default
            assert_eq!(g.attribute("contype"), Some("0"), "{name}");
            assert_eq!(g.attribute("group"), Some("3"), "{name}");
            continue;
        }
        assert_eq!(
            (g.attribute("contype"), g.attribute("conaffinity")),
            (Some("1"), Some("1"))
        );
        let kind = g.attribute("type").unwrap().to_owned();
        let size = g.attribute("size").map(numbers).unwrap_or_default();
        let pos = g
            .attribute("pos")
            .map(numbers)
            .unwrap_or_else(|| vec![0.0; 3]);
        assert_eq!(pos[1], 0.0, "{name}: in the plane");
        let centre = Vector2::new(pos[0], pos[2]);
        sections.push(match kind.as_str() {
            "cylinder" => {
                // axis along MuJoCo's y: -90 degrees about x
                assert_eq!(
                    g.attribute("quat"),
                    Some("0.7071067811865476 -0.7071067811865476 0 0")
                );
                Section::Disc(centre, size[0])
            }
            "ellipsoid" => Section::Ellipse(size[0], size[2]),
            "box" => Section::Rect(centre, [size[0], size[2]]),
            "mesh" => {
                let v = &meshes[g.attribute("mesh").unwrap()];
                let pts: Vec<Vector2<f64>> =
                    v.chunks(3).map(|c| Vector2::new(c[0], c[2])).collect();
                assert_eq!(v.len() % 6, 0, "{name}: vertices in +-y pairs");
                Section::Convex(hull(pts))
            }
            other => panic!("{name}: unexpected geom type {other}"),
        });
        kinds.push(kind);
    }
    (sections, kinds)
}

/// The largest distances of the exported cross-section from the outline: how far inside
/// the union an outline point's inward offset fails to be, resp. how far outside the
/// outline a section's boundary reaches; both must be within `TOLERANCE` R.
fn assert_section_follows(shape: &Shape, sections: &[Section], what: &str) {
    let tol = TOLERANCE * shape.size();
    let inside = |p: &Vector2<f64>| sections.iter().any(|s| s.contains(p));
    let n = 4000;
    for i in 0..n {
        let Ok(q) = shape.at_s(i as f64 / n as f64) else {
            continue; // a sharp corner
        };
        assert!(
            inside(&(q.point - q.normal * tol)),
            "{what}: the section misses the outline by more than {tol} m at s = {}",
            q.s
        );
        assert!(
            !inside(&(q.point + q.normal * tol)),
            "{what}: the section bulges out by more than {tol} m at s = {}",
            q.s
        );
    }
    for s in sections {
        for p in s.boundary(800) {
            let d = shape.signed_distance(&p);
            assert!(
                d <= tol,
                "{what}: a section point {p:?} is {d} m outside the outline"
            );
        }
    }
}

#[test]
fn every_example_with_a_shape_exports_and_its_cross_section_is_the_outline() {
    let mut seen = 0;
    for path in example_files() {
        let file = load(&path).unwrap();
        let Some(shape) = file.grasp.object.shape.clone() else {
            continue;
        };
        let name = file_name(&path);
        let xml =
            to_mjcf(&file.grasp, &MjcfOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let (sections, kinds) = outline_sections(&xml);
        let expected: &[&str] = match &shape {
            Shape::Stadium(_) => &["box", "cylinder", "cylinder"],
            Shape::Ellipse(_) => &["ellipsoid"],
            _ => &[],
        };
        if expected.is_empty() {
            assert!(kinds.iter().all(|k| k == "mesh"), "{name}: {kinds:?}");
        } else {
            assert_eq!(kinds, expected, "{name}");
        }
        if name.contains("concave") {
            // concave: several convex pieces, and the dent's patch is its tangent plane
            assert!(kinds.len() >= 2, "{name}: {kinds:?}");
            assert!(
                xml.contains("no MuJoCo primitive is concave, so its patch is the tangent plane")
            );
        }
        assert_section_follows(&shape, &sections, &name);
        seen += 1;
    }
    assert!(seen >= 5, "{seen} examples with a shape");
}

/// Example 1 on other outlines: circle and rectangles (no example has them).
fn on_shape(shape: &str) -> Grasp {
    let text = std::fs::read_to_string(example("yamada-example-1-stadium.toml"))
        .unwrap()
        .replace("type = \"stadium\"", &format!("{shape}\n  # was a stadium"))
        .replace("length = 0.02", "")
        .replace("radius = 0.01 ", "");
    parse_str(&text, "test")
        .unwrap_or_else(|e| panic!("{shape}: {e}"))
        .grasp
}

#[test]
fn circles_and_rectangles_are_cylinders_and_boxes() {
    for (shape, expected) in [
        ("type = \"circle\"\n  radius = 0.02", &["cylinder"][..]),
        ("type = \"rectangle\"\n  size = [0.04, 0.02]", &["box"][..]),
        (
            "type = \"rectangle\"\n  size = [0.04, 0.02]\n  corner_radius = 0.004",
            &["box", "box", "cylinder", "cylinder", "cylinder", "cylinder"][..],
        ),
        (
            // the corner radius at its largest, min(w, h)/2: a stadium's boxes and discs
            "type = \"rectangle\"\n  size = [0.04, 0.02]\n  corner_radius = 0.01",
            &["box", "cylinder", "cylinder", "cylinder", "cylinder"][..],
        ),
    ] {
        let grasp = on_shape(shape);
        let xml = to_mjcf(&grasp, &MjcfOptions::default()).unwrap();
        let (sections, kinds) = outline_sections(&xml);
        assert_eq!(kinds, expected, "{shape}");
        assert_section_follows(grasp.object.shape.as_ref().unwrap(), &sections, shape);
    }
}

#[test]
fn each_contact_starts_at_its_equilibrium_depth() {
    // margin = -f_x (1 - d) A / K with A = MuJoCo's body_invweight0 of the object (2/(3 m))
    // plus the fingertip link's; Example 1: 10 N, d = 0.99, K = 1e7, m_o = 0.5 kg, and the
    // link's 11.484375 as MuJoCo 3.x computes it for Table 2's finger (printed by
    // `mujoco.MjModel.body_invweight0`)
    let grasp = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
    let xml = to_mjcf(&grasp, &MjcfOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let margins: Vec<f64> = doc
        .descendants()
        .filter(|n| n.has_tag_name("pair"))
        .map(|n| n.attribute("margin").unwrap().parse().unwrap())
        .collect();
    let expected = 10.0 * 0.01 * (4.0 / 3.0 + 11.484375) / 1e7;
    assert_eq!(margins.len(), 2);
    for m in margins {
        assert!(
            (m - expected).abs() <= 1e-12 * expected,
            "{m} vs {expected}"
        );
    }
}
