//! Drawing in pixel space, shared by 2D, 3D and grid figures: clipped polylines in the
//! three line styles, marker symbols, text sizes and the legend box.

use super::model::{Color, LineStyle, MarkerShape};
use super::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::Color as _;
use std::cell::RefCell;
use std::fmt::Write as _;

/// The drawing area every figure is rendered into.
pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A pixel position (x right, y down) relative to the area being drawn.
pub(crate) type Px = (i32, i32);

/// A sub-pixel position, as curves are drawn.
pub(crate) type PxF = (f64, f64);

/// Font sizes as plotters takes them; the SVG `font-size` is this divided by 1.24.
pub(crate) const TITLE_FONT: f64 = 22.0;
pub(crate) const LABEL_FONT: f64 = 18.0;
pub(crate) const TICK_FONT: f64 = 15.0;
pub(crate) const LEGEND_FONT: f64 = 16.0;
const FONT: &str = "sans-serif";

/// Estimated width in pixels of `text` at plotters font size `size` (SVG text is measured
/// by the viewer; 0.6 em per character is generous for a sans-serif font).
pub(crate) fn text_width(text: &str, size: f64) -> i32 {
    (text.chars().count() as f64 * 0.6 * size / 1.24).ceil() as i32
}

/// The x at which to centre `text` (plotters font size `size`) near `centre` so that it
/// stays inside [4, width - 4] px: a long title over an off-centre plot is moved inwards,
/// one wider than the figure is centred on it.
pub(crate) fn centred_x(centre: i32, text: &str, size: f64, width: i32) -> i32 {
    let half = text_width(text, size) / 2;
    if 2 * half + 8 >= width {
        return width / 2;
    }
    centre.clamp(4 + half, width - 4 - half)
}

/// Map a plotters error into ours.
pub(crate) fn render_err(e: impl std::fmt::Display) -> PlotError {
    PlotError::Render(e.to_string())
}

/// A rectangle in pixels: `left <= x <= right`, `top <= y <= bottom`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelRect {
    /// Left edge.
    pub left: i32,
    /// Top edge.
    pub top: i32,
    /// Right edge.
    pub right: i32,
    /// Bottom edge.
    pub bottom: i32,
}

impl PixelRect {
    /// Width in pixels.
    pub fn width(&self) -> i32 {
        self.right - self.left
    }

    /// Height in pixels.
    pub fn height(&self) -> i32 {
        self.bottom - self.top
    }

    fn inflate(&self, d: i32) -> PixelRect {
        PixelRect {
            left: self.left - d,
            top: self.top - d,
            right: self.right + d,
            bottom: self.bottom + d,
        }
    }

    /// Clip segment `a`-`b` to the rectangle (Liang-Barsky); `None` if it lies outside.
    fn clip(&self, a: (f64, f64), b: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let mut t0 = 0.0_f64;
        let mut t1 = 1.0_f64;
        let checks = [
            (-dx, a.0 - self.left as f64),
            (dx, self.right as f64 - a.0),
            (-dy, a.1 - self.top as f64),
            (dy, self.bottom as f64 - a.1),
        ];
        for (p, q) in checks {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                if t0 > t1 {
                    return None;
                }
            }
        }
        Some(((a.0 + t0 * dx, a.1 + t0 * dy), (a.0 + t1 * dx, a.1 + t1 * dy)))
    }

    /// Whether any segment of the polyline runs through the rectangle.
    pub(crate) fn hit_by_path(&self, path: &[PxF]) -> bool {
        if path.len() == 1 {
            return self.clip(path[0], path[0]).is_some();
        }
        path.windows(2).any(|w| self.clip(w[0], w[1]).is_some())
    }

    pub(crate) fn contains(&self, p: Px) -> bool {
        p.0 >= self.left && p.0 <= self.right && p.1 >= self.top && p.1 <= self.bottom
    }

    pub(crate) fn overlaps(&self, other: &PixelRect) -> bool {
        self.left <= other.right
            && other.left <= self.right
            && self.top <= other.bottom
            && other.top <= self.bottom
    }
}

/// Drop vertices closer than `min_px` to the previous kept one (keeping breaks and the last
/// point of every run): dense samples rounded to whole pixels would draw a staircase.
pub(crate) fn thin(points: &[(f64, f64)], min_px: f64) -> Vec<(f64, f64)> {
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(points.len().min(4096));
    let mut last: Option<(f64, f64)> = None;
    for (i, p) in points.iter().enumerate() {
        let run_ends = !matches!(points.get(i + 1), Some(q) if finite(q));
        if !finite(p) {
            out.push(*p);
            last = None;
            continue;
        }
        let far = !matches!(last, Some(l) if (p.0 - l.0).hypot(p.1 - l.1) < min_px);
        if far || run_ends {
            out.push(*p);
            last = Some(*p);
        }
    }
    out
}

