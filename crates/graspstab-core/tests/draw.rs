//! Grasp pictures and sweep plots: valid SVG, the expected tagged elements, and PNG
//! renderings (resvg) that are not blank and put the grasp where its coordinates say.
#![cfg(feature = "draw")]

use graspstab_core::draw::{self, DrawOptions, Scene, SweepPanel, SweepPlot, SweepSeries};
use graspstab_core::examples::yamada_example;
use graspstab_core::model::*;
use graspstab_core::se2::Pose;
use graspstab_core::{analyse, GraspError, Options};

#[path = "support/svg_doc.rs"]
mod svg_doc;
use svg_doc::{numbers, parse, render};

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
fn dark_neutral(p: resvg::tiny_skia::PremultipliedColorU8) -> bool {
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

fn text_of<'a>(doc: &'a roxmltree::Document, class: &str) -> Vec<&'a str> {
    doc.descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .filter_map(|n| n.text())
        .collect()
}

#[test]
fn samples_that_were_not_evaluated_are_hatched_and_the_legend_says_why() {
    let values = vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let mut plot = SweepPlot::new("gaps", "f", "N", values).with_failures(vec![
        None,
        Some("finger 'left': the finger Jacobian (eq 14) is singular".into()),
        Some("finger 'left': the finger Jacobian (eq 14) is singular".into()),
        None,
        None,
        None,
    ]);
    plot.panels.push(SweepPanel {
        title: "λ".into(),
        unit: "N/m".into(),
        series: vec![SweepSeries {
            name: "λ".into(),
            values: vec![1.0, f64::NAN, f64::NAN, 3.0, 2.0, -1.0],
        }],
        stability: true,
    });
    plot.stable = vec![Some(true), None, None, Some(true), Some(true), Some(false)];
    let svg = draw::sweep_svg(&plot).unwrap();
    let doc = parse(&svg);
    // One grey band from half-way 0..1 to half-way 2..3, hatched.
    assert_eq!(count(&doc, "invalid-range"), 1);
    let band: Vec<f64> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("invalid-range"))
        .flat_map(|n| [n.attribute("x"), n.attribute("width")])
        .map(|v| v.unwrap().parse::<f64>().unwrap())
        .collect();
    let hatch = count(&doc, "invalid-hatch");
    assert!(hatch >= 5, "{hatch} hatch lines");
    // The unstable shading starts at the boundary between 4 and 5 (λ: 2 → −1), right of
    // the band, and does not cover it.
    let unstable_x: Vec<f64> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("unstable-range"))
        .map(|n| n.attribute("x").unwrap().parse::<f64>().unwrap())
        .collect();
    assert_eq!(unstable_x.len(), 1);
    assert!(unstable_x[0] > band[0] + band[1], "{unstable_x:?} {band:?}");
    let legend = text_of(&doc, "invalid-legend").join(" ");
    assert!(
        legend.contains("not evaluated at 2 of 6 points"),
        "{legend}"
    );
    assert!(legend.contains("f = 1"), "{legend}");
    assert!(legend.contains("Jacobian (eq 14) is singular"), "{legend}");
    // Rendered, the band is grey where the old picture was white.
    let pixmap = render(&svg);
    let grey = pixmap
        .pixels()
        .iter()
        .filter(|p| p.red() == p.blue() && (200..240).contains(&p.red()))
        .count();
    assert!(grey > 5_000, "{grey} grey pixels");
}

#[test]
fn a_stable_sweep_with_gaps_is_stable_only_where_evaluated() {
    let mut plot = SweepPlot::new("gaps", "f", "N", vec![0.0, 1.0, 2.0]);
    plot.panels.push(SweepPanel {
        title: "λ".into(),
        unit: "N/m".into(),
        series: vec![SweepSeries {
            name: "λ".into(),
            values: vec![1.0, f64::NAN, 3.0],
        }],
        stability: true,
    });
    plot.stable = vec![Some(true), None, Some(true)];
    let doc_svg = draw::sweep_svg(&plot).unwrap();
    let doc = parse(&doc_svg);
    let subtitle = text_of(&doc, "subtitle").join(" ").trim().to_string();
    assert_eq!(subtitle, "stable wherever evaluated");
    assert_eq!(count(&doc, "invalid-range"), 1);
    // The two isolated samples are dots: a line needs two points.
    assert_eq!(count(&doc, "series-marker"), 2);
}

