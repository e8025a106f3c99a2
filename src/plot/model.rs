//! The pieces a figure is made of: series (lines), markers (points), vertical lines, colours
//! and styles. Plain data: a figure is built by hand or by a domain helper and then rendered.

use super::PlotError;

/// An RGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Color {
    /// Red, 0-255.
    pub r: u8,
    /// Green, 0-255.
    pub g: u8,
    /// Blue, 0-255.
    pub b: u8,
}

impl Color {
    /// Black.
    pub const BLACK: Color = Color::rgb(0, 0, 0);
    /// A mid grey (default of vertical lines).
    pub const GRAY: Color = Color::rgb(128, 128, 128);
    /// Red (burns).
    pub const RED: Color = Color::rgb(214, 39, 40);
    /// Blue.
    pub const BLUE: Color = Color::rgb(31, 119, 180);
    /// Green.
    pub const GREEN: Color = Color::rgb(44, 160, 44);
    /// Orange.
    pub const ORANGE: Color = Color::rgb(255, 127, 14);

    /// The default colour cycle (matplotlib's "tab10": distinct, readable on white).
    pub const CYCLE: [Color; 10] = [
        Color::rgb(31, 119, 180),
        Color::rgb(255, 127, 14),
        Color::rgb(44, 160, 44),
        Color::rgb(214, 39, 40),
        Color::rgb(148, 103, 189),
        Color::rgb(140, 86, 75),
        Color::rgb(227, 119, 194),
        Color::rgb(127, 127, 127),
        Color::rgb(188, 189, 34),
        Color::rgb(23, 190, 207),
    ];

    /// A colour from its components.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Color { r, g, b }
    }

    /// The `i`-th colour of the default cycle (wrapping around).
    pub fn cycle(i: usize) -> Self {
        Self::CYCLE[i % Self::CYCLE.len()]
    }

    /// Names understood by [`Color::parse`].
    pub const NAMES: [&'static str; 13] = [
        "black", "gray", "grey", "red", "blue", "green", "orange", "purple", "brown", "pink",
        "olive", "cyan", "white",
    ];

    /// A colour from a name (`"red"`, see [`Color::NAMES`]) or `"#rrggbb"`.
    pub fn parse(text: &str) -> Result<Self, PlotError> {
        let t = text.trim().to_ascii_lowercase();
        let named = match t.as_str() {
            "black" => Some(Color::BLACK),
            "gray" | "grey" => Some(Color::GRAY),
            "red" => Some(Color::RED),
            "blue" => Some(Color::BLUE),
            "green" => Some(Color::GREEN),
            "orange" => Some(Color::ORANGE),
            "purple" => Some(Color::CYCLE[4]),
            "brown" => Some(Color::CYCLE[5]),
            "pink" => Some(Color::CYCLE[6]),
            "olive" => Some(Color::CYCLE[8]),
            "cyan" => Some(Color::CYCLE[9]),
            "white" => Some(Color::rgb(255, 255, 255)),
            _ => None,
        };
        if let Some(c) = named {
            return Ok(c);
        }
        let hex = t.strip_prefix('#').filter(|h| h.len() == 6 && h.is_ascii());
        if let Some(h) = hex {
            let part = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).ok();
            if let (Some(r), Some(g), Some(b)) = (part(0), part(2), part(4)) {
                return Ok(Color::rgb(r, g, b));
            }
        }
        Err(PlotError::BadColor { text: text.to_string() })
    }

    pub(crate) fn to_plotters(self) -> plotters::style::RGBColor {
        plotters::style::RGBColor(self.r, self.g, self.b)
    }
}

/// How a line is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// A continuous line.
    #[default]
    Solid,
    /// Dashes.
    Dashed,
    /// Dots.
    Dotted,
}

impl LineStyle {
    /// Names understood by [`LineStyle::parse`].
    pub const NAMES: [&'static str; 3] = ["solid", "dashed", "dotted"];

    /// A style from its name.
    pub fn parse(text: &str) -> Result<Self, PlotError> {
        match text.trim().to_ascii_lowercase().as_str() {
            "solid" | "-" => Ok(LineStyle::Solid),
            "dashed" | "--" => Ok(LineStyle::Dashed),
            "dotted" | ":" => Ok(LineStyle::Dotted),
            _ => Err(PlotError::BadName {
                what: "line style",
                text: text.to_string(),
                known: Self::NAMES.join(", "),
            }),
        }
    }
}

/// The symbol drawn at each point of a [`Markers`] set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MarkerShape {
    /// A filled circle (initial point, burns).
    #[default]
    Dot,
    /// An "x" (mid-orbit point, end).
    Cross,
    /// A "+".
    Plus,
    /// A filled five-pointed star (the chief).
    Star,
    /// A filled triangle (start).
    Triangle,
    /// A filled square.
    Square,
}

