//! The picture of a plan (`draw::PlanPicture`): valid SVG without NaN or infinity, one
//! map cell per grid point (or block, or raster cell), each cell the best of its
//! candidates, one legend entry per rejection reason that occurs with its count, a marker
//! per top grasp where its parameters are, the drawings of the top three, and for a
//! three-finger plan a histogram whose bins add up to the stable candidates.
#![cfg(all(feature = "plan", feature = "draw"))]

use std::f64::consts::PI;

use graspstab_core::draw::{MapCell, PlanLayout, PlanMap, PlanPicture, PlanPictureOptions};
use graspstab_core::examples::yamada_example;
use graspstab_core::model::{Finger, Grasp};
use graspstab_core::plan::{
    FingerSearch, ParamKind, PlanOptions, PlanResult, Planner, PositionSpan, Rejection,
    SamplingKind, SearchSpace, Span,
};
use graspstab_core::shape::Shape;
use graspstab_core::{GraspError, Pose};

#[path = "support/svg_doc.rs"]
mod svg_doc;
use svg_doc::{numbers, parse, render};

const DEG: f64 = PI / 180.0;

fn example_1(mass: f64) -> Grasp {
    let mut g = yamada_example(1, mass).unwrap();
    g.object.shape = Some(Shape::stadium(0.02, 0.01).unwrap());
    g
}

fn range(lo: f64, hi: f64) -> Span {
    Span::Range {
        lo: lo * DEG,
        hi: hi * DEG,
    }
}

fn finger(at: PositionSpan, tip: Option<Span>) -> Option<FingerSearch> {
    Some(FingerSearch { at, tip_angle: tip })
}

/// The fingers at the stadium's ends, θ_1 ∈ [0°, 90°] and θ_2 ∈ [−90°, 0°] searched.
fn tip_angle_space() -> SearchSpace {
    SearchSpace {
        fingers: vec![
            finger(
                PositionSpan::Angle(Span::Fixed(0.0)),
                Some(range(0.0, 90.0)),
            ),
            finger(
                PositionSpan::Angle(Span::Fixed(PI)),
                Some(range(-90.0, 0.0)),
            ),
        ],
        grip: Span::Fixed(10.0),
    }
}

/// Example 1's stadium with the fingers at its ends and both tip angles searched.
fn tip_angles(mass: f64, samples: usize, top: usize) -> (Planner, PlanResult) {
    let space = tip_angle_space();
    let options = PlanOptions {
        samples,
        top,
        refine_evaluations: 30,
        ..PlanOptions::default()
    };
    let planner = Planner::new(&example_1(mass), &space, options).unwrap();
    let result = planner.run();
    (planner, result)
}

fn svg_of(planner: &Planner, result: &PlanResult, options: &PlanPictureOptions) -> String {
    let picture = PlanPicture::new(planner, result, options).unwrap();
    let svg = picture.to_svg().unwrap();
    assert_no_non_finite(&svg);
    svg
}

/// No number in the SVG is NaN or infinite, in a text or an attribute: no token that
/// parses as a non-finite number ("NaN", "inf", "-infinity", ...).
fn assert_no_non_finite(svg: &str) {
    let separators = |c: char| c.is_whitespace() || "\"'<>=,;:()[]{}/".contains(c);
    for token in svg.split(separators).filter(|t| !t.is_empty()) {
        if let Ok(v) = token.parse::<f64>() {
            assert!(v.is_finite(), "{token} in the SVG");
        }
    }
}

fn count(doc: &roxmltree::Document, class: &str) -> usize {
    doc.descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .count()
}

fn texts(doc: &roxmltree::Document, class: &str) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

/// A map of a two-dimensional grid of `n` points per axis: one candidate per cell, its
/// metric or its reason (the last dimension, y, runs fastest).
fn assert_one_cell_per_grid_point(map: &PlanMap, result: &PlanResult, n: usize) {
    assert_eq!((map.x.cells(), map.y.cells()), (n, n));
    for i in 0..n * n {
        let cell = map.cell(i / n, i % n).unwrap();
        match result.rejections[i] {
            Some(r) => assert_eq!(cell, MapCell::Rejected(r)),
            None => assert_eq!(cell, MapCell::Value(result.metrics[i].margin)),
        }
    }
}