#[test]
fn a_one_sample_plot_shows_its_values_as_markers() {
    let plot = draw::sweep(
        "one",
        "m_o",
        "kg",
        vec![0.5],
        |m| yamada_example(1, m),
        &Options::default(),
    )
    .unwrap();
    let svg = draw::sweep_svg(&plot).unwrap();
    let doc = parse(&svg);
    // Per finger f_x, f_y, three torques, one condition; three eigenvalues.
    assert_eq!(count(&doc, "series-marker"), 2 * (2 + 3 + 1) + 3);
}

#[test]
fn a_sweep_keeps_why_a_sample_failed() {
    let plot = draw::sweep(
        "curvature",
        "κ_o",
        "1/m",
        vec![-300.0, 100.0],
        |c| {
            let mut g = yamada_example(1, 0.5)?;
            g.fingers[0].contact.object_curvature = c;
            Ok(g)
        },
        &Options::default(),
    )
    .unwrap();
    assert_eq!(plot.stable, vec![None, Some(false)]);
    let reason = plot.failures[0].as_deref().unwrap();
    assert!(reason.contains("curvature"), "{reason}");
    assert!(plot.failures[1].is_none());
}

/// An axis-aligned box: left, top, right, bottom (SVG user units).
type Box2 = [f64; 4];

fn attr(n: &roxmltree::Node, name: &str) -> f64 {
    n.attribute(name)
        .unwrap_or_else(|| panic!("{} has no {name}", n.tag_name().name()))
        .parse()
        .unwrap()
}

fn points_of(n: &roxmltree::Node) -> Vec<(f64, f64)> {
    n.attribute("points")
        .unwrap_or("")
        .split_whitespace()
        .filter_map(|p| p.split_once(','))
        .map(|(x, y)| (x.parse().unwrap(), y.parse().unwrap()))
        .collect()
}

/// The box a text element covers: DejaVu-like sans-serif glyphs are at most about 0.62 em
/// wide on average and 1.05 em tall with ascenders and descenders; `dy="0.5ex"` centres
/// it vertically on `y`. (Independent of the library's own estimate.)
fn text_extent(n: &roxmltree::Node) -> Box2 {
    let size = attr(n, "font-size");
    let chars = n.text().unwrap_or("").trim().chars().count() as f64;
    let w = 0.62 * size * chars;
    let (x, y) = (attr(n, "x"), attr(n, "y"));
    let left = match n.attribute("text-anchor") {
        Some("middle") => x - 0.5 * w,
        Some("end") => x - w,
        _ => x,
    };
    [left, y - 0.5 * size, left + w, y + 0.5 * size]
}

fn boxes_overlap(a: &Box2, b: &Box2) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// Whether segment p–q crosses the box (sampled every 0.5 units: independent of the
/// library's clipping).
fn segment_hits(p: (f64, f64), q: (f64, f64), b: &Box2) -> bool {
    let len = ((q.0 - p.0).powi(2) + (q.1 - p.1).powi(2)).sqrt();
    let n = (len / 0.5).ceil().max(1.0) as usize;
    (0..=n).any(|i| {
        let t = i as f64 / n as f64;
        let (x, y) = (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1));
        x > b[0] && x < b[2] && y > b[1] && y < b[3]
    })
}

/// What the picture draws that a label must not cover, with its class.
fn drawn_shapes<'a>(doc: &'a roxmltree::Document) -> Vec<(String, roxmltree::Node<'a, 'a>)> {
    const SOLID: [&str; 18] = [
        "link",
        "joint",
        "joint-fill",
        "tip",
        "tip-fill",
        "tip-radius",
        "force-arrow",
        "gravity-arrow",
        "contact-frame",
        "com",
        "object-surface",
        "palm",
        "base",
        "stiffness-ellipse",
        "eigen-direction",
        "unstable-direction",
        "unstable-rotation",
        "stiffness-inset",
    ];
    doc.descendants()
        .filter_map(|n| {
            let class = n.attribute("class")?;
            SOLID.contains(&class).then(|| (class.to_string(), n))
        })
        .collect()
}

fn shape_hits(n: &roxmltree::Node, b: &Box2) -> bool {
    match n.tag_name().name() {
        "circle" => {
            let (cx, cy, r) = (attr(n, "cx"), attr(n, "cy"), attr(n, "r"));
            let x = cx.clamp(b[0], b[2]);
            let y = cy.clamp(b[1], b[3]);
            (x - cx).powi(2) + (y - cy).powi(2) < r * r
        }
        "polyline" | "polygon" => {
            let mut pts = points_of(n);
            if n.tag_name().name() == "polygon" {
                if let Some(first) = pts.first().copied() {
                    pts.push(first);
                }
            }
            pts.windows(2).any(|w| segment_hits(w[0], w[1], b))
        }
        "line" => segment_hits(
            (attr(n, "x1"), attr(n, "y1")),
            (attr(n, "x2"), attr(n, "y2")),
            b,
        ),
        _ => false,
    }
}

