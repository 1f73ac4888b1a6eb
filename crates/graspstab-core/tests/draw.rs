//! Grasp pictures and sweep plots: valid SVG, the expected tagged elements, and PNG
//! renderings (resvg) that are not blank and put the grasp where its coordinates say.
#![cfg(feature = "draw")]

use graspstab_core::draw::{self, DrawOptions, Scene, SweepPanel, SweepPlot, SweepSeries};
use graspstab_core::examples::yamada_example;
use graspstab_core::model::*;
use graspstab_core::se2::Pose;
use graspstab_core::{analyse, GraspError, Options};
use resvg::{tiny_skia, usvg};

fn parse(svg: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(svg).expect("the SVG is well-formed XML")
}

/// Elements whose class list contains `class`.
fn count(doc: &roxmltree::Document, class: &str) -> usize {
    doc.descendants()
        .filter(|n| {
            n.attribute("class")
                .is_some_and(|c| c.split_whitespace().any(|w| w == class))
        })
        .count()
}

fn count_tag(doc: &roxmltree::Document, class: &str, tag: &str) -> usize {
    doc.descendants()
        .filter(|n| n.tag_name().name() == tag && n.attribute("class") == Some(class))
        .count()
}

fn render(svg: &str) -> tiny_skia::Pixmap {
    let mut opt = usvg::Options::default();
    opt.fontdb_mut().load_system_fonts();
    let tree = usvg::Tree::from_str(svg, &opt).expect("usvg reads the SVG");
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).expect("pixmap");
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap
}

fn numbers(doc: &roxmltree::Document, attr: &str) -> Vec<f64> {
    doc.root_element()
        .attribute(attr)
        .unwrap_or_else(|| panic!("root has {attr}"))
        .split_whitespace()
        .map(|v| v.parse().expect("a number"))
        .collect()
}

/// A grasp with a one-joint prismatic finger, a four-joint finger (revolute and
/// prismatic) with a flat frame tip, and a concave object surface.
fn mixed_grasp() -> Grasp {
    let pusher = Finger::new(
        "pusher",
        Pose::new(0.06, 0.04, std::f64::consts::PI),
        vec![Joint::new(JointKind::Prismatic, Pose::identity(), 0.02)],
        Fingertip::Frame {
            frame: Pose::new(0.01, 0.0, 0.0),
            curvature: 0.0,
        },
        Contact::new(ContactModel::Sliding, 50.0, [-5.0, 0.0]),
    );
    let joints = vec![
        Joint::new(JointKind::Revolute, Pose::identity(), 1.2),
        Joint::new(JointKind::Prismatic, Pose::new(0.02, 0.0, 0.0), 0.01),
        Joint::new(JointKind::Revolute, Pose::new(0.01, 0.0, 0.0), -0.6),
        Joint::new(JointKind::Revolute, Pose::new(0.02, 0.0, 0.0), -0.4),
    ];
    let long = Finger::new(
        "long",
        Pose::new(-0.02, 0.0, 0.0),
        joints,
        Fingertip::Round {
            offset: Pose::new(0.02, 0.0, 0.0),
            contact_angle: 0.0,
            radius: 0.006,
        },
        Contact::new(ContactModel::Rolling, -20.0, [-5.0, 1.0]),
    );
    let mut g = Grasp::new(
        [0.0, -9.8],
        Object::new(0.1, Pose::new(0.02, 0.04, 0.0)),
        vec![pusher, long],
    );
    g.name = "mixed <test> & grasp".into();
    g
}

#[test]
fn every_example_has_one_element_per_link_joint_and_contact() {
    for n in 1..=6 {
        let grasp = yamada_example(n, 0.4).unwrap();
        let analysis = analyse(&grasp, &Options::default()).unwrap();
        let options = DrawOptions {
            stiffness: true,
            ..Default::default()
        };
        let svg = draw::grasp_svg(&grasp, Some(&analysis), &options).unwrap();
        let doc = parse(&svg);
        let joints: usize = grasp.fingers.iter().map(|f| f.joints.len()).sum();
        let fingers = grasp.fingers.len();
        assert_eq!(count_tag(&doc, "link", "polyline"), joints, "example {n}");
        assert_eq!(count(&doc, "link"), joints);
        assert_eq!(count_tag(&doc, "joint", "circle"), joints);
        assert_eq!(count_tag(&doc, "force-arrow", "polygon"), fingers);
        assert_eq!(count(&doc, "force-arrow"), fingers);
        assert_eq!(count(&doc, "object-surface"), fingers);
        assert_eq!(count(&doc, "tip"), fingers);
        assert_eq!(count(&doc, "contact-frame"), 2 * fingers);
        assert_eq!(count(&doc, "gravity-arrow"), 1);
        assert_eq!(count(&doc, "stiffness-ellipse"), 1);
        assert!(count(&doc, "com") >= 1);
        assert_eq!(count(&doc, "title"), 1);
        let unstable_drawn = count(&doc, "unstable-direction") + count(&doc, "unstable-rotation");
        let unstable_eigen = analysis.eigenvalues.iter().any(|v| *v <= 0.0);
        assert_eq!(unstable_drawn > 0, unstable_eigen, "example {n}");
    }
}

