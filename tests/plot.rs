//! SVG figures: what the files contain, equal aspect, 3D and grids, errors, atomic
//! writes, and `plot(#{...})` through the engine.

use crate::common::{scratch, Scratch};
use relmo::plot::{
    render_svg, resolve_in, write_svg, Figure2d, Figure3d, Grid, LineStyle, MarkerShape, Markers,
    PlotError, Series, VLine,
};
use relmo::script::{Relmo, Settings};
use rhai::Scope;
use std::path::{Path, PathBuf};

/// A folder inside a fresh scratch folder, not created yet (the writers create it on demand).
fn out_dir(scratch: &Scratch) -> PathBuf {
    scratch.join("out")
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into()).collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

fn ellipse(n: usize, a: f64, b: f64) -> Vec<[f64; 2]> {
    (0..=n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            [a * t.cos(), b * t.sin()]
        })
        .collect()
}

fn two_series_figure() -> Figure2d {
    Figure2d::new("Relative orbit, 3 orbits")
        .x_label("y [km]")
        .y_label("x [km]")
        .series(Series::new(ellipse(400, 2.0, 1.0)).label("mode 1"))
        .series(Series::new(ellipse(400, 1.0, 0.5)).label("mode 6").style(LineStyle::Dashed))
        .markers(Markers::new([[2.0, 0.0]]).label("initial point").shape(MarkerShape::Dot))
        .markers(Markers::new([[-2.0, 0.0]]).label("mid-orbit").shape(MarkerShape::Cross))
        .markers(Markers::new([[0.0, 0.0]]).label("chief").shape(MarkerShape::Star))
        .markers(Markers::new([[0.0, 1.0]]).label("start").shape(MarkerShape::Triangle))
        .vlines([-1.0, 1.0])
}

/// The `points` attribute of every `<polyline>` with stroke `color` (upper-case hex).
fn polylines(svg: &str, color: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .filter(|el| {
            el.split("/>").next().is_some_and(|e| e.contains(&format!("stroke=\"{color}\"")))
        })
        .filter_map(|el| {
            let pts = el.split("points=\"").nth(1)?.split('"').next()?;
            Some(
                pts.split_whitespace()
                    .filter_map(|p| {
                        let (x, y) = p.split_once(',')?;
                        Some((x.parse().ok()?, y.parse().ok()?))
                    })
                    .collect(),
            )
        })
        .collect()
}

/// How many `<polyline>` elements with stroke `color` carry the attribute text `attr`.
fn elements_with(svg: &str, color: &str, attr: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|el| el.split("/>").next())
        .filter(|e| e.contains(&format!("stroke=\"{color}\"")) && e.contains(attr))
        .count()
}

#[test]
fn curves_are_written_at_sub_pixel_precision() {
    // plotters' SVG backend rounds to whole pixels, which draws a circle as a staircase;
    // relmo writes curve vertices with fractional coordinates, in 2D, 3D and grid panels.
    let circle = ellipse(400, 1.0, 1.0);
    let fig2 = Figure2d::new("circle").series(Series::new(circle.clone())).equal_aspect(true);
    let circle3: Vec<[f64; 3]> = circle.iter().map(|p| [p[0], p[1], 0.3 * p[0]]).collect();
    let fig3 = Figure3d::new("circle 3d").series(Series::new(circle3));
    let grid = Grid::new("grid", 1, 2)
        .panel(Figure2d::new("a").series(Series::new(circle.clone())))
        .panel(Figure2d::new("b").series(Series::new(circle.clone())));
    for svg in [render_svg(&fig2).unwrap(), render_svg(&fig3).unwrap(), render_svg(&grid).unwrap()]
    {
        assert!(!svg.contains("@@relmo-path"), "a placeholder was left in the document");
        let curves: Vec<Vec<(f64, f64)>> =
            polylines(&svg, "#1F77B4").into_iter().filter(|p| p.len() > 50).collect();
        assert!(!curves.is_empty(), "no curve found");
        for curve in &curves {
            let fractional = curve
                .iter()
                .filter(|p| p.0.fract().abs() > 1e-9 || p.1.fract().abs() > 1e-9)
                .count();
            assert!(
                fractional * 2 > curve.len(),
                "{fractional} of {} vertices have fractional coordinates",
                curve.len()
            );
        }
    }
    // In the 2D figure the vertices lie on the circle to sub-pixel accuracy: the distance
    // from the centre varies by far less than the half pixel that rounding would give.
    let fig = fig2.clone();
    let layout = fig.layout().unwrap();
    let (cx, cy) = layout.to_pixel(0.0, 0.0);
    let (rx, _) = layout.to_pixel(1.0, 0.0);
    let svg = render_svg(&fig).unwrap();
    let curve = polylines(&svg, "#1F77B4").into_iter().max_by_key(|p| p.len()).unwrap();
    let worst =
        curve.iter().map(|p| ((p.0 - cx).hypot(p.1 - cy) - (rx - cx)).abs()).fold(0.0, f64::max);
    // Tolerance: the 2-decimal output (0.005 px) plus the chord sag of 400 segments.
    assert!(worst < 0.05, "vertex off the circle by {worst} px");
}