/// Every pair of overlapping labels and every label on a drawn element, as messages.
fn label_collisions(svg: &str) -> Vec<String> {
    let doc = parse(svg);
    let labels: Vec<(String, Box2)> = doc
        .descendants()
        .filter(|n| {
            n.tag_name().name() == "text"
                && matches!(n.attribute("class"), Some("label") | Some("inset-caption"))
        })
        .map(|n| (n.text().unwrap_or("").trim().to_string(), text_extent(&n)))
        .collect();
    assert!(!labels.is_empty());
    let mut out = Vec::new();
    for (i, (a, ba)) in labels.iter().enumerate() {
        for (b, bb) in &labels[i + 1..] {
            if boxes_overlap(ba, bb) {
                out.push(format!("label '{a}' overlaps label '{b}'"));
            }
        }
        for (class, n) in drawn_shapes(&doc) {
            if shape_hits(&n, ba) {
                out.push(format!("label '{a}' covers a {class}"));
            }
        }
    }
    out
}

#[test]
fn no_label_overlaps_another_label_or_a_drawn_element() {
    let mut cases: Vec<(String, Grasp)> = (1..=6)
        .map(|n| (format!("example {n}"), yamada_example(n, 0.4).unwrap()))
        .collect();
    cases.push(("mixed".into(), mixed_grasp()));
    for (name, grasp) in cases {
        let analysis = analyse(&grasp, &Options::default()).ok();
        for (stiffness, font_size) in [(false, 16), (true, 16), (true, 22)] {
            let options = DrawOptions {
                stiffness: stiffness && analysis.is_some(),
                font_size,
                ..Default::default()
            };
            let svg = draw::grasp_svg(&grasp, analysis.as_ref(), &options).unwrap();
            let found = label_collisions(&svg);
            assert!(
                found.is_empty(),
                "{name} (stiffness {stiffness}, {font_size} px):\n{}",
                found.join("\n")
            );
        }
    }
}

#[test]
fn every_round_tip_has_its_radius_labelled() {
    for n in 1..=6 {
        let grasp = yamada_example(n, 0.4).unwrap();
        let svg = draw::grasp_svg(&grasp, None, &DrawOptions::default()).unwrap();
        let doc = parse(&svg);
        let radii = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("label"))
            .filter(|n| n.text().is_some_and(|t| t.trim().starts_with("r = ")))
            .count();
        assert_eq!(radii, grasp.fingers.len(), "example {n}");
    }
}

#[test]
fn the_stiffness_ellipse_covers_neither_the_centre_of_mass_nor_gravity() {
    for n in 1..=6 {
        let grasp = yamada_example(n, 0.4).unwrap();
        let analysis = analyse(&grasp, &Options::default()).unwrap();
        let options = DrawOptions {
            stiffness: true,
            ..Default::default()
        };
        let svg = draw::grasp_svg(&grasp, Some(&analysis), &options).unwrap();
        let doc = parse(&svg);
        let bbox = |class: &str| -> Box2 {
            let boxes: Vec<Box2> = doc
                .descendants()
                .filter(|n| n.attribute("class") == Some(class))
                .map(|n| element_box(&n))
                .collect();
            assert!(!boxes.is_empty(), "no {class}");
            boxes.iter().fold(boxes[0], |b, e| {
                [
                    b[0].min(e[0]),
                    b[1].min(e[1]),
                    b[2].max(e[2]),
                    b[3].max(e[3]),
                ]
            })
        };
        let ellipse = bbox("stiffness-ellipse");
        for other in ["com", "gravity-arrow"] {
            assert!(
                !boxes_overlap(&ellipse, &bbox(other)),
                "example {n}: the ellipse {ellipse:?} is on the {other} {:?}",
                bbox(other)
            );
        }
    }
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

/// Example 1 with a 8 mm object and 1 mm fingertips (bases at ±5 mm): the fingers reach
/// ten times further than the object is wide.
fn small_object_grasp() -> Grasp {
    let mut grasp = yamada_example(1, 0.5).unwrap();
    for f in &mut grasp.fingers {
        let x = f.base.translation().x.signum() * 0.005;
        f.base = Pose::new(x, 0.0, f.base.angle());
        if let Fingertip::Round { radius, .. } = &mut f.tip {
            *radius = 0.001;
        }
        f.contact.object_curvature = 250.0;
    }
    grasp.name = "small object".into();
    grasp
}

/// The box of an element's points (polyline, polygon) or circle.
fn element_box(n: &roxmltree::Node) -> Box2 {
    let pts: Vec<(f64, f64)> = match n.tag_name().name() {
        "circle" => {
            let (cx, cy, r) = (attr(n, "cx"), attr(n, "cy"), attr(n, "r"));
            vec![(cx - r, cy - r), (cx + r, cy + r)]
        }
        "text" => {
            let b = text_extent(n);
            vec![(b[0], b[1]), (b[2], b[3])]
        }
        _ => points_of(n),
    };
    pts.iter().fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| [b[0].min(p.0), b[1].min(p.1), b[2].max(p.0), b[3].max(p.1)],
    )
}

