//! PNG and PDF output of the SVG pictures (feature `render`): the SVG is read by usvg,
//! rasterised by resvg (PNG) or written as vector PDF by svg2pdf, with the text in a
//! sans-serif system font.
//!
//! ```no_run
//! use graspstab_core::{draw, examples::yamada_example};
//! let svg = draw::grasp_svg(&yamada_example(1, 0.5).unwrap(), None, &Default::default()).unwrap();
//! let format = draw::PictureFormat::from_path("grasp.pdf").unwrap();
//! std::fs::write("grasp.pdf", draw::encode_picture(&svg, format).unwrap()).unwrap();
//! ```

use std::path::Path;

use resvg::{tiny_skia, usvg};

use crate::error::{GraspError, Result};

/// Pixels of a PNG per pixel of the picture: twice the display size, sharp in print.
pub const PNG_SCALE: f32 = 2.0;

/// The file format of a picture, chosen by the output file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PictureFormat {
    /// SVG text, as drawn.
    Svg,
    /// A PNG raster at [`PNG_SCALE`] pixels per picture pixel.
    Png,
    /// A one-page vector PDF, one point per picture pixel.
    Pdf,
}

impl PictureFormat {
    /// The format of `path` by its extension (`.svg`, `.png`, `.pdf`, any case); `-`
    /// (standard output) is SVG.
    ///
    /// ```
    /// use graspstab_core::draw::PictureFormat;
    /// assert_eq!(PictureFormat::from_path("out/Grasp.PNG").unwrap(), PictureFormat::Png);
    /// assert_eq!(PictureFormat::from_path("-").unwrap(), PictureFormat::Svg);
    /// assert!(PictureFormat::from_path("grasp.jpg").is_err());
    /// ```
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        if path == Path::new("-") {
            return Ok(PictureFormat::Svg);
        }
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("svg") => Ok(PictureFormat::Svg),
            Some("png") => Ok(PictureFormat::Png),
            Some("pdf") => Ok(PictureFormat::Pdf),
            _ => Err(GraspError::Invalid(format!(
                "{}: the picture format is chosen by the extension: .svg, .png or .pdf",
                path.display()
            ))),
        }
    }
}

/// `svg` in `format`: the SVG's own bytes, a PNG ([`svg_to_png`] at [`PNG_SCALE`]) or a
/// PDF ([`svg_to_pdf`]).
pub fn encode_picture(svg: &str, format: PictureFormat) -> Result<Vec<u8>> {
    match format {
        PictureFormat::Svg => Ok(svg.as_bytes().to_vec()),
        PictureFormat::Png => svg_to_png(svg, PNG_SCALE),
        PictureFormat::Pdf => svg_to_pdf(svg),
    }
}

/// Rasterises `svg` to PNG bytes, `scale` PNG pixels per SVG pixel (0 < scale ≤ 16).
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>> {
    if !(scale > 0.0 && scale <= 16.0) {
        return Err(GraspError::Invalid(format!(
            "PNG scale must be in (0, 16], not {scale}"
        )));
    }
    let tree = parse(svg)?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or_else(|| GraspError::Invalid(format!("PNG: a {scale}× picture has no pixels")))?;
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or_else(|| {
        GraspError::Invalid(format!(
            "PNG: cannot allocate {}×{} pixels",
            size.width(),
            size.height()
        ))
    })?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| GraspError::Invalid(format!("PNG encoding failed: {e}")))
}

/// Converts `svg` to a one-page vector PDF (text as embedded font subsets).
pub fn svg_to_pdf(svg: &str) -> Result<Vec<u8>> {
    let tree = parse(svg)?;
    svg2pdf::to_pdf(
        &tree,
        svg2pdf::ConversionOptions::default(),
        svg2pdf::PageOptions::default(),
    )
    .map_err(|e| GraspError::Invalid(format!("PDF conversion failed: {e}")))
}

/// Font families tried, in order, when the system has no font for `sans-serif`.
const SANS_SERIF: [&str; 6] = [
    "DejaVu Sans",
    "Liberation Sans",
    "Noto Sans",
    "Helvetica",
    "Arial",
    "FreeSans",
];

/// The SVG as a usvg tree, with the system fonts; an error when the system has none,
/// rather than a picture without its labels.
fn parse(svg: &str) -> Result<usvg::Tree> {
    let mut options = usvg::Options::default();
    let db = options.fontdb_mut();
    db.load_system_fonts();
    let has = |db: &usvg::fontdb::Database, family: usvg::fontdb::Family| {
        db.query(&usvg::fontdb::Query {
            families: &[family],
            ..Default::default()
        })
        .is_some()
    };
    if !has(db, usvg::fontdb::Family::SansSerif) {
        let found = SANS_SERIF
            .iter()
            .find(|name| has(db, usvg::fontdb::Family::Name(name)));
        match found {
            Some(name) => db.set_sans_serif_family(*name),
            None => {
                let any = db.faces().next().and_then(|f| f.families.first().cloned());
                match any {
                    Some((name, _)) => db.set_sans_serif_family(name),
                    None => {
                        return Err(GraspError::Invalid(
                            "PNG/PDF output needs a system font for the labels, and none \
                             was found (e.g. install fonts-dejavu-core); SVG output needs none"
                                .into(),
                        ))
                    }
                }
            }
        }
    }
    usvg::Tree::from_str(svg, &options)
        .map_err(|e| GraspError::Invalid(format!("the drawing is not valid SVG: {e}")))
}