#[test]
fn a_2d_figure_holds_title_labels_legend_lines_and_markers() {
    let tmp = scratch("plot-fig2d");
    let dir = out_dir(&tmp);
    let path = write_svg(&two_series_figure(), dir.join("fig.svg")).unwrap();
    assert_eq!(path, dir.join("fig.svg"));
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "not an SVG document");
    // Balanced elements: each is self-closing (one `<`) or opened and closed (two `<`).
    let elements = svg.matches("/>").count() + svg.matches("</").count();
    assert_eq!(svg.matches('<').count(), elements + svg.matches("</").count(), "unbalanced tags");
    for text in ["Relative orbit, 3 orbits", "y [km]", "x [km]", "mode 1", "mode 6"] {
        assert!(
            svg.contains(&format!(">\n{text}\n<")) || svg.contains(text),
            "missing text {text}"
        );
    }
    for text in ["initial point", "mid-orbit", "chief", "start"] {
        assert!(svg.contains(text), "missing legend entry {text}");
    }
    // Series 1 is one solid polyline (plus its legend sample) in the first cycle colour;
    // series 2 is dashed: one polyline with a dash pattern in the second colour.
    let s1 = polylines(&svg, "#1F77B4");
    assert_eq!(s1.len(), 2, "series 1: orbit + legend sample");
    assert!(s1.iter().any(|p| p.len() > 100));
    let s2 = polylines(&svg, "#FF7F0E");
    assert_eq!(s2.len(), 2, "series 2: orbit + legend sample");
    assert_eq!(elements_with(&svg, "#FF7F0E", "stroke-dasharray=\"10,6\""), 2, "dashed, width 2");
    // Markers: a circle (dot), a polygon star (10 vertices) and triangle (3), cross lines.
    assert!(svg.contains("<circle"));
    let polygons: Vec<usize> = svg
        .split("<polygon")
        .skip(1)
        .filter_map(|el| el.split("points=\"").nth(1)?.split('"').next())
        .map(|pts| pts.split_whitespace().count())
        .collect();
    assert!(polygons.contains(&10), "star: {polygons:?}");
    assert!(polygons.contains(&3), "triangle: {polygons:?}");
    // Vertical lines: dotted grey lines.
    assert_eq!(polylines(&svg, "#808080").len(), 2);
    assert_eq!(elements_with(&svg, "#808080", "stroke-dasharray=\"1,3\""), 2);
    assert_eq!(files_in(&dir), vec!["fig.svg".to_string()], "no temporary file remains");
}