/// Split a polyline at non-finite points, thin it and clip it to `rect`, keeping sub-pixel
/// coordinates (a 20k-point orbit becomes a few hundred vertices).
pub(crate) fn clipped_paths(points: &[(f64, f64)], rect: &PixelRect) -> Vec<Vec<PxF>> {
    let points = &thin(points, THIN_PX)[..];
    let rect = rect.inflate(1);
    let mut paths: Vec<Vec<PxF>> = Vec::new();
    let mut current: Vec<PxF> = Vec::new();
    let inside = |p: PxF| {
        p.0 >= rect.left as f64
            && p.0 <= rect.right as f64
            && p.1 >= rect.top as f64
            && p.1 <= rect.bottom as f64
    };
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let mut prev: Option<(f64, f64)> = None;
    for p in points {
        if !finite(p) {
            prev = None;
            flush(&mut paths, &mut current);
            continue;
        }
        match prev {
            None => {
                if inside(*p) {
                    current.push(*p);
                }
            }
            Some(a) => match rect.clip(a, *p) {
                Some((c0, c1)) => {
                    if current.is_empty() || c0 != a {
                        flush(&mut paths, &mut current);
                        current.push(c0);
                    }
                    current.push(c1);
                    if c1 != *p {
                        flush(&mut paths, &mut current);
                    }
                }
                None => flush(&mut paths, &mut current),
            },
        }
        prev = Some(*p);
    }
    flush(&mut paths, &mut current);
    paths
}

/// Vertices closer than this (px) to the previous one are dropped before drawing.
pub(crate) const THIN_PX: f64 = 2.0;

fn flush(paths: &mut Vec<Vec<PxF>>, current: &mut Vec<PxF>) {
    if !current.is_empty() {
        paths.push(std::mem::take(current));
    }
}