impl MarkerShape {
    /// Names understood by [`MarkerShape::parse`].
    pub const NAMES: [&'static str; 6] = ["dot", "cross", "plus", "star", "triangle", "square"];

    /// A shape from its name (`"x"` is a cross, `"o"` a dot).
    pub fn parse(text: &str) -> Result<Self, PlotError> {
        match text.trim().to_ascii_lowercase().as_str() {
            "dot" | "o" | "circle" => Ok(MarkerShape::Dot),
            "cross" | "x" => Ok(MarkerShape::Cross),
            "plus" | "+" => Ok(MarkerShape::Plus),
            "star" | "*" => Ok(MarkerShape::Star),
            "triangle" | "^" => Ok(MarkerShape::Triangle),
            "square" | "s" => Ok(MarkerShape::Square),
            _ => Err(PlotError::BadName {
                what: "marker shape",
                text: text.to_string(),
                known: Self::NAMES.join(", "),
            }),
        }
    }
}

/// A line through points: `D = 2` for [`Figure2d`](super::Figure2d), `D = 3` for
/// [`Figure3d`](super::Figure3d). Non-finite points are dropped and the line breaks there.
#[derive(Debug, Clone, PartialEq)]
pub struct Series<const D: usize> {
    /// Legend entry (none: not in the legend).
    pub label: Option<String>,
    /// The points, in data units.
    pub points: Vec<[f64; D]>,
    /// Solid, dashed or dotted.
    pub style: LineStyle,
    /// Colour (none: the next colour of the figure's cycle).
    pub color: Option<Color>,
    /// Line width in pixels.
    pub width: u32,
}

/// A 2D series.
pub type Series2d = Series<2>;
/// A 3D series.
pub type Series3d = Series<3>;

impl<const D: usize> Series<D> {
    /// A solid, unlabelled series of `points`, coloured from the cycle, 2 px wide.
    pub fn new(points: impl IntoIterator<Item = [f64; D]>) -> Self {
        Series {
            label: None,
            points: points.into_iter().collect(),
            style: LineStyle::Solid,
            color: None,
            width: 2,
        }
    }

    /// Set the legend label.
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }

    /// Set the line style.
    pub fn style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }

    /// Set the colour.
    pub fn color(mut self, color: Color) -> Self {
        self.color = Some(color);
        self
    }

    /// Set the line width in pixels.
    pub fn width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }
}

impl Series<2> {
    /// A series from columns of x and y values (of equal length).
    pub fn xy(xs: &[f64], ys: &[f64]) -> Result<Self, PlotError> {
        columns_match("series", &[xs.len(), ys.len()])?;
        Ok(Series::new(xs.iter().zip(ys).map(|(&x, &y)| [x, y])))
    }
}

impl Series<3> {
    /// A series from columns of x, y and z values (of equal length).
    pub fn xyz(xs: &[f64], ys: &[f64], zs: &[f64]) -> Result<Self, PlotError> {
        columns_match("series", &[xs.len(), ys.len(), zs.len()])?;
        Ok(Series::new(xs.iter().zip(ys).zip(zs).map(|((&x, &y), &z)| [x, y, z])))
    }
}

/// Symbols at points (no line): initial point, burns, the chief. Non-finite points are
/// dropped.
#[derive(Debug, Clone, PartialEq)]
pub struct Markers<const D: usize> {
    /// Legend entry (none: not in the legend).
    pub label: Option<String>,
    /// The points, in data units.
    pub points: Vec<[f64; D]>,
    /// The symbol.
    pub shape: MarkerShape,
    /// Colour (none: black).
    pub color: Option<Color>,
    /// Symbol size (radius) in pixels.
    pub size: u32,
}

/// 2D markers.
pub type Markers2d = Markers<2>;
/// 3D markers.
pub type Markers3d = Markers<3>;

impl<const D: usize> Markers<D> {
    /// Unlabelled black dots of radius 5 px at `points`.
    pub fn new(points: impl IntoIterator<Item = [f64; D]>) -> Self {
        Markers {
            label: None,
            points: points.into_iter().collect(),
            shape: MarkerShape::Dot,
            color: None,
            size: 5,
        }
    }

    /// Set the legend label.
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }

    /// Set the symbol.
    pub fn shape(mut self, shape: MarkerShape) -> Self {
        self.shape = shape;
        self
    }

    /// Set the colour.
    pub fn color(mut self, color: Color) -> Self {
        self.color = Some(color);
        self
    }

    /// Set the symbol size (radius) in pixels.
    pub fn size(mut self, size: u32) -> Self {
        self.size = size;
        self
    }
}

impl Markers<2> {
    /// Markers from columns of x and y values (of equal length).
    pub fn xy(xs: &[f64], ys: &[f64]) -> Result<Self, PlotError> {
        columns_match("markers", &[xs.len(), ys.len()])?;
        Ok(Markers::new(xs.iter().zip(ys).map(|(&x, &y)| [x, y])))
    }
}

impl Markers<3> {
    /// Markers from columns of x, y and z values (of equal length).
    pub fn xyz(xs: &[f64], ys: &[f64], zs: &[f64]) -> Result<Self, PlotError> {
        columns_match("markers", &[xs.len(), ys.len(), zs.len()])?;
        Ok(Markers::new(xs.iter().zip(ys).zip(zs).map(|((&x, &y), &z)| [x, y, z])))
    }
}

/// A vertical line across the plot at `x` (burn times on time plots). Its `x` is included
/// in the automatic x range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VLine {
    /// Position in x data units.
    pub x: f64,
    /// Line style (default dotted).
    pub style: LineStyle,
    /// Colour (default grey).
    pub color: Color,
}

impl VLine {
    /// A dotted grey line at `x`.
    pub fn new(x: f64) -> Self {
        VLine { x, style: LineStyle::Dotted, color: Color::GRAY }
    }

    /// Set the style.
    pub fn style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }

    /// Set the colour.
    pub fn color(mut self, color: Color) -> Self {
        self.color = color;
        self
    }
}

fn columns_match(what: &'static str, lens: &[usize]) -> Result<(), PlotError> {
    if lens.windows(2).any(|w| w[0] != w[1]) {
        return Err(PlotError::LengthMismatch {
            what,
            lengths: lens.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", "),
        });
    }
    Ok(())
}