/// The centres of the top markers in display pixels (the SVG is drawn at twice the size).
fn marker_centres(doc: &roxmltree::Document) -> Vec<(f64, f64)> {
    doc.descendants()
        .filter(|n| n.attribute("class") == Some("top-marker"))
        .map(|n| {
            let at = |k: &str| n.attribute(k).unwrap().parse::<f64>().unwrap() / 2.0;
            (at("cx"), at("cy"))
        })
        .collect()
}

/// Exactly one legend row per rejection reason that occurs, saying its count, and none
/// for the others.
fn assert_reason_legend(doc: &roxmltree::Document, result: &PlanResult) {
    let legend = texts(doc, "legend");
    for reason in Rejection::ALL {
        let rows: Vec<&String> = legend
            .iter()
            .filter(|t| t.starts_with(&format!("{}:", reason.code())))
            .collect();
        let n = result.count(reason);
        if n > 0 {
            assert_eq!(rows, [&format!("{}: {n}", reason.code())], "{legend:?}");
        } else {
            assert!(rows.is_empty(), "{legend:?}");
        }
    }
    let rejected: Vec<String> = Rejection::ALL
        .iter()
        .filter(|r| result.count(**r) > 0)
        .map(|r| format!("{}:{}", r.code(), result.count(*r)))
        .collect();
    assert_eq!(
        doc.root_element().attribute("data-rejected"),
        Some(rejected.join(" ").as_str())
    );
}