fn inside_box(inner: &Box2, outer: &Box2) -> bool {
    inner[0] >= outer[0] - 0.5
        && inner[1] >= outer[1] - 0.5
        && inner[2] <= outer[2] + 0.5
        && inner[3] <= outer[3] + 0.5
}

#[test]
fn a_small_object_gets_a_zoom_inset_that_holds_its_contacts_and_labels() {
    let grasp = small_object_grasp();
    let analysis = analyse(&grasp, &Options::default()).unwrap();
    // Drawn by default at 16 px; at 22 px the labels' room leaves less than 2 times.
    for (stiffness, font_size, zoom) in [
        (false, 16, draw::Zoom::Auto),
        (true, 16, draw::Zoom::Auto),
        (false, 22, draw::Zoom::On),
    ] {
        let options = DrawOptions {
            stiffness,
            font_size,
            zoom,
            ..Default::default()
        };
        let svg = draw::grasp_svg(&grasp, Some(&analysis), &options).unwrap();
        let doc = parse(&svg);
        let case = format!("stiffness {stiffness}, {font_size} px");
        // One inset, one marked region in the overview, the clip rectangle at the inset.
        let frames: Vec<_> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("zoom-inset"))
            .collect();
        assert_eq!(frames.len(), 1, "{case}");
        assert!(count(&doc, "zoom-region") >= 4, "{case}"); // dashes of the marked box
        let inset = element_box(&frames[0]);
        let clip = doc
            .descendants()
            .find(|n| {
                n.tag_name().name() == "rect"
                    && n.parent().and_then(|p| p.attribute("id")) == Some("zoom-clip")
            })
            .expect("the zoom clip rectangle");
        let clip_box = [
            attr(&clip, "x"),
            attr(&clip, "y"),
            attr(&clip, "x") + attr(&clip, "width"),
            attr(&clip, "y") + attr(&clip, "height"),
        ];
        for i in 0..4 {
            assert!(
                (clip_box[i] - inset[i]).abs() < 1.0,
                "{case}: clip {clip_box:?} vs inset {inset:?}"
            );
        }
        // Every zoomed element is clipped to the inset; the contacts, frames, forces,
        // object surfaces, centre of mass and gravity lie inside it without the clip.
        let fingers = grasp.fingers.len();
        let zoomed: Vec<_> = doc
            .descendants()
            .filter(|n| {
                n.attribute("class").is_some_and(|c| {
                    c.starts_with("zoom-")
                        && !matches!(
                            c,
                            "zoom-inset"
                                | "zoom-inset-fill"
                                | "zoom-region"
                                | "zoom-caption"
                                | "zoom-scale-bar"
                        )
                })
            })
            .collect();
        assert!(zoomed.len() > 20, "{case}");
        for n in &zoomed {
            assert_eq!(n.attribute("clip-path"), Some("url(#zoom-clip)"), "{case}");
        }
        assert_eq!(count(&doc, "zoom-force-arrow"), fingers);
        assert_eq!(count(&doc, "zoom-contact-frame"), 2 * fingers);
        assert_eq!(count(&doc, "zoom-object-surface"), fingers);
        for n in zoomed.iter().filter(|n| {
            matches!(
                n.attribute("class"),
                Some(
                    "zoom-force-arrow"
                        | "zoom-contact-frame"
                        | "zoom-object-surface"
                        | "zoom-com"
                        | "zoom-gravity-arrow"
                )
            )
        }) {
            let b = element_box(n);
            assert!(
                inside_box(&b, &inset),
                "{case}: {:?} {b:?} outside the inset {inset:?}",
                n.attribute("class")
            );
        }
        // The labels of the contacts are in the inset, once each; finger names stay out.
        let labels: Vec<(String, Box2)> = doc
            .descendants()
            .filter(|n| {
                n.tag_name().name() == "text"
                    && matches!(n.attribute("class"), Some("label" | "zoom-caption"))
            })
            .map(|n| (n.text().unwrap_or("").trim().to_string(), text_extent(&n)))
            .collect();
        let in_inset: Vec<&(String, Box2)> = labels
            .iter()
            .filter(|(_, b)| boxes_overlap(b, &inset))
            .collect();
        for (text, b) in &in_inset {
            assert!(
                inside_box(b, &inset),
                "{case}: label '{text}' {b:?} leaves the inset {inset:?}"
            );
        }
        let count_text = |t: &str| in_inset.iter().filter(|(s, _)| s == t).count();
        assert_eq!(count_text("10.3 N"), fingers, "{case}: {in_inset:?}");
        assert_eq!(count_text("r = 1 mm"), fingers, "{case}");
        assert_eq!(
            labels.iter().filter(|(s, _)| s == "10.3 N").count(),
            fingers,
            "{case}"
        );
        for f in &grasp.fingers {
            assert!(
                labels
                    .iter()
                    .any(|(s, b)| s == &f.name && !boxes_overlap(b, &inset)),
                "{case}"
            );
        }
        // No label in the inset overlaps another or covers a zoomed element.
        let zoom_solid: Vec<_> = zoomed
            .iter()
            .filter(|n| {
                let class = n.attribute("class").unwrap();
                !matches!(class, "zoom-object-fill" | "zoom-palm-hatch")
            })
            .collect();
        let scale_bar: Vec<_> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("zoom-scale-bar"))
            .collect();
        for (i, (a, ba)) in in_inset.iter().enumerate() {
            for (b, bb) in &in_inset[i + 1..] {
                assert!(
                    !boxes_overlap(ba, bb),
                    "{case}: label '{a}' overlaps label '{b}'"
                );
            }
            for n in zoom_solid.iter().copied().chain(scale_bar.iter()) {
                assert!(
                    !shape_hits(n, ba),
                    "{case}: label '{a}' covers a {:?}",
                    n.attribute("class")
                );
            }
        }
        // The scale bar and the caption give the magnification: at least the automatic 2.
        let bar = element_box(&scale_bar[0]);
        let bar_text = labels
            .iter()
            .find(|(s, _)| s.ends_with(" mm") && !s.starts_with("r = "))
            .expect("scale bar text");
        let metres: f64 = bar_text.0.trim_end_matches(" mm").parse::<f64>().unwrap() * 1e-3;
        let zoom_scale = (bar[2] - bar[0]) / metres;
        let area = numbers(&doc, "data-plot-area");
        let ext = numbers(&doc, "data-extent");
        // data-plot-area is in display pixels, the elements in the viewBox's units.
        let root = doc.root_element();
        let view_w: f64 = root
            .attribute("viewBox")
            .unwrap()
            .split_whitespace()
            .nth(2)
            .unwrap()
            .parse()
            .unwrap();
        let k = view_w / attr(&root, "width");
        let overview_scale = k * (area[2] - area[0]) / (ext[1] - ext[0]);
        let magnification = zoom_scale / overview_scale;
        assert!(
            magnification >= if zoom == draw::Zoom::Auto { 2.0 } else { 1.2 },
            "{case}: {magnification}"
        );
        let caption = labels
            .iter()
            .find(|(s, _)| s.starts_with("zoom ×"))
            .expect("caption");
        let said: f64 = caption.0.trim_start_matches("zoom ×").parse().unwrap();
        assert!(
            (said - magnification).abs() < 0.06,
            "{case}: caption {said} vs {magnification}"
        );
        if stiffness {
            let s = doc
                .descendants()
                .find(|n| n.attribute("class") == Some("stiffness-inset"))
                .unwrap();
            assert!(
                !boxes_overlap(&element_box(&s), &inset),
                "{case}: the stiffness inset is on the zoom"
            );
        }
        // resvg renders the clipped picture.
        assert!(render(&svg).pixels().iter().any(|p| p.red() < 250));
    }
}