#[test]
fn legend_shows_a_force_scale_and_the_verdict() {
    let grasp = yamada_example(4, 0.5).unwrap();
    let analysis = analyse(&grasp, &Options::default()).unwrap();
    let svg = draw::grasp_svg(&grasp, Some(&analysis), &DrawOptions::default()).unwrap();
    let doc = parse(&svg);
    let texts = |class: &str| -> Vec<String> {
        doc.descendants()
            .filter(|n| n.tag_name().name() == "text" && n.attribute("class") == Some(class))
            .filter_map(|n| n.text())
            .map(|t| t.trim().to_string())
            .collect()
    };
    let legend = texts("legend");
    assert!(
        legend
            .iter()
            .any(|t| t.contains("contact force on object: 10 N")),
        "{legend:?}"
    );
    assert!(legend.iter().any(|t| t.contains("verdict: stable")));
    assert!(legend.iter().any(|t| t.contains("κ_o = 100 1/m")));
    // Labels name each force's magnitude: |Lfk f| = sqrt(10² + 2.45²) = 10.3 N.
    let labels = texts("label");
    assert_eq!(
        labels.iter().filter(|t| *t == "10.3 N").count(),
        2,
        "{labels:?}"
    );
}

#[test]
fn prismatic_and_n_joint_fingers_are_drawn() {
    let grasp = mixed_grasp();
    let svg = draw::grasp_svg(&grasp, None, &DrawOptions::default()).unwrap();
    let doc = parse(&svg);
    assert_eq!(count(&doc, "link"), 5);
    assert_eq!(count(&doc, "joint"), 5);
    // Prismatic joints are slider outlines (closed polylines), revolute ones circles.
    assert_eq!(count_tag(&doc, "joint", "polyline"), 2);
    assert_eq!(count_tag(&doc, "joint", "circle"), 3);
    assert_eq!(count(&doc, "force-arrow"), 2);
    assert_eq!(count(&doc, "tip-radius"), 1);
    // The name is escaped into a well-formed attribute.
    assert_eq!(
        doc.root_element().attribute("data-grasp"),
        Some("mixed <test> & grasp")
    );
}

#[test]
fn a_flat_object_surface_is_a_straight_line() {
    let mut grasp = yamada_example(1, 0.0).unwrap();
    grasp.fingers[0].contact.object_curvature = 0.0;
    let scene = Scene::new(&grasp);
    let s = &scene.fingers[0].object_surface;
    let (a, b) = (s[0], s[s.len() - 1]);
    let d = (b - a).normalize();
    for p in s {
        assert!(((p - a).perp(&d)).abs() < 1e-15);
    }
    // The curved one bulges by the sagitta of κ_o = 100 1/m.
    let c = &scene.fingers[1].object_surface;
    let (a, b) = (c[0], c[c.len() - 1]);
    let mid = c[c.len() / 2];
    let chord = (b - a).norm();
    let sagitta = ((mid - a).perp(&(b - a).normalize())).abs();
    let r = 1.0 / 100.0;
    let expected = r - (r * r - chord * chord / 4.0).sqrt();
    assert!(
        (sagitta - expected).abs() < 1e-12,
        "{sagitta} vs {expected}"
    );
}