#[test]
fn a_two_parameter_grid_is_a_map_of_one_cell_per_candidate_with_the_top_marked() {
    let (planner, result) = tip_angles(0.3, 64, 5);
    assert_eq!(result.sampling, SamplingKind::Grid { per_axis: 8 });
    assert!(result.accepted() > 0 && result.accepted() < 64, "a mix");
    // Refinements that end on a better grasp are listed once: 5 asked, at least 3 found.
    let top = result.top.len();
    assert!((3..=5).contains(&top), "{top}");
    let picture = PlanPicture::new(&planner, &result, &PlanPictureOptions::default()).unwrap();
    let PlanLayout::Map(map) = picture.layout() else {
        panic!("two dimensions: a map");
    };
    assert_eq!((map.x.dim, map.y.dim), (0, 1));
    assert_eq!((map.x.cells(), map.y.cells()), (8, 8));
    assert!(map.over.is_empty());
    // Grid cells are centred on the grid points: half a step beyond each end.
    let step = 90.0 * DEG / 7.0;
    assert!((map.x.edges[0] + 0.5 * step).abs() < 1e-12);
    assert!((map.x.edges[8] - 90.0 * DEG - 0.5 * step).abs() < 1e-12);
    assert_one_cell_per_grid_point(map, &result, 8);

    let svg = picture.to_svg().unwrap();
    assert_no_non_finite(&svg);
    let doc = parse(&svg);
    let root = doc.root_element();
    assert_eq!(root.attribute("data-layout"), Some("map"));
    assert_eq!(root.attribute("data-cells"), Some("8 8"));
    assert_eq!(
        root.attribute("data-axes"),
        Some("finger[1].place.tip_angle finger[2].place.tip_angle")
    );
    assert_eq!(count(&doc, "map-cell"), 64);
    assert_reason_legend(&doc, &result);
    assert_eq!(count(&doc, "top-marker"), top);
    assert_eq!(count(&doc, "top-sample"), top);
    // Drawn from the last to the first, so that rank 1 is on top.
    let labels: Vec<String> = (1..=top).rev().map(|r| r.to_string()).collect();
    assert_eq!(texts(&doc, "top-label"), labels);
    assert_eq!(count(&doc, "top-list"), top + 1); // a heading and a row per grasp
    assert!(count(&doc, "colour-bar") > 1);
    let bar = texts(&doc, "colour-bar-label");
    assert!(
        bar[0].starts_with("stability margin (N/m), L = 0.02 m"),
        "{bar:?}"
    );
    // The axes name the keys with their unit.
    let axes = texts(&doc, "axis").join(" | ");
    assert!(axes.contains("finger[1].place.tip_angle (deg)"), "{axes}");
    assert!(axes.contains("finger[2].place.tip_angle (deg)"), "{axes}");

    // Each marker is where its refined tip angles are (pixels back to degrees).
    let area = numbers(&doc, "data-plot-area");
    let extent = numbers(&doc, "data-extent");
    let markers = marker_centres(&doc);
    let px_per_deg = (area[2] - area[0]) / (extent[1] - extent[0]);
    for (g, m) in result.top.iter().rev().zip(&markers) {
        let x = extent[0] + (m.0 - area[0]) / (area[2] - area[0]) * (extent[1] - extent[0]);
        let y = extent[2] + (area[3] - m.1) / (area[3] - area[1]) * (extent[3] - extent[2]);
        // g.values: θ_1, θ_2 (the positions are fixed parameters, listed first per finger).
        let params = planner.params();
        let t1 = params
            .iter()
            .position(|p| p.kind == ParamKind::TipAngle(0))
            .unwrap();
        let t2 = params
            .iter()
            .position(|p| p.kind == ParamKind::TipAngle(1))
            .unwrap();
        let tolerance = 1.0 / px_per_deg; // a pixel
        assert!(
            (x - g.values[t1] / DEG).abs() <= tolerance,
            "{x} vs {}",
            g.values[t1] / DEG
        );
        assert!(
            (y - g.values[t2] / DEG).abs() <= tolerance,
            "{y} vs {}",
            g.values[t2] / DEG
        );
    }

    // The top three drawn beside the map, each a complete grasp picture.
    let drawings: Vec<roxmltree::Node> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("top-grasp"))
        .collect();
    assert_eq!(drawings.len(), 3);
    for (i, d) in drawings.iter().enumerate() {
        assert_eq!(d.tag_name().name(), "svg");
        assert_eq!(d.attribute("data-rank"), Some((i + 1).to_string().as_str()));
        let links = d
            .descendants()
            .filter(|n| n.attribute("class") == Some("link"))
            .count();
        assert_eq!(links, 6, "two fingers of three links");
        let title: Vec<String> = d
            .descendants()
            .filter(|n| n.attribute("class") == Some("title"))
            .map(|n| n.text().unwrap().trim().to_string())
            .collect();
        let margin = result.top[i].metrics.margin;
        assert!(
            title[0].starts_with(&format!("{}. stability margin", i + 1)),
            "{title:?}"
        );
        assert!(margin > 0.0);
    }

    // resvg renders the drawings: the drawings column is not blank.
    let pixmap = render(&svg);
    let width = pixmap.width() as usize;
    let column = (area[2] as usize + 200)..width;
    let dark = pixmap
        .pixels()
        .iter()
        .enumerate()
        .filter(|(i, p)| column.contains(&(i % width)) && p.red() < 100 && p.alpha() > 200)
        .count();
    assert!(dark > 500, "the drawings are rendered ({dark} dark pixels)");
}

#[test]
fn no_stable_candidate_leaves_the_map_of_rejections_and_nothing_to_draw() {
    // Example 1 with 2 kg over the palm tips over at every tip angle.
    let (planner, result) = tip_angles(2.0, 25, 3);
    assert_eq!(result.accepted(), 0, "{:?}", result.counts);
    let svg = svg_of(&planner, &result, &PlanPictureOptions::default());
    let doc = parse(&svg);
    assert_eq!(count(&doc, "map-cell"), 25);
    assert_reason_legend(&doc, &result);
    assert_eq!(count(&doc, "top-marker"), 0);
    assert_eq!(count(&doc, "top-grasp"), 0);
    assert_eq!(count(&doc, "colour-bar"), 0);
    let subtitle = texts(&doc, "subtitle").join(" ");
    assert!(subtitle.contains("no stable candidate: the map shows the rejections only"));
    assert_eq!(
        texts(&doc, "note"),
        ["no stable candidate: no grasp to draw"]
    );
}