#[test]
fn the_zoom_option_turns_the_inset_on_and_off() {
    let small = small_object_grasp();
    let off = DrawOptions {
        zoom: draw::Zoom::Off,
        ..Default::default()
    };
    let svg = draw::grasp_svg(&small, None, &off).unwrap();
    assert_eq!(count(&parse(&svg), "zoom-inset"), 0);
    assert!(!svg.contains("zoom-clip"));
    // Example 1's object spans 40 % of the picture: the inset would not magnify it 2 times.
    let example1 = yamada_example(1, 0.5).unwrap();
    let auto = draw::grasp_svg(&example1, None, &DrawOptions::default()).unwrap();
    assert_eq!(count(&parse(&auto), "zoom-inset"), 0);
    let on = DrawOptions {
        zoom: draw::Zoom::On,
        ..Default::default()
    };
    let svg = draw::grasp_svg(&example1, None, &on).unwrap();
    let doc = parse(&svg);
    assert_eq!(count(&doc, "zoom-inset"), 1);
    assert_eq!(count(&doc, "zoom-force-arrow"), 2);
    assert_eq!("on".parse::<draw::Zoom>(), Ok(draw::Zoom::On));
    assert!("big"
        .parse::<draw::Zoom>()
        .unwrap_err()
        .contains("auto, on or off"));
}