thread_local! {
    /// Polylines written as SVG text at sub-pixel precision. plotters' SVG backend rounds
    /// every coordinate to a whole pixel, which draws curves as staircases; so a polyline is
    /// drawn as a placeholder text element and [`put_raw_paths`] swaps in the real element
    /// once the document is complete.
    static RAW_PATHS: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

/// The placeholder text of raw path `k` (characters no label uses).
fn placeholder(k: usize) -> String {
    format!("@@relmo-path-{k}@@")
}

/// Forget raw paths left by a render that failed half-way (call before rendering).
pub(crate) fn clear_raw_paths() {
    RAW_PATHS.with(|r| r.borrow_mut().clear());
}

/// Replace every placeholder in `svg` by its polyline element.
pub(crate) fn put_raw_paths(svg: &str) -> Result<String, PlotError> {
    let raw = RAW_PATHS.with(|r| std::mem::take(&mut *r.borrow_mut()));
    if raw.is_empty() {
        return Ok(svg.to_string());
    }
    let mut out = String::with_capacity(svg.len() + raw.iter().map(String::len).sum::<usize>());
    let mut rest = svg;
    for (k, element) in raw.iter().enumerate() {
        let token = format!(">\n{}\n</text>", placeholder(k));
        let missing = || PlotError::Render(format!("path placeholder {k} not found"));
        let at = rest.find(&token).ok_or_else(missing)?;
        let open = rest[..at].rfind("<text").ok_or_else(missing)?;
        out.push_str(&rest[..open]);
        out.push_str(element);
        rest = &rest[at + token.len()..];
    }
    out.push_str(rest);
    Ok(out)
}

/// Draw one polyline in `style` at sub-pixel precision (coordinates relative to `area`).
pub(crate) fn draw_path(
    area: &Area,
    path: &[PxF],
    style: LineStyle,
    color: Color,
    width: u32,
) -> Result<(), PlotError> {
    let path: Vec<PxF> =
        path.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
    if path.is_empty() {
        return Ok(());
    }
    if path.len() == 1 {
        let r = width.max(2) as i32 / 2;
        let at = (path[0].0.round() as i32, path[0].1.round() as i32);
        let shape = color.to_plotters().stroke_width(width.max(1));
        return area.draw(&Circle::new(at, r, shape.filled())).map_err(render_err);
    }
    let w = width.max(1);
    let dashes = match style {
        LineStyle::Solid => String::new(),
        LineStyle::Dashed => format!(r#" stroke-dasharray="{},{}""#, 4 * w + 2, 2 * w + 2),
        LineStyle::Dotted => format!(r#" stroke-dasharray="{},{}""#, w, 2 * w + 1),
    };
    // Placeholders are positioned by plotters relative to the whole document: shift by the
    // area's offset (grid panels are sub-areas).
    let (bx, by) = area.get_base_pixel();
    let mut points = String::with_capacity(path.len() * 14);
    for (x, y) in &path {
        let _ = write!(points, "{},{} ", fmt_px(x + bx as f64), fmt_px(y + by as f64));
    }
    let points = points.trim_end();
    let element = format!(
        r##"<polyline fill="none" opacity="1" stroke="#{:02X}{:02X}{:02X}" stroke-width="{w}"{dashes} stroke-linejoin="round" points="{points}"/>"##,
        color.r, color.g, color.b
    );
    let k = RAW_PATHS.with(|r| {
        let mut r = r.borrow_mut();
        r.push(element);
        r.len() - 1
    });
    draw_text(area, &placeholder(k), (0, 0), TICK_FONT, HPos::Left, VPos::Top)
}

/// A pixel coordinate with two decimals (1/100 px), trailing zeros dropped.
fn fmt_px(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Draw one marker symbol of radius `size` centred at `at`.
pub(crate) fn draw_marker(
    area: &Area,
    at: Px,
    shape: MarkerShape,
    size: u32,
    color: Color,
) -> Result<(), PlotError> {
    let c = color.to_plotters();
    let r = size.max(1) as i32;
    let (x, y) = at;
    let line = c.stroke_width(2);
    let fill = c.filled();
    let outline = WHITE.stroke_width(1);
    let draw = || -> Result<(), DrawingAreaErrorKind<std::io::Error>> {
        match shape {
            MarkerShape::Dot => {
                area.draw(&Circle::new(at, r, fill))?;
                area.draw(&Circle::new(at, r, outline))
            }
            MarkerShape::Cross => {
                area.draw(&PathElement::new(vec![(x - r, y - r), (x + r, y + r)], line))?;
                area.draw(&PathElement::new(vec![(x - r, y + r), (x + r, y - r)], line))
            }
            MarkerShape::Plus => {
                area.draw(&PathElement::new(vec![(x - r, y), (x + r, y)], line))?;
                area.draw(&PathElement::new(vec![(x, y - r), (x, y + r)], line))
            }
            MarkerShape::Star => {
                let outer = r as f64 * 1.5;
                let inner = outer * 0.4;
                let pts: Vec<Px> = (0..10)
                    .map(|k| {
                        let rad = if k % 2 == 0 { outer } else { inner };
                        let a =
                            std::f64::consts::PI * (k as f64) / 5.0 - std::f64::consts::FRAC_PI_2;
                        (x + (rad * a.cos()).round() as i32, y + (rad * a.sin()).round() as i32)
                    })
                    .collect();
                area.draw(&Polygon::new(pts, fill))
            }
            MarkerShape::Triangle => {
                let h = (r as f64 * 1.3).round() as i32;
                area.draw(&Polygon::new(
                    vec![(x, y - h), (x + h, y + h * 3 / 4), (x - h, y + h * 3 / 4)],
                    fill,
                ))
            }
            MarkerShape::Square => {
                area.draw(&Rectangle::new([(x - r, y - r), (x + r, y + r)], fill))
            }
        }
    };
    draw().map_err(render_err)
}

/// Draw `text` with the given anchor.
pub(crate) fn draw_text(
    area: &Area,
    text: &str,
    at: Px,
    size: f64,
    h: HPos,
    v: VPos,
) -> Result<(), PlotError> {
    if text.is_empty() {
        return Ok(());
    }
    let style = (FONT, size).into_font().color(&BLACK).pos(Pos::new(h, v));
    area.draw_text(text, &style, at).map_err(render_err)
}

/// The sample drawn in front of a legend label.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Sample {
    Line { style: LineStyle, color: Color, width: u32 },
    Marker { shape: MarkerShape, color: Color, size: u32 },
}

/// A legend: labelled samples in a white box with a thin border.
#[derive(Debug, Clone, Default)]
pub(crate) struct Legend {
    pub entries: Vec<(String, Sample)>,
}

const ROW: i32 = 20;
const PAD: i32 = 8;
const SAMPLE: i32 = 30;

impl Legend {
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Width and height of the box in pixels.
    pub fn size(&self) -> (i32, i32) {
        let text = self.entries.iter().map(|(l, _)| text_width(l, LEGEND_FONT)).max().unwrap_or(0);
        (PAD + SAMPLE + PAD + text + PAD, self.entries.len() as i32 * ROW + PAD)
    }

    /// Draw the box with its top-left corner at `at`.
    pub fn draw(&self, area: &Area, at: Px) -> Result<(), PlotError> {
        let (w, h) = self.size();
        let (x0, y0) = at;
        area.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], WHITE.mix(0.9).filled()))
            .map_err(render_err)?;
        area.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], RGBColor(160, 160, 160)))
            .map_err(render_err)?;
        for (i, (label, sample)) in self.entries.iter().enumerate() {
            let yc = y0 + PAD / 2 + ROW / 2 + i as i32 * ROW;
            match *sample {
                Sample::Line { style, color, width } => draw_path(
                    area,
                    &[((x0 + PAD) as f64, yc as f64), ((x0 + PAD + SAMPLE) as f64, yc as f64)],
                    style,
                    color,
                    width,
                )?,
                Sample::Marker { shape, color, size } => {
                    draw_marker(area, (x0 + PAD + SAMPLE / 2, yc), shape, size.min(7), color)?
                }
            }
            draw_text(
                area,
                label,
                (x0 + 2 * PAD + SAMPLE, yc),
                LEGEND_FONT,
                HPos::Left,
                VPos::Center,
            )?;
        }
        Ok(())
    }
}