#[test]
fn fewer_top_grasps_than_drawings_draws_those_there_are() {
    let (planner, result) = tip_angles(0.0, 16, 1);
    assert_eq!(result.top.len(), 1);
    let svg = svg_of(&planner, &result, &PlanPictureOptions::default());
    let doc = parse(&svg);
    assert_eq!(count(&doc, "top-grasp"), 1);
    assert_eq!(count(&doc, "top-marker"), 1);
    let none = PlanPictureOptions {
        drawings: 0,
        ..Default::default()
    };
    let doc_svg = svg_of(&planner, &result, &none);
    assert_eq!(count(&parse(&doc_svg), "top-grasp"), 0);
}

#[test]
fn a_grid_finer_than_max_cells_is_drawn_in_blocks_of_their_best() {
    let (planner, result) = tip_angles(0.3, 64, 2);
    let options = PlanPictureOptions {
        max_cells: 3,
        ..Default::default()
    };
    let picture = PlanPicture::new(&planner, &result, &options).unwrap();
    let PlanLayout::Map(map) = picture.layout() else {
        panic!("a map");
    };
    // 8 points per axis in blocks of 3: 3, 3 and 2.
    assert_eq!((map.x.cells(), map.y.cells()), (3, 3));
    for cx in 0..3 {
        for cy in 0..3 {
            let members: Vec<usize> = (0..64)
                .filter(|i| (i / 8) / 3 == cx && (i % 8) / 3 == cy)
                .collect();
            let best = members
                .iter()
                .filter(|&&i| result.rejections[i].is_none())
                .map(|&i| result.metrics[i].margin)
                .fold(None, |b: Option<f64>, m| Some(b.map_or(m, |b| b.max(m))));
            match (map.cell(cx, cy).unwrap(), best) {
                (MapCell::Value(v), Some(b)) => assert_eq!(v, b),
                (MapCell::Rejected(r), None) => {
                    assert!(members.iter().any(|&i| result.rejections[i] == Some(r)))
                }
                other => panic!("cell ({cx}, {cy}): {other:?}"),
            }
        }
    }
    let svg = picture.to_svg().unwrap();
    assert_no_non_finite(&svg);
    assert_eq!(count(&parse(&svg), "map-cell"), 9);
}

/// Both outline positions and both tip angles searched: a Kronecker sampling, mapped
/// over the two positions, each cell the best over the tip angles.
fn positions_and_tip_angles(samples: usize) -> (Planner, PlanResult) {
    let space = SearchSpace {
        fingers: vec![
            finger(
                PositionSpan::Angle(range(-20.0, 20.0)),
                Some(range(20.0, 70.0)),
            ),
            finger(
                PositionSpan::Angle(range(160.0, 200.0)),
                Some(range(-70.0, -20.0)),
            ),
        ],
        grip: Span::Fixed(10.0),
    };
    let options = PlanOptions {
        samples,
        top: 3,
        refine_evaluations: 20,
        ..PlanOptions::default()
    };
    let planner = Planner::new(&example_1(0.0), &space, options).unwrap();
    let result = planner.run();
    (planner, result)
}

#[test]
fn two_searched_positions_are_mapped_with_the_best_over_the_other_dimensions() {
    let (planner, result) = positions_and_tip_angles(400);
    assert!(matches!(result.sampling, SamplingKind::Kronecker { .. }));
    assert!(result.accepted() > 0);
    let picture = PlanPicture::new(&planner, &result, &PlanPictureOptions::default()).unwrap();
    let PlanLayout::Map(map) = picture.layout() else {
        panic!("two positions: a map");
    };
    // The positions are dims 0 and 2 (finger by finger, position before tip angle).
    assert_eq!((map.x.dim, map.y.dim), (0, 2));
    assert_eq!(map.over, [1, 3]);
    let (_, subtitle) = assert_raster_picture(&picture, map, &result, 400);
    assert!(
        subtitle.contains(
            "the best stability margin over finger[1].place.tip_angle, finger[2].place.tip_angle"
        ),
        "{subtitle}"
    );
}