/// The box of every drawn element (text by [`text_extent`]), with its class.
fn all_element_boxes(doc: &roxmltree::Document) -> Vec<(String, Box2)> {
    doc.descendants()
        .filter(|n| {
            matches!(
                n.tag_name().name(),
                "polyline" | "polygon" | "circle" | "text"
            )
        })
        .filter_map(|n| {
            let class = n.attribute("class")?.to_string();
            let mut b = element_box(&n);
            // plotters writes the y axis's description turned by a quarter turn.
            if n.attribute("transform")
                .is_some_and(|t| t.starts_with("rotate("))
            {
                let (x, y) = (attr(&n, "x"), attr(&n, "y"));
                let (hw, hh) = ((b[2] - b[0]) / 2.0, (b[3] - b[1]) / 2.0);
                b = [x - hh, y - hw, x + hh, y + hw];
            }
            b.iter().all(|v| v.is_finite()).then_some((class, b))
        })
        .collect()
}

/// The classes drawn inside the stiffness inset (its content, not what it may cover).
const STIFFNESS_CONTENT: [&str; 5] = [
    "stiffness-ellipse",
    "eigen-direction",
    "unstable-direction",
    "unstable-rotation",
    "inset-origin",
];

/// Whether two segments cross (or touch).
fn segments_cross(p: (f64, f64), q: (f64, f64), r: (f64, f64), s: (f64, f64)) -> bool {
    let orient = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
        (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
    };
    let (d1, d2) = (orient(r, s, p), orient(r, s, q));
    let (d3, d4) = (orient(p, q, r), orient(p, q, s));
    if d1 == 0.0 && d2 == 0.0 {
        // On one line: whether their extents overlap.
        let apart = |a: f64, b: f64, c: f64, d: f64| a.max(b) < c.min(d) || c.max(d) < a.min(b);
        return !(apart(p.0, q.0, r.0, s.0) || apart(p.1, q.1, r.1, s.1));
    }
    d1 * d2 <= 0.0 && d3 * d4 <= 0.0
}