#[test]
fn bad_requests_are_errors() {
    let grasp = yamada_example(1, 0.5).unwrap();
    let stiff = DrawOptions {
        stiffness: true,
        ..Default::default()
    };
    assert!(matches!(
        draw::grasp_svg(&grasp, None, &stiff),
        Err(GraspError::Invalid(_))
    ));
    let tiny = DrawOptions {
        width: 300,
        ..Default::default()
    };
    assert!(draw::grasp_svg(&grasp, None, &tiny).is_err());
    let scale = DrawOptions {
        force_scale: Some(-1.0),
        ..Default::default()
    };
    assert!(matches!(
        draw::grasp_svg(&grasp, None, &scale),
        Err(GraspError::OutOfRange { .. })
    ));
    let mut nan = grasp.clone();
    nan.fingers[1].joints[2].position = f64::NAN;
    assert!(matches!(
        draw::grasp_svg(&nan, None, &DrawOptions::default()),
        Err(GraspError::NonFinite { .. })
    ));
    let mut nan_force = grasp;
    nan_force.fingers[0].contact.force.y = f64::INFINITY;
    let err = draw::grasp_svg(&nan_force, None, &DrawOptions::default()).unwrap_err();
    assert!(err.to_string().contains("finger[0].contact.force"), "{err}");
}

/// Pixels of the dark neutral colour the mechanism is drawn in.
fn dark_neutral(p: tiny_skia::PremultipliedColorU8) -> bool {
    let (r, g, b) = (p.red() as i32, p.green() as i32, p.blue() as i32);
    p.alpha() > 200 && r.max(g).max(b) < 110 && (r - g).abs() < 16 && (g - b).abs() < 16
}

/// The bounding box of the links, joints and round fingertips, from the model alone.
fn model_box(grasp: &Grasp) -> draw::Bounds {
    let mut model = draw::Bounds::empty();
    for f in &grasp.fingers {
        model.add(&f.base.translation());
        let mut last = f.base;
        f.for_each_link_frame(|_, frame| {
            model.add(&frame.translation());
            last = *frame;
        });
        if let Fingertip::Round { offset, radius, .. } = f.tip {
            let c = (last * offset).translation();
            model.add(&(c + nalgebra::Vector2::repeat(radius)));
            model.add(&(c - nalgebra::Vector2::repeat(radius)));
        } else {
            model.add(&f.contact_frame().translation());
        }
    }
    model
}

#[test]
fn rendering_is_not_blank_and_puts_the_mechanism_at_its_coordinates() {
    for grasp in [yamada_example(3, 0.3).unwrap(), mixed_grasp()] {
        let options = DrawOptions {
            labels: false,
            ..Default::default()
        };
        let svg = draw::grasp_svg(&grasp, None, &options).unwrap();
        let doc = parse(&svg);
        let area = numbers(&doc, "data-plot-area"); // left top right bottom (px)
        let ext = numbers(&doc, "data-extent"); // x0 x1 y0 y1 (m)
        let pixmap = render(&svg);
        assert_eq!(
            (pixmap.width(), pixmap.height()),
            (options.width, options.height)
        );
        let inked = pixmap
            .pixels()
            .iter()
            .filter(|p| p.red() < 250 || p.green() < 250 || p.blue() < 250)
            .count();
        assert!(
            inked > 5_000,
            "{} has only {inked} non-white pixels",
            grasp.name
        );
        // Equal scales on both axes.
        let sx = (area[2] - area[0]) / (ext[1] - ext[0]);
        let sy = (area[3] - area[1]) / (ext[3] - ext[2]);
        assert!((sx / sy - 1.0).abs() < 0.01, "{sx} vs {sy}");
        // The scene's mechanism box contains the model's box (plus palm and hatching).
        let model = model_box(&grasp);
        let drawn = Scene::new(&grasp).mechanism_bounds();
        assert!(drawn.min.x <= model.min.x + 1e-12 && drawn.min.y <= model.min.y + 1e-12);
        assert!(drawn.max.x >= model.max.x - 1e-12 && drawn.max.y >= model.max.y - 1e-12);
        // The dark pixels inside the plot area (away from its axis lines) span it.
        let to_px = |x: f64, y: f64| (area[0] + (x - ext[0]) * sx, area[3] - (y - ext[2]) * sy);
        let (mut lo, mut hi) = ((f64::MAX, f64::MAX), (f64::MIN, f64::MIN));
        let w = pixmap.width() as usize;
        for (i, p) in pixmap.pixels().iter().enumerate() {
            let (x, y) = ((i % w) as f64, (i / w) as f64);
            let inside =
                x > area[0] + 3.0 && x < area[2] - 3.0 && y > area[1] + 3.0 && y < area[3] - 3.0;
            if inside && dark_neutral(*p) {
                lo = (lo.0.min(x), lo.1.min(y));
                hi = (hi.0.max(x), hi.1.max(y));
            }
        }
        let (a, b) = (
            to_px(drawn.min.x, drawn.max.y),
            to_px(drawn.max.x, drawn.min.y),
        );
        // Joint circles, base triangles and line widths stick out by a few pixels.
        let tol = 10.0;
        for (got, want) in [(lo.0, a.0), (lo.1, a.1), (hi.0, b.0), (hi.1, b.1)] {
            assert!(
                (got - want).abs() <= tol,
                "{}: drawn edge at {got} px, expected {want} px",
                grasp.name
            );
        }
        // Auto-scaled: the mechanism fills most of the plot in one direction.
        let fill_x = (b.0 - a.0) / (area[2] - area[0]);
        let fill_y = (b.1 - a.1) / (area[3] - area[1]);
        assert!(fill_x.max(fill_y) > 0.6, "{fill_x} {fill_y}");
    }
}

