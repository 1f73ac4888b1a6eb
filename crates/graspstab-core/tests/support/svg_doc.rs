//! Reading the pictures' SVG in tests: parsed as XML (roxmltree), the root's numeric
//! attributes, and rasterised with resvg (system fonts) as `graspstab draw -o x.png` does.
#![allow(dead_code)]

use resvg::{tiny_skia, usvg};

/// The SVG parsed as XML (the test fails when it is not well-formed).
pub fn parse(svg: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(svg).expect("the SVG is well-formed XML")
}

/// The numbers of the root element's attribute `attr` (space-separated).
pub fn numbers(doc: &roxmltree::Document, attr: &str) -> Vec<f64> {
    doc.root_element()
        .attribute(attr)
        .unwrap_or_else(|| panic!("root has {attr}"))
        .split_whitespace()
        .map(|v| v.parse().expect("a number"))
        .collect()
}

/// The pixels of `svg` at its own size.
pub fn render(svg: &str) -> tiny_skia::Pixmap {
    let mut opt = usvg::Options::default();
    opt.fontdb_mut().load_system_fonts();
    let tree = usvg::Tree::from_str(svg, &opt).expect("usvg reads the SVG");
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).expect("pixmap");
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap
}