#[test]
fn rewriting_replaces_the_file_atomically() {
    let tmp = scratch("plot-rewrite");
    let dir = out_dir(&tmp);
    let path = dir.join("fig.svg");
    write_svg(&two_series_figure(), &path).unwrap();
    let before = std::fs::read_to_string(&path).unwrap();
    let other = Figure2d::new("Second version").series(Series::new([[0.0, 0.0], [1.0, 1.0]]));
    write_svg(&other, &path).unwrap();
    let after = std::fs::read_to_string(&path).unwrap();
    assert_ne!(before, after);
    assert!(after.contains("Second version") && !after.contains("mode 6"));
    assert_eq!(files_in(&dir), vec!["fig.svg".to_string()]);
    // A failing render leaves the old file untouched and adds nothing.
    let bad = Figure2d::new("bad").series(Series::new([[f64::NAN, 1.0]]));
    assert!(write_svg(&bad, &path).is_err());
    assert_eq!(std::fs::read_to_string(&path).unwrap(), after);
    assert_eq!(files_in(&dir), vec!["fig.svg".to_string()]);
}

#[test]
fn equal_aspect_gives_the_same_pixel_scale_on_both_axes() {
    // A unit square next to a long thin ellipse: without equal aspect the square is
    // stretched; with it, the square is square in pixels.
    let fig = Figure2d::new("equal")
        .series(Series::new(ellipse(200, 10.0, 1.0)))
        .series(Series::new([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]))
        .legend(false)
        .equal_aspect(true);
    let layout = fig.layout().unwrap();
    let (sx, sy) = layout.scale();
    // Tolerance: exact up to floating point (the smaller range is widened analytically).
    assert!((sx - sy).abs() < 1e-9 * sx, "scales {sx} and {sy}");
    // The data still fits.
    assert!(layout.x_range.0 <= -10.0 && layout.x_range.1 >= 10.0);
    assert!(layout.y_range.0 <= -1.0 && layout.y_range.1 >= 1.0);
    // In the SVG the square's polyline spans the same number of pixels both ways
    // (within 1 px of rounding).
    let svg = render_svg(&fig).unwrap();
    let square = polylines(&svg, "#FF7F0E");
    assert_eq!(square.len(), 1);
    let xs: Vec<f64> = square[0].iter().map(|p| p.0).collect();
    let ys: Vec<f64> = square[0].iter().map(|p| p.1).collect();
    let w =
        xs.iter().cloned().fold(f64::MIN, f64::max) - xs.iter().cloned().fold(f64::MAX, f64::min);
    let h =
        ys.iter().cloned().fold(f64::MIN, f64::max) - ys.iter().cloned().fold(f64::MAX, f64::min);
    assert!(w > 20.0 && (w - h).abs() <= 1.0, "square is {w} x {h} px");
    let (px0, py0) = layout.to_pixel(0.0, 0.0);
    assert!(square[0].iter().any(|p| (p.0 - px0).abs() <= 1.0 && (p.1 - py0).abs() <= 1.0));

    // Without equal aspect the same square is clearly not square.
    let stretched = fig.clone().equal_aspect(false);
    let (sx, sy) = stretched.layout().unwrap().scale();
    assert!(sy > 3.0 * sx);
}

#[test]
fn the_legend_avoids_the_data() {
    // Data fills the upper right; the legend goes to another corner.
    let fig = Figure2d::new("corner")
        .series(Series::new((0..50).map(|i| [1.0 - 0.01 * i as f64, 1.0])).label("top edge"))
        .series(Series::new([[0.0, 0.0], [0.1, 0.05]]).label("low"));
    let layout = fig.layout().unwrap();
    let (lx, ly) = layout.legend_at.unwrap();
    assert!(lx < layout.plot.left + layout.plot.width() / 2 || ly > layout.plot.top + 50);
    // Data through every corner: the legend goes outside the plot.
    let full = Figure2d::new("full")
        .series(Series::new([[0.0, 0.0], [1.0, 1.0]]).label("diagonal"))
        .series(Series::new([[0.0, 1.0], [1.0, 0.0]]).label("anti-diagonal"))
        .series(Series::new([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]));
    let layout = full.layout().unwrap();
    assert!(layout.legend_at.unwrap().0 > layout.plot.right);
}