fn example_sweep(n: u8) -> SweepPlot {
    let masses: Vec<f64> = (0..=40).map(|i| i as f64 / 40.0).collect();
    draw::sweep(
        format!("Example {n}"),
        "m_o",
        "kg",
        masses,
        |m| yamada_example(n, m),
        &Options::default(),
    )
    .unwrap()
}

/// m_o where λ1 of Example 3 crosses zero, by bisection on the analysis itself.
fn example3_boundary() -> f64 {
    let lambda = |m: f64| {
        analyse(&yamada_example(3, m).unwrap(), &Options::default())
            .unwrap()
            .eigenvalues[0]
    };
    let (mut a, mut b) = (0.5, 1.0);
    assert!(lambda(a) > 0.0 && lambda(b) < 0.0);
    for _ in 0..50 {
        let c = 0.5 * (a + b);
        if lambda(c) > 0.0 {
            a = c;
        } else {
            b = c;
        }
    }
    0.5 * (a + b)
}

#[test]
fn sweep_plot_has_a_panel_per_quantity_and_marks_the_boundary() {
    let plot = example_sweep(3);
    // 2 fingers × (force, torques, condition) + 3 eigenvalues.
    assert_eq!(plot.panels.len(), 9);
    let svg = draw::sweep_svg(&plot).unwrap();
    let doc = parse(&svg);
    assert_eq!(count(&doc, "panel-title"), 9);
    // One polyline per curve: 2 forces + 3 torques + 1 condition per finger, 3 eigenvalues.
    assert_eq!(count_tag(&doc, "series", "polyline"), 2 * (2 + 3 + 1) + 3);
    // A zero line wherever zero is in range: the forces, torques and λ1 cross or
    // approach it; the finger conditions, λ2 and λ3 stay far above and say so.
    let zero_lines = count(&doc, "zero-line");
    assert!((5..9).contains(&zero_lines), "{zero_lines}");
    let titles: Vec<&str> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("panel-title"))
        .filter_map(|n| n.text())
        .collect();
    let positive = titles
        .iter()
        .filter(|t| t.contains("> 0 throughout"))
        .count();
    assert_eq!(positive + zero_lines, 9, "{titles:?}");
    assert_eq!(count(&doc, "unstable-range"), 9);
    assert!(count(&doc, "stability-boundary") >= 9);
    let boundaries = numbers(&doc, "data-boundaries");
    assert_eq!(boundaries.len(), 1);
    // Linear interpolation between samples 0.025 kg apart.
    let exact = example3_boundary();
    assert!(
        (boundaries[0] - exact).abs() < 2e-3,
        "{} vs {exact}",
        boundaries[0]
    );
    assert!(
        (exact - 0.93).abs() < 0.01,
        "theory notes: near 0.93 kg, got {exact}"
    );
    let pixmap = render(&svg);
    let inked = pixmap.pixels().iter().filter(|p| p.red() < 200).count();
    assert!(inked > 10_000, "{inked}");
}

#[test]
fn a_stable_sweep_has_no_boundary() {
    let plot = example_sweep(2);
    let svg = draw::sweep_svg(&plot).unwrap();
    let doc = parse(&svg);
    assert_eq!(count(&doc, "stability-boundary"), 0);
    assert_eq!(count(&doc, "unstable-range"), 0);
    assert!(numbers(&doc, "data-boundaries").is_empty());
}

#[test]
fn failed_samples_break_the_curve() {
    let mut plot = SweepPlot::new("gaps", "f", "N", vec![0.0, 1.0, 2.0, 3.0, 4.0]);
    plot.panels.push(SweepPanel {
        title: "λ".into(),
        unit: "N/m".into(),
        series: vec![SweepSeries {
            name: "λ".into(),
            values: vec![-1.0, 1.0, f64::NAN, 3.0, 4.0],
        }],
        stability: true,
    });
    plot.stable = vec![Some(false), Some(true), None, Some(true), Some(true)];
    let svg = draw::sweep_svg(&plot).unwrap();
    let doc = parse(&svg);
    assert_eq!(count(&doc, "series"), 2);
    // Crossing from -1 to 1 between 0 and 1: at 0.5.
    assert_eq!(numbers(&doc, "data-boundaries"), vec![0.5]);
}