/// Everything wrong with the layout of a grasp picture, as messages: an element beyond
/// the canvas; two texts (labels, legend, title, zoom captions) on each other; a label or
/// a legend text on a drawn element; an inset on a drawn element of the overview or on a
/// label outside it; a gravity arrow on a force arrow along the same line; a slider
/// smaller than `min_slider` pixels.
fn layout_faults(svg: &str, min_slider: f64) -> Vec<String> {
    let doc = parse(svg);
    let root = doc.root_element();
    // The canvas in user units (the drawing is supersampled: its viewBox is larger
    // than its display size).
    let view: Vec<f64> = root
        .attribute("viewBox")
        .map(|v| v.split_whitespace().map(|x| x.parse().unwrap()).collect())
        .unwrap_or_else(|| vec![0.0, 0.0, attr(&root, "width"), attr(&root, "height")]);
    let (w, h) = (view[2], view[3]);
    let mut out = Vec::new();
    for (class, b) in all_element_boxes(&doc) {
        // The zoomed layers are clipped to the inset.
        let clipped = class.starts_with("zoom-")
            && !matches!(
                class.as_str(),
                "zoom-inset" | "zoom-caption" | "zoom-region"
            );
        if !clipped && (b[0] < -0.5 || b[1] < -0.5 || b[2] > w + 0.5 || b[3] > h + 0.5) {
            out.push(format!("a {class} {b:?} leaves the {w}×{h} canvas"));
        }
    }
    let texts: Vec<(String, String, Box2)> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .filter_map(|n| {
            let class = n.attribute("class")?;
            matches!(class, "label" | "legend" | "title" | "zoom-caption").then(|| {
                (
                    class.to_string(),
                    n.text().unwrap_or("").trim().to_string(),
                    text_extent(&n),
                )
            })
        })
        .collect();
    for (i, (ca, a, ba)) in texts.iter().enumerate() {
        for (cb, b, bb) in &texts[i + 1..] {
            if boxes_overlap(ba, bb) {
                out.push(format!("{ca} '{a}' overlaps {cb} '{b}'"));
            }
        }
    }
    let mut solid = drawn_shapes(&doc);
    // The legend's swatches, and the layers drawn again in the zoom inset.
    solid.extend(doc.descendants().filter_map(|n| {
        let class = n.attribute("class")?;
        let zoomed = class
            .strip_prefix("zoom-")
            .is_some_and(|c| drawn_shapes(&doc).iter().any(|(s, _)| s == c));
        ((class == "legend" && n.tag_name().name() != "text") || zoomed)
            .then(|| (class.to_string(), n))
    }));
    for (ct, t, bt) in &texts {
        for (class, n) in &solid {
            if shape_hits(n, bt) {
                out.push(format!("{ct} '{t}' covers a {class}"));
            }
        }
    }
    // The insets: on no drawn element of the overview, on no label outside them.
    for inset in ["stiffness-inset", "zoom-inset"] {
        let Some(frame) = doc
            .descendants()
            .find(|n| n.attribute("class") == Some(inset) && n.tag_name().name() == "polyline")
        else {
            continue;
        };
        let b = element_box(&frame);
        for (class, n) in &solid {
            let own = class.as_str() == inset
                || class.starts_with("zoom-")
                || (inset == "stiffness-inset" && STIFFNESS_CONTENT.contains(&class.as_str()));
            if !own && shape_hits(n, &b) {
                out.push(format!("the {inset} {b:?} covers a {class}"));
            }
        }
        for (ct, t, bt) in &texts {
            if boxes_overlap(bt, &b) && !inside_box(bt, &b) {
                out.push(format!("the {inset} {b:?} covers {ct} '{t}'"));
            }
        }
    }
    // Gravity beside, not on, a force arrow along the same line.
    let outlines = |class: &str| -> Vec<Vec<(f64, f64)>> {
        doc.descendants()
            .filter(|n| n.attribute("class") == Some(class))
            .map(|n| points_of(&n))
            .filter(|p| p.len() >= 4)
            .collect()
    };
    let direction = |p: &[(f64, f64)]| {
        // From the shaft's start to the tip (arrow outlines: start, …, tip at index 3).
        let start = (
            (p[0].0 + p[p.len() - 1].0) / 2.0,
            (p[0].1 + p[p.len() - 1].1) / 2.0,
        );
        (p[3].1 - start.1).atan2(p[3].0 - start.0)
    };
    for g in outlines("gravity-arrow") {
        for f in outlines("force-arrow") {
            let turn = (direction(&g) - direction(&f)).rem_euclid(std::f64::consts::PI);
            let parallel = turn.min(std::f64::consts::PI - turn) < 0.15;
            let edges = |p: &[(f64, f64)]| -> Vec<((f64, f64), (f64, f64))> {
                (0..p.len()).map(|i| (p[i], p[(i + 1) % p.len()])).collect()
            };
            let crossing = edges(&g).iter().any(|(p, q)| {
                edges(&f)
                    .iter()
                    .any(|(r, s)| segments_cross(*p, *q, *r, *s))
            });
            if parallel && crossing {
                out.push(format!(
                    "the gravity arrow lies on a force arrow: {g:?} on {f:?}"
                ));
            }
        }
    }
    for n in doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("joint") && n.tag_name().name() == "polyline")
    {
        let p = points_of(&n);
        if p.len() == 5 {
            let side =
                |a: (f64, f64), b: (f64, f64)| ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
            let small = side(p[0], p[1]).min(side(p[1], p[2]));
            if small < min_slider {
                out.push(format!("a prismatic joint is {small:.1} px across"));
            }
        }
    }
    out
}

/// Every grasp file of `examples/` (the constant-force files are another format).
#[cfg(feature = "toml")]
fn example_grasp_files() -> Vec<(String, graspstab_core::file::GraspFile)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter(|p| {
            !p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("constant-force-")
        })
        .collect();
    paths.sort();
    assert!(paths.len() >= 15, "{} example files", paths.len());
    paths
        .into_iter()
        .map(|p| {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            (name, graspstab_core::file::load(&p).unwrap())
        })
        .collect()
}