/// Every candidate's cell, recomputed from its values: the cell holds the largest margin
/// of its stable candidates, else the most frequent reason, else nothing.
fn assert_cells_are_the_best_of_their_candidates(map: &PlanMap, result: &PlanResult) {
    let d = result.dims.len();
    let bin = |edges: &[f64], v: f64| {
        let n = edges.len() - 1;
        let t = (v - edges[0]) / (edges[n] - edges[0]);
        ((t * n as f64).floor() as usize).min(n - 1)
    };
    let n = map.x.cells() * map.y.cells();
    let mut best = vec![f64::NEG_INFINITY; n];
    let mut reasons = vec![[0usize; 7]; n];
    for i in 0..result.candidates {
        let cx = bin(&map.x.edges, result.values[i * d + map.x.dim]);
        let cy = bin(&map.y.edges, result.values[i * d + map.y.dim]);
        let c = cy * map.x.cells() + cx;
        match result.rejections[i] {
            Some(r) => reasons[c][r.index()] += 1,
            None => best[c] = best[c].max(result.metrics[i].margin),
        }
    }
    for c in 0..n {
        let expected = if best[c] > f64::NEG_INFINITY {
            MapCell::Value(best[c])
        } else if let Some(max) = reasons[c].iter().max().filter(|m| **m > 0) {
            let k = reasons[c].iter().position(|r| r == max).unwrap();
            MapCell::Rejected(Rejection::ALL[k])
        } else {
            MapCell::Empty
        };
        assert_eq!(map.cells[c], expected, "cell {c}");
    }
}

/// A third finger of Example 1's kind under the stadium, its base at the palm's centre.
fn three_fingers() -> Grasp {
    let mut g = example_1(0.0);
    let mut third: Finger = g.fingers[0].clone();
    third.name = "finger-3".into();
    third.base = Pose::new(0.0, -0.02, 0.0);
    g.fingers.push(third);
    g
}

#[test]
fn three_placed_fingers_give_a_histogram_that_counts_every_stable_candidate() {
    let space = SearchSpace {
        fingers: vec![
            finger(PositionSpan::Angle(range(-30.0, 30.0)), None),
            finger(PositionSpan::Angle(range(150.0, 210.0)), None),
            finger(PositionSpan::Angle(range(-120.0, -60.0)), None),
        ],
        grip: Span::Fixed(10.0),
    };
    let options = PlanOptions {
        samples: 300,
        top: 4,
        refine_evaluations: 10,
        ..PlanOptions::default()
    };
    let planner = Planner::new(&three_fingers(), &space, options).unwrap();
    let result = planner.run();
    assert!(
        result.accepted() >= 4,
        "{:?} {}",
        result.counts,
        result.accepted()
    );
    let picture = PlanPicture::new(&planner, &result, &PlanPictureOptions::default()).unwrap();
    let PlanLayout::Histogram(hist) = picture.layout() else {
        panic!("three positions: a histogram");
    };
    assert_eq!(hist.counts.iter().sum::<usize>(), result.accepted());
    assert_eq!(hist.edges.len(), hist.counts.len() + 1);
    let bins = (result.accepted() as f64).sqrt().ceil() as usize;
    assert_eq!(hist.counts.len(), bins.min(40));
    let svg = picture.to_svg().unwrap();
    assert_no_non_finite(&svg);
    let doc = parse(&svg);
    assert_eq!(
        doc.root_element().attribute("data-layout"),
        Some("histogram")
    );
    let counts: usize = numbers(&doc, "data-counts")
        .iter()
        .map(|c| *c as usize)
        .sum();
    assert_eq!(counts, result.accepted());
    assert_eq!(count(&doc, "histogram-bin"), hist.counts.len());
    assert_eq!(count(&doc, "map-cell"), 0);
    assert_eq!(count(&doc, "top-marker"), 4);
    assert_eq!(count(&doc, "top-grasp"), 3);
    assert_reason_legend(&doc, &result);
    let subtitle = texts(&doc, "subtitle").join(" ");
    assert!(
        subtitle.contains("3 searched parameters, 3 of them outline positions"),
        "{subtitle}"
    );
}