#[test]
fn inconsistent_sweeps_are_errors() {
    let mut plot = SweepPlot::new("bad", "f", "N", vec![0.0, 1.0]);
    assert!(draw::sweep_svg(&plot).is_err()); // no panels
    plot.panels.push(SweepPanel {
        title: "x".into(),
        unit: "N".into(),
        series: vec![SweepSeries {
            name: "x".into(),
            values: vec![1.0],
        }],
        stability: false,
    });
    let err = draw::sweep_svg(&plot).unwrap_err();
    assert!(
        err.to_string()
            .contains("series 'x' has 1 values for 2 samples"),
        "{err}"
    );
    plot.panels[0].series[0].values.push(2.0);
    plot.values[1] = f64::NAN;
    assert!(matches!(
        draw::sweep_svg(&plot),
        Err(GraspError::NonFinite { .. })
    ));
    let names = ["a".to_string()];
    assert!(SweepPlot::from_analyses("t", "m", "kg", vec![0.0], &names, &[None]).is_err());
}

#[test]
fn sweeps_of_n_joint_fingers_show_every_torque_and_tangent_eigenvalue() {
    // Example 4 with a zero-offset extra revolute joint at finger 1's base: the same
    // geometry and equilibrium, but a redundant four-joint finger.
    let build = |m: f64| {
        let mut g = yamada_example(4, m)?;
        let extra = Joint::new(JointKind::Revolute, Pose::identity(), 0.0);
        g.fingers[0].joints.insert(0, extra);
        g.fingers[0].stiffness = nalgebra::DMatrix::identity(4, 4);
        Ok(g)
    };
    let masses = vec![0.0, 0.25, 0.5];
    let plot = draw::sweep("redundant", "m_o", "kg", masses, build, &Options::default()).unwrap();
    let torques = &plot.panels[1];
    assert_eq!(torques.series.len(), 4);
    let condition = &plot.panels[2];
    assert!(condition.title.contains("tangent"), "{}", condition.title);
    // 4 joints + 1 rolling parameter − 3 closure equations = 2 tangent directions.
    let names: Vec<&str> = condition.series.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["μ1", "μ2"]);
    assert!(condition
        .series
        .iter()
        .all(|s| s.values.iter().all(|v| v.is_finite())));
    let svg = draw::sweep_svg(&plot).unwrap();
    let doc = parse(&svg);
    assert_eq!(count(&doc, "panel-title"), plot.panels.len());
}

#[test]
fn an_object_with_a_shape_is_drawn_by_its_outline() {
    use graspstab_core::shape::Shape;
    let mut grasp = yamada_example(1, 0.5).unwrap();
    let bean = [
        [0.02, 0.0],
        [0.022, 0.012],
        [0.015, 0.02],
        [0.0, 0.022],
        [-0.015, 0.018],
        [-0.02, 0.0],
        [-0.015, -0.018],
        [0.0, -0.022],
        [0.015, -0.02],
        [0.022, -0.012],
    ];
    let shape = Shape::spline(&bean).unwrap();
    grasp.object.shape = Some(shape.clone());
    let scene = Scene::new(&grasp);
    assert!(scene.outline.len() >= 700);
    let back = grasp.object.pose.inverse();
    for p in &scene.outline {
        let d = shape.signed_distance(&back.transform_point(p));
        assert!(d.abs() < 1e-15, "outline point {d:e} off the shape");
    }
    let b = scene.bounds();
    assert!(b.max.y >= grasp.object.pose.translation().y + 0.022 - 1e-6);
    let analysis = analyse(&grasp, &Options::default()).unwrap();
    let svg = draw::grasp_svg(&grasp, Some(&analysis), &DrawOptions::default()).unwrap();
    let doc = parse(&svg);
    assert_eq!(count_tag(&doc, "object-outline", "polyline"), 1);
    assert_eq!(count_tag(&doc, "object-fill", "polygon"), 1);
    let pixmap = render(&svg);
    if let Ok(path) = std::env::var("GRASPSTAB_DRAW_PNG") {
        pixmap.save_png(path).unwrap();
    }
}