/// Every example at every font size from 8 to 24 px, with the stiffness inset (when the
/// grasp can be analysed) and without: nothing leaves the canvas, and no label, legend
/// text or inset is on another or on a drawn element (see [`layout_faults`]).
#[cfg(feature = "toml")]
#[test]
fn every_example_at_every_font_size_keeps_its_texts_and_insets_clear() {
    let files = example_grasp_files();
    let faults: Vec<String> = std::thread::scope(|s| {
        let jobs: Vec<_> = files
            .iter()
            .map(|(name, file)| {
                s.spawn(move || {
                    let analysis = file.analyse(&Options::default()).ok();
                    let mut out = Vec::new();
                    for font_size in 8..=24 {
                        for stiffness in [false, true] {
                            if stiffness && analysis.is_none() {
                                continue;
                            }
                            let options = DrawOptions {
                                stiffness,
                                font_size,
                                ..Default::default()
                            };
                            let svg =
                                draw::grasp_svg(&file.grasp, analysis.as_ref(), &options).unwrap();
                            // A slider at least as wide as a revolute joint's radius.
                            let min_slider = (0.45 * font_size as f64).max(4.0);
                            out.extend(layout_faults(&svg, min_slider).into_iter().map(|f| {
                                format!("{name} ({font_size} px, stiffness {stiffness}): {f}")
                            }));
                        }
                    }
                    out
                })
            })
            .collect();
        jobs.into_iter().flat_map(|j| j.join().unwrap()).collect()
    });
    assert!(
        faults.is_empty(),
        "{} faults:\n{}",
        faults.len(),
        faults.join("\n")
    );
}

/// The faults the layout test looks for are found: a legend line cut at the right edge,
/// overlapping texts, an inset on a link, gravity on a collinear force, a thin slider.
#[test]
fn the_layout_check_finds_what_it_looks_for() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="400" height="300">
<text class="legend" x="380" y="20" font-size="14">cut at the right edge</text>
<text class="label" x="10" y="100" font-size="14">one</text>
<text class="label" x="20" y="102" font-size="14">two</text>
<polyline class="link" points="150,150 250,150"/>
<polyline class="stiffness-inset" points="200,120 260,120 260,180 200,180 200,120"/>
<polygon class="force-arrow" points="50,200 100,200 100,196 110,202 100,208 100,204 50,204"/>
<polygon class="gravity-arrow" points="120,201 70,201 70,198 60,202 70,206 70,203 120,203"/>
<polyline class="joint" points="300,50 302,50 302,70 300,70 300,50"/>
</svg>"#;
    let faults = layout_faults(svg, 6.0);
    for want in [
        "a legend [380.0",
        "label 'one' overlaps label 'two'",
        "the stiffness-inset",
        "the gravity arrow lies on a force arrow",
        "a prismatic joint is 2.0 px across",
    ] {
        assert!(
            faults.iter().any(|f| f.contains(want)),
            "{want} not in {faults:#?}"
        );
    }
}

/// Where friction decides (a contact leaves its cone as the mass grows), the sweep has a
/// panel of the friction-cone margin whose zero crossing is the stability boundary.
#[test]
fn a_sweep_where_friction_decides_has_a_friction_margin_panel() {
    let masses: Vec<f64> = (0..=8).map(|i| 0.25 * i as f64).collect();
    let build = |m: f64| {
        let mut g = yamada_example(1, m)?;
        g.fingers[0].contact.friction = Some(0.3);
        Ok(g)
    };
    let plot = draw::sweep(
        "friction",
        "m_o",
        "kg",
        masses.clone(),
        build,
        &Options::default(),
    )
    .unwrap();
    let panel = plot
        .panels
        .iter()
        .find(|p| p.title.starts_with("friction-cone margin"))
        .expect("a friction panel");
    assert!(panel.stability);
    assert_eq!(panel.series.len(), 1, "only finger-1 gives μ");
    let margin = &panel.series[0].values;
    assert!(margin[0] > 0.0, "{margin:?}");
    assert!(margin[margin.len() - 1] < 0.0, "{margin:?}");
    // The verdict follows the margin's sign where the eigenvalues stay positive.
    for (i, m) in masses.iter().enumerate() {
        let a = analyse(&build(*m).unwrap(), &Options::default()).unwrap();
        let slips = a
            .reasons
            .iter()
            .any(|r| r.code() == "outside_friction_cone");
        assert_eq!(slips, margin[i] < 0.0, "m_o = {m}: margin {}", margin[i]);
    }
    let svg = draw::sweep_svg(&plot).unwrap();
    assert!(svg.contains("friction-cone margin"));
    assert!(svg.contains("class=\"stability-boundary\""));
    // Without μ, no such panel.
    let plain = draw::sweep(
        "t",
        "m_o",
        "kg",
        masses,
        |m| yamada_example(1, m),
        &Options::default(),
    )
    .unwrap();
    assert!(plain
        .panels
        .iter()
        .all(|p| !p.title.starts_with("friction")));
}