#[test]
fn a_3d_figure_and_a_2x3_grid_are_written() {
    let tmp = scratch("plot-fig3d");
    let dir = out_dir(&tmp);
    let helix: Vec<[f64; 3]> = (0..500)
        .map(|i| {
            let t = i as f64 * 0.05;
            [t.cos(), t.sin(), 0.1 * t]
        })
        .collect();
    let fig = Figure3d::new("Halo-like helix")
        .labels("x [km]", "y [km]", "z [km]")
        .series(Series::new(helix).label("deputy"))
        .markers(Markers::new([[0.0, 0.0, 0.0]]).label("chief").shape(MarkerShape::Star))
        .view(25.0, 40.0)
        .equal_aspect(true);
    let path = write_svg(&fig, dir.join("helix.svg")).unwrap();
    let svg = std::fs::read_to_string(path).unwrap();
    for text in ["Halo-like helix", "x [km]", "y [km]", "z [km]", "deputy", "chief"] {
        assert!(svg.contains(text), "missing {text}");
    }
    assert!(polylines(&svg, "#1F77B4").iter().any(|p| p.len() > 100));

    let mut grid = Grid::new("Modal constants vs time", 2, 3);
    for k in 1..=6 {
        let s =
            Series::new((0..200).map(|i| [i as f64 * 10.0, (k as f64 * i as f64 * 0.03).sin()]));
        grid = grid.panel(
            Figure2d::new(format!("c{k}"))
                .x_label("t [s]")
                .y_label(format!("c{k} [km]"))
                .series(s)
                .vlines([500.0, 1500.0])
                .legend(false),
        );
    }
    let path = write_svg(&grid, dir.join("grid.svg")).unwrap();
    let svg = std::fs::read_to_string(path).unwrap();
    assert!(svg.contains("Modal constants vs time"));
    for k in 1..=6 {
        assert!(svg.contains(&format!("c{k} [km]")), "panel {k}");
    }
    assert_eq!(polylines(&svg, "#1F77B4").len(), 6, "one line per panel");
    assert_eq!(files_in(&dir), vec!["grid.svg".to_string(), "helix.svg".to_string()]);
}

#[test]
fn cramped_figures_render_without_panicking() {
    let panel = Figure2d::new("a long panel title")
        .x_label("t [s]")
        .y_label("c [km]")
        .series(Series::new([[0.0, 0.0], [1.0, 1.0]]).label("a label longer than the panel"));
    let mut grid = Grid::new("tiny cells", 5, 5).size(200, 200);
    for _ in 0..25 {
        grid = grid.panel(panel.clone());
    }
    assert!(render_svg(&grid).is_ok());
    assert!(render_svg(&panel.clone().size(100, 100).equal_aspect(true)).is_ok());
    let flat = Figure3d::new("").series(Series::new([[1.0, 1.0, 1.0]])).size(100, 100);
    assert!(render_svg(&flat).is_ok());
    assert!(matches!(render_svg(&panel.size(50, 50)), Err(PlotError::BadValue { .. })));
}

#[test]
fn nan_points_are_dropped_and_break_the_line() {
    let fig = Figure2d::new("gap").series(Series::new([
        [0.0, 0.0],
        [1.0, 1.0],
        [f64::NAN, 2.0],
        [2.0, 2.0],
        [3.0, 1.0],
    ]));
    let svg = render_svg(&fig).unwrap();
    assert_eq!(polylines(&svg, "#1F77B4").len(), 2);
}

