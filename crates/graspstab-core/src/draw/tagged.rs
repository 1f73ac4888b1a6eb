//! An SVG backend that remembers which semantic class each drawn element belongs to.
//!
//! plotters' `SVGBackend` writes one element per primitive call and no `class`
//! attribute. [`TaggedSvg`] wraps it, records the current tag for every primitive the SVG
//! backend will actually write (it skips fully transparent ones), and [`apply_tags`]
//! inserts the tags as `class="…"` afterwards. A count mismatch is an error, never a
//! silently mislabelled picture. Elements drawn while the tagger is in zoom mode
//! ([`Tagger::set_zoom`]) get the class `zoom-{tag}` and are clipped to the zoom inset
//! (`clip-path="url(#zoom-clip)"`, the clip rectangle given to [`apply_tags`]).

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use plotters::backend::SVGBackend;
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

use crate::error::{GraspError, Result};

/// The tag shared between the drawing code and the backend.
#[derive(Clone, Default)]
pub(crate) struct Tagger {
    current: Rc<Cell<Option<&'static str>>>,
    zoom: Rc<Cell<bool>>,
    log: Rc<RefCell<Vec<Tag>>>,
}

/// The tag of one element: its class and whether it belongs to the zoom inset.
pub(crate) type Tag = (Option<&'static str>, bool);

impl Tagger {
    /// Elements drawn from now on get `class="{tag}"` (`None`: no class).
    pub(crate) fn set(&self, tag: Option<&'static str>) {
        self.current.set(tag);
    }

    /// Elements drawn from now on belong to the zoom inset (`zoom-{tag}`, clipped) or not.
    pub(crate) fn set_zoom(&self, zoom: bool) {
        self.zoom.set(zoom);
    }

    fn record(&self, color: BackendColor) {
        // SVGBackend writes nothing for a fully transparent primitive.
        if color.alpha != 0.0 {
            self.log
                .borrow_mut()
                .push((self.current.get(), self.zoom.get()));
        }
    }

    /// The tags in drawing order.
    pub(crate) fn take(&self) -> Vec<Tag> {
        std::mem::take(&mut *self.log.borrow_mut())
    }
}

/// `SVGBackend` with a [`Tagger`].
pub(crate) struct TaggedSvg<'a> {
    inner: SVGBackend<'a>,
    tagger: Tagger,
}

impl<'a> TaggedSvg<'a> {
    pub(crate) fn new(buf: &'a mut String, size: (u32, u32), tagger: Tagger) -> Self {
        TaggedSvg {
            inner: SVGBackend::with_string(buf, size),
            tagger,
        }
    }
}

impl DrawingBackend for TaggedSvg<'_> {
    type ErrorType = std::io::Error;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> std::result::Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> std::result::Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> std::result::Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.tagger.record(color);
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> std::result::Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.tagger.record(style.color());
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> std::result::Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.tagger.record(style.color());
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> std::result::Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.tagger.record(style.color());
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> std::result::Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.tagger.record(style.color());
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> std::result::Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.tagger.record(style.color());
        self.inner.fill_polygon(vert, style)
    }

    fn draw_text<T: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: BackendCoord,
    ) -> std::result::Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.tagger.record(style.color());
        self.inner.draw_text(text, style, pos)
    }

    fn estimate_text_size<T: BackendTextStyle>(
        &self,
        text: &str,
        style: &T,
    ) -> std::result::Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        self.inner.estimate_text_size(text, style)
    }
}

/// Element names SVGBackend writes for primitives (`<svg>` itself is the root).
const PRIMITIVES: [&str; 7] = [
    "<circle",
    "<line",
    "<polygon",
    "<polyline",
    "<rect",
    "<text",
    "<image",
];

/// Inserts `class="…"` into the primitives of `svg` in drawing order, and `root_attrs`
/// (already escaped `key="value"` pairs) into the root `<svg>` element. With `clip`
/// (left, top, right, bottom in the SVG's own units), the elements tagged as zoomed are
/// clipped to that rectangle (a `<clipPath id="zoom-clip">` after the root element).
pub(crate) fn apply_tags(
    svg: &str,
    tags: &[Tag],
    root_attrs: &str,
    clip: Option<[f64; 4]>,
) -> Result<String> {
    let mut out = String::with_capacity(svg.len() + 24 * tags.len() + root_attrs.len());
    let mut next = tags.iter();
    let mut root_done = false;
    for line in svg.split_inclusive('\n') {
        if !root_done && line.starts_with("<svg") {
            out.push_str("<svg");
            if !root_attrs.is_empty() {
                out.push(' ');
                out.push_str(root_attrs);
            }
            out.push_str(&line[4..]);
            if let Some([l, t, r, b]) = clip {
                out.push_str(&format!(
                    "<defs><clipPath id=\"zoom-clip\"><rect x=\"{l}\" y=\"{t}\" width=\"{}\" height=\"{}\"/></clipPath></defs>\n",
                    r - l,
                    b - t
                ));
            }
            root_done = true;
            continue;
        }
        match PRIMITIVES.iter().find(|p| line.starts_with(*p)) {
            Some(name) => {
                let tag = next.next().ok_or_else(|| {
                    GraspError::Invalid("drawing: more SVG elements than drawn primitives".into())
                })?;
                out.push_str(name);
                let (class, zoomed) = *tag;
                if let Some(class) = class {
                    out.push_str(if zoomed {
                        " class=\"zoom-"
                    } else {
                        " class=\""
                    });
                    out.push_str(class);
                    out.push('"');
                }
                if zoomed && clip.is_some() {
                    out.push_str(" clip-path=\"url(#zoom-clip)\"");
                }
                out.push_str(&line[name.len()..]);
            }
            None => out.push_str(line),
        }
    }
    if next.next().is_some() {
        return Err(GraspError::Invalid(
            "drawing: fewer SVG elements than drawn primitives".into(),
        ));
    }
    Ok(out)
}