#[test]
fn bad_options_and_a_foreign_result_are_errors() {
    let (planner, result) = tip_angles(0.0, 16, 1);
    for (options, key) in [
        (
            PlanPictureOptions {
                drawings: 7,
                ..Default::default()
            },
            "drawings",
        ),
        (
            PlanPictureOptions {
                font_size: 4,
                ..Default::default()
            },
            "font_size",
        ),
        (
            PlanPictureOptions {
                max_cells: 0,
                ..Default::default()
            },
            "max_cells",
        ),
    ] {
        match PlanPicture::new(&planner, &result, &options) {
            Err(GraspError::OutOfRange { key: k, .. }) => assert_eq!(k, key),
            other => panic!("{key}: {other:?}"),
        }
    }
    let (other, _) = positions_and_tip_angles(16);
    match PlanPicture::new(&other, &result, &PlanPictureOptions::default()) {
        Err(GraspError::Invalid(reason)) => assert!(reason.contains("not one of this planner")),
        e => panic!("{e:?}"),
    }
}

#[test]
fn nothing_searched_is_one_candidate_in_a_histogram_of_one_bin() {
    // Zero-width ranges are fixed values: Table 2's grasp, the single candidate.
    let at = |a: f64| PositionSpan::Angle(Span::Range { lo: a, hi: a });
    let tip = |t: f64| {
        Some(Span::Range {
            lo: t * DEG,
            hi: t * DEG,
        })
    };
    let space = SearchSpace {
        fingers: vec![finger(at(0.0), tip(45.0)), finger(at(PI), tip(-45.0))],
        grip: Span::Range { lo: 10.0, hi: 10.0 },
    };
    let options = PlanOptions {
        top: 3,
        refine_evaluations: 10,
        ..PlanOptions::default()
    };
    let planner = Planner::new(&example_1(0.0), &space, options).unwrap();
    let result = planner.run();
    assert_eq!(result.sampling, SamplingKind::Single);
    assert_eq!((result.candidates, result.accepted()), (1, 1));
    let picture = PlanPicture::new(&planner, &result, &PlanPictureOptions::default()).unwrap();
    let PlanLayout::Histogram(hist) = picture.layout() else {
        panic!("no dimension: a histogram");
    };
    assert_eq!(hist.counts, [1]);
    // One value: the bin is widened around it, never of zero width.
    let margin = result.metrics[0].margin;
    assert!(hist.edges[0] < margin && margin < hist.edges[1], "{hist:?}");
    let svg = svg_of(&planner, &result, &PlanPictureOptions::default());
    let doc = parse(&svg);
    assert_eq!(doc.root_element().attribute("data-counts"), Some("1"));
    assert_eq!(count(&doc, "histogram-bin"), 1);
    assert_eq!(count(&doc, "top-marker"), 1);
    assert_eq!(count(&doc, "top-grasp"), 1);
    let extent = numbers(&doc, "data-extent");
    assert!(extent[0] < extent[1] && extent[2] < extent[3], "{extent:?}");
    let subtitle = texts(&doc, "subtitle").join(" ");
    assert!(
        subtitle.contains("1 candidate (nothing searched), 1 stable"),
        "{subtitle}"
    );
    assert!(
        subtitle.contains("no map: nothing is searched"),
        "{subtitle}"
    );
}

#[test]
fn a_kronecker_sampling_of_two_parameters_is_a_raster_labelled_as_such() {
    let space = tip_angle_space();
    let options = PlanOptions {
        samples: 150,
        top: 2,
        refine_evaluations: 10,
        sampling: graspstab_core::plan::Sampling::Kronecker,
        seed: 3,
        ..PlanOptions::default()
    };
    let planner = Planner::new(&example_1(0.3), &space, options).unwrap();
    let result = planner.run();
    assert_eq!(result.sampling, SamplingKind::Kronecker { seed: 3 });
    let picture = PlanPicture::new(&planner, &result, &PlanPictureOptions::default()).unwrap();
    let PlanLayout::Map(map) = picture.layout() else {
        panic!("two dimensions: a map");
    };
    assert_eq!(map.binning, graspstab_core::draw::MapBinning::Raster);
    let (m, subtitle) = assert_raster_picture(&picture, map, &result, 150);
    // The raster spans the ranges exactly.
    assert_eq!(map.x.edges[0], 0.0);
    assert!((map.x.edges[m] - 90.0 * DEG).abs() < 1e-15);
    assert!(
        subtitle.contains("Kronecker sequence, seed 3"),
        "{subtitle}"
    );
    let said = format!("scattered samples on a {m} × {m} raster, about ");
    assert!(subtitle.contains(&said), "{subtitle}");
}