#[test]
fn bad_figures_give_the_documented_errors_and_write_nothing() {
    let tmp = scratch("plot-errors");
    let dir = out_dir(&tmp);
    let empty = Figure2d::new("Empty").series(Series::new(Vec::<[f64; 2]>::new()).label("nothing"));
    let err = write_svg(&empty, dir.join("a.svg")).unwrap_err();
    assert!(matches!(err, PlotError::Empty { .. }));
    assert_eq!(err.to_string(), "figure \"Empty\": series 1 (\"nothing\") has no points");

    let nan = Figure2d::new("NaN").series(Series::new([[f64::NAN, 0.0], [1.0, f64::INFINITY]]));
    let err = write_svg(&nan, dir.join("b.svg")).unwrap_err();
    assert!(matches!(err, PlotError::NotFinite { count: 2, .. }));
    assert!(err.to_string().contains("all 2 are NaN or infinite"), "{err}");

    let nothing = Figure2d::new("blank");
    assert!(matches!(write_svg(&nothing, dir.join("c.svg")), Err(PlotError::NothingToDraw { .. })));
    let bad_grid = Grid::new("g", 1, 1)
        .panel(Figure2d::new("1").series(Series::new([[0.0, 0.0]])))
        .panel(Figure2d::new("2").series(Series::new([[0.0, 0.0]])));
    assert!(matches!(write_svg(&bad_grid, dir.join("d.svg")), Err(PlotError::BadGrid { .. })));
    let bad_vline =
        Figure2d::new("v").series(Series::new([[0.0, 0.0]])).vline(VLine::new(f64::NAN));
    assert!(matches!(render_svg(&bad_vline), Err(PlotError::BadValue { .. })));
    assert!(matches!(Series::xy(&[1.0, 2.0], &[1.0]), Err(PlotError::LengthMismatch { .. })));
    assert!(!dir.exists(), "nothing created on error");

    for bad in ["../x.svg", "a/../../x.svg", "/tmp/x.svg", "", "x.png"] {
        let err = resolve_in(&dir, bad).unwrap_err();
        assert!(matches!(err, PlotError::BadPath { .. }), "{bad}: {err}");
    }
    assert!(resolve_in(&dir, "../x.svg").unwrap_err().to_string().contains("`..` is refused"));
    assert_eq!(resolve_in(&dir, "sub/fig").unwrap(), dir.join("sub/fig.svg"));
}

#[test]
fn twenty_thousand_points_are_thinned_to_what_the_pixels_show() {
    // Speed is for benchmarks; here the property behind it: 2 x 20k data points become far
    // fewer drawn vertices (points closer than 3 px are dropped), so the SVG stays small.
    let pts: Vec<[f64; 2]> = (0..20_000)
        .map(|i| {
            let t = i as f64 * 1e-3;
            [t.cos() * (1.0 + 0.1 * t), t.sin()]
        })
        .collect();
    let fig = Figure2d::new("20k")
        .series(Series::new(pts.clone()).label("spiral"))
        .series(Series::new(pts.iter().map(|p| [p[0] * 0.5, p[1] * 0.5])).style(LineStyle::Dashed));
    let svg = render_svg(&fig).unwrap();
    let vertices = svg.matches(',').count();
    println!("{vertices} drawn vertices");
    assert!(vertices < 10_000, "{vertices} drawn vertices for 40000 data points");
    assert!(svg.contains("spiral"));
}

fn engine(dir: &Path) -> Relmo {
    Relmo::new(Settings { out_dir: dir.to_path_buf(), ..Default::default() })
}