/// Tick labels: as many decimals as the tick spacing needs, trailing zeros trimmed;
/// scientific notation for very large or very small magnitudes.
pub(crate) fn tick_formatter(lo: f64, hi: f64) -> impl Fn(&f64) -> String {
    let span = (hi - lo).abs();
    let big = lo.abs().max(hi.abs());
    let step = span / 8.0;
    let decimals =
        if step > 0.0 { (-step.log10()).ceil().clamp(0.0, 12.0) as usize + 1 } else { 3 };
    let scientific = big >= 1e7 || (big > 0.0 && big < 1e-4);
    move |v: &f64| {
        let v = *v;
        if v.abs() < span * 1e-9 {
            return "0".to_string();
        }
        if scientific {
            let s = format!("{v:.2e}");
            return match s.split_once('e') {
                Some((m, e)) if m.contains('.') => {
                    format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
                }
                _ => s,
            };
        }
        let s = format!("{v:.decimals$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        if s == "-0" {
            "0".to_string()
        } else {
            s
        }
    }
}

/// Automatic axis range: the data extent plus 5 % on each side; a single value gets +-1
/// (or +-10 % of its magnitude when that is larger).
pub(crate) fn auto_range(lo: f64, hi: f64) -> (f64, f64) {
    let span = hi - lo;
    if span > 0.0 && span.is_finite() {
        (lo - 0.05 * span, hi + 0.05 * span)
    } else {
        let pad = (lo.abs() * 0.1).max(1.0);
        (lo - pad, hi + pad)
    }
}

/// Refuse an axis range whose width overflows a double (`[-1e308, 1e308]`): no tick spacing
/// exists for it, and plotters' search for one never ends.
pub(crate) fn check_span(what: String, (lo, hi): (f64, f64)) -> Result<(), PlotError> {
    if lo.is_finite() && hi.is_finite() && (hi - lo).is_finite() {
        Ok(())
    } else {
        Err(PlotError::BadValue {
            what,
            value: format!("[{lo:e}, {hi:e}]"),
            why: "the axis range is wider than the largest double (1.8e308); scale the data",
        })
    }
}

/// `svg` with the characters XML 1.0 forbids (controls other than tab, newline and carriage
/// return, U+FFFE, U+FFFF) replaced by U+FFFD, so that a title or label holding one still
/// gives a well-formed document.
pub(crate) fn xml_safe(svg: String) -> String {
    let forbidden = |c: char| {
        (c.is_control() && c < '\u{80}' && !matches!(c, '\t' | '\n' | '\r' | '\u{7f}'))
            || c == '\u{fffe}'
            || c == '\u{ffff}'
    };
    if svg.contains(forbidden) {
        svg.replace(forbidden, "\u{fffd}")
    } else {
        svg
    }
}

/// The extent of finite values, if any.
pub(crate) fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.filter(|v| v.is_finite()).fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}