/// The picture of a raster `map` of `samples` scattered candidates: the raster's side
/// and cells checked, a `map-cell` per cell, the legend of the reasons; returns the
/// raster's side and the subtitle.
fn assert_raster_picture(
    picture: &PlanPicture,
    map: &PlanMap,
    result: &PlanResult,
    samples: usize,
) -> (usize, String) {
    let m = assert_raster_is_at_most_one_percent_empty(map, samples);
    assert_cells_are_the_best_of_their_candidates(map, result);
    let svg = picture.to_svg().unwrap();
    assert_no_non_finite(&svg);
    let doc = parse(&svg);
    assert_eq!(count(&doc, "map-cell"), m * m);
    assert_reason_legend(&doc, result);
    (m, texts(&doc, "subtitle").join(" "))
}

/// The raster of `samples` scattered candidates: square, at most ⌊√(N/4)⌋ a side (about
/// four candidates per cell or more), at most 1 % of its cells empty (a one-cell raster
/// holds everything). Returns its side.
fn assert_raster_is_at_most_one_percent_empty(map: &PlanMap, samples: usize) -> usize {
    let m = map.x.cells();
    assert_eq!(map.y.cells(), m);
    assert!(m >= 1 && m * m * 4 <= samples, "{m}");
    let empty = map.cells.iter().filter(|c| **c == MapCell::Empty).count();
    assert!(empty * 100 <= m * m, "{empty} of {m} × {m} cells empty");
    m
}

#[test]
fn an_s_range_across_the_start_point_is_one_unwrapped_axis() {
    // finger-1 around s = 0 (the range runs past 1.0, which is 0.0 again), finger-2 around
    // the opposite point; the tip angles are solved.
    let s = |lo: f64, hi: f64| PositionSpan::S(Span::Range { lo, hi });
    let space = SearchSpace {
        fingers: vec![finger(s(0.95, 1.05), None), finger(s(0.45, 0.55), None)],
        grip: Span::Fixed(10.0),
    };
    let options = PlanOptions {
        samples: 81,
        top: 2,
        refine_evaluations: 20,
        ..PlanOptions::default()
    };
    let planner = Planner::new(&example_1(0.0), &space, options).unwrap();
    let result = planner.run();
    assert_eq!(result.sampling, SamplingKind::Grid { per_axis: 9 });
    assert!(
        result.accepted() > 0 && !result.top.is_empty(),
        "{:?}",
        result.counts
    );
    let picture = PlanPicture::new(&planner, &result, &PlanPictureOptions::default()).unwrap();
    let PlanLayout::Map(map) = picture.layout() else {
        panic!("two outline positions: a map");
    };
    // The x axis runs from 0.95 through 1.0 to 1.05, half a step beyond each end.
    let step = 0.1 / 8.0;
    assert!((map.x.edges[0] - (0.95 - 0.5 * step)).abs() < 1e-12);
    assert!((map.x.edges[9] - (1.05 + 0.5 * step)).abs() < 1e-12);
    assert!(map.x.edges.windows(2).all(|w| w[1] > w[0]));
    // One cell per grid point, whatever side of s = 0 its value is on.
    assert_one_cell_per_grid_point(map, &result, 9);
    let svg = picture.to_svg().unwrap();
    assert_no_non_finite(&svg);
    let doc = parse(&svg);
    assert_eq!(count(&doc, "map-cell"), 81);
    assert_reason_legend(&doc, &result);
    let axes = texts(&doc, "axis").join(" | ");
    assert!(
        axes.contains("finger[1].place.at.s (perimeter fraction)"),
        "{axes}"
    );
    // Every top marker inside the plot area.
    let area = numbers(&doc, "data-plot-area");
    for (x, y) in marker_centres(&doc) {
        assert!(x >= area[0] - 1.0 && x <= area[2] + 1.0, "{x} in {area:?}");
        assert!(y >= area[1] - 1.0 && y <= area[3] + 1.0, "{y} in {area:?}");
    }
    assert_eq!(count(&doc, "top-marker"), result.top.len());
}