#[test]
fn plot_through_the_engine_writes_into_the_output_folder() {
    let tmp = scratch("plot-engine");
    let dir = out_dir(&tmp);
    let relmo = engine(&dir);
    let out = relmo
        .eval(
            "<t>",
            &mut Scope::new(),
            "plot(#{ file: \"a.svg\", series: [#{ x: [0, 1, 2], y: [0, 1, 4] }] })",
        )
        .unwrap();
    assert_eq!(out.into_string().unwrap(), dir.join("a.svg").display().to_string());
    assert!(std::fs::read_to_string(dir.join("a.svg")).unwrap().contains("<polyline"));

    // Vec columns, points, markers, vlines, styles, 3D and a grid.
    let code = r#"
        let xs = vec([0, 1, 2, 3]);
        let ys = vec([0, 1, 0, -1]);
        plot(#{ file: "b", title: "Drift mode", x_label: "y [km]", y_label: "x [km]", equal: true,
                series: [ #{ label: "mode 6", x: xs, y: ys, style: "dashed", color: "red", width: 3 },
                          #{ points: [[0, 0], [3, 1]] } ],
                markers: [ #{ label: "start", x: [0], y: [0], shape: "triangle" },
                           #{ label: "burns", x: 1, y: 1, color: "red" } ],
                vlines: [1.5, #{ x: 2.5, style: "dashed", color: "blue" }] });
        plot(#{ file: "c.svg", kind: "3d", title: "3d", view: [30, 45],
                series: [ #{ x: [0, 1, 2], y: [0, 1, 0], z: [0, 0.5, 1], label: "orbit" } ],
                markers: [ #{ points: [[0, 0, 0]], shape: "star" } ] });
        let panels = [];
        for k in 1..=6 { panels.push(#{ title: `c${k}`, series: [#{ x: [0, 1], y: [0, k] }], vlines: [0.5] }); }
        plot(#{ file: "d.svg", grid: [2, 3], title: "constants", panels: panels })
    "#;
    let _ = relmo.eval("<t>", &mut Scope::new(), code).unwrap();
    assert_eq!(files_in(&dir), ["a.svg", "b.svg", "c.svg", "d.svg"]);
    let b = std::fs::read_to_string(dir.join("b.svg")).unwrap();
    assert!(b.contains("Drift mode") && b.contains("mode 6") && b.contains("burns"));
    assert!(!polylines(&b, "#D62728").is_empty(), "red dashed series");
}

#[test]
fn plot_errors_are_positioned_and_name_the_problem() {
    let tmp = scratch("plot-engine-errors");
    let dir = out_dir(&tmp);
    let relmo = engine(&dir);
    let run = |code: &str| relmo.eval("<t>", &mut Scope::new(), code).unwrap_err();

    let err = run(
        "let x = 1;\nplot(#{ file: \"a.svg\", colour: \"red\", series: [#{ x: [0], y: [0] }] })",
    );
    assert_eq!(err.line, Some(2), "{err}");
    assert!(err.message.contains("unknown option `colour`"), "{}", err.message);

    let err = run("plot(#{ file: \"a.svg\", series: [#{ x: [0, 1], y: [0], labl: 1 }] })");
    assert!(err.message.contains("unknown option `labl`"), "{}", err.message);
    let err = run("plot(#{ file: \"a.svg\", series: [#{ x: [0, 1], y: [0] }] })");
    assert!(err.message.contains("same length, got 2, 1"), "{}", err.message);
    let err = run("plot(#{ file: \"../a.svg\", series: [#{ x: [0], y: [0] }] })");
    assert!(err.message.contains("`..` is refused"), "{}", err.message);
    let err = run("plot(#{ file: \"/tmp/a.svg\", series: [#{ x: [0], y: [0] }] })");
    assert!(err.message.contains("absolute paths are refused"), "{}", err.message);
    let err = run("plot(#{ file: \"a.svg\", series: [#{ x: [], y: [] }] })");
    assert!(err.message.contains("has no points"), "{}", err.message);
    let err = run("plot(#{ file: \"a.svg\", series: [#{ x: [0], y: [0], style: \"wavy\" }] })");
    assert!(err.message.contains("unknown line style \"wavy\""), "{}", err.message);
    let err = run("plot(#{ series: [#{ x: [0], y: [0] }] })");
    assert!(err.message.contains("missing option `file`"), "{}", err.message);
    let err = run("plot(#{ file: \"a.svg\", view: [1, 2], series: [#{ x: [0], y: [0] }] })");
    assert!(err.message.contains("unknown option `view`"), "{}", err.message);
    assert!(!dir.exists(), "nothing written on error");

    let doc = relmo.doc(Some("plot"));
    assert!(doc.contains("plot(options: Map) -> String") || doc.contains("plot("), "{doc}");
    for key in ["file", "kind", "equal", "vlines", "panels", "shape", "style"] {
        assert!(doc.contains(key), "doc lists `{key}`");
    }
}
