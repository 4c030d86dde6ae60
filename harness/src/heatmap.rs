//! Heat maps: a grid of coloured cells over two axes, optionally with text in
//! the cells, contour lines with a legend and a colour bar, one or more
//! panels side by side in one PNG. The sweep's loss-of-control map and the
//! kinematics Omega map are both drawn here; their colour scales live here
//! too, so that a cell and its colour bar always agree.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plot::{write_png, PlotError};

/// A colour scale over `t` in [0, 1] (clamped; NaN takes the colour of 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ColourScale {
    /// A perceptual blue-green-yellow scale (viridis' control points).
    Viridis,
    /// Green (0, good) through yellow to red (1, bad).
    GreenRed,
}

impl ColourScale {
    pub fn colour(self, t: f64) -> RGBColor {
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        };
        match self {
            ColourScale::Viridis => viridis(t),
            ColourScale::GreenRed => green_red(t),
        }
    }
}

fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 6] = [
        (68, 1, 84),
        (65, 68, 135),
        (42, 120, 142),
        (34, 168, 132),
        (122, 209, 81),
        (253, 231, 37),
    ];
    let s = t * (STOPS.len() - 1) as f64;
    let k = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - k as f64;
    let lerp = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

fn green_red(t: f64) -> RGBColor {
    if t < 0.5 {
        RGBColor((60.0 + 390.0 * t) as u8, 180, 80)
    } else {
        RGBColor(
            250,
            (180.0 - 300.0 * (t - 0.5)) as u8,
            (80.0 - 100.0 * (t - 0.5)) as u8,
        )
    }
}

/// `c` moved towards white by `amount` (0: unchanged, 1: white).
pub fn fade(c: RGBColor, amount: f64) -> RGBColor {
    let f = |v: u8| (v as f64 + (255.0 - v as f64) * amount).round() as u8;
    RGBColor(f(c.0), f(c.1), f(c.2))
}

/// One axis of the cell grid: cell centres `first, first + step, .., last`.
#[derive(Clone, Debug)]
pub struct Axis {
    /// The axis title.
    pub desc: String,
    pub first: f64,
    pub last: f64,
    pub step: f64,
    pub ticks: Ticks,
}

impl Axis {
    /// Cells `0..count` at unit spacing, each labelled with its entry of `labels`.
    pub fn cells(desc: &str, labels: Vec<String>) -> Axis {
        Axis {
            desc: desc.to_string(),
            first: 0.0,
            last: labels.len().saturating_sub(1) as f64,
            step: 1.0,
            ticks: Ticks::PerCell(labels),
        }
    }

    /// The drawn range: half a cell beyond the first and the last centre.
    fn range(&self) -> std::ops::Range<f64> {
        (self.first - self.step / 2.0)..(self.last + self.step / 2.0)
    }
}

/// Where an axis has its tick labels.
#[derive(Clone, Debug)]
pub enum Ticks {
    /// Round numbers of the axis' own values, chosen by the plotting library.
    Auto,
    /// A label at the centre of each cell (at most 12 shown).
    PerCell(Vec<String>),
}

/// The most cell labels an axis shows.
const MAX_CELL_TICKS: usize = 12;

/// One cell: its centre in axis values, its colour, optional text.
#[derive(Clone, Debug)]
pub struct Cell {
    pub centre: (f64, f64),
    pub colour: RGBColor,
    pub text: Option<String>,
}

/// A contour line of a value grid over the cells, with its legend entry.
#[derive(Clone, Debug)]
pub struct Contour {
    /// Row-major over the axes (`x` inner), one value per grid point; NaN
    /// where undefined.
    pub values: Vec<f64>,
    pub level: f64,
    pub colour: RGBColor,
    pub width: u32,
    pub label: String,
}

/// A vertical colour bar beside the panel: the scale from 0 to `max`, five
/// labels, and an optional marked value.
#[derive(Clone, Debug)]
pub struct ColourBar {
    pub scale: ColourScale,
    pub max: f64,
    /// Appended to each label.
    pub unit: &'static str,
    pub mark: Option<(f64, RGBColor)>,
}

/// Font sizes (px) and margins of a panel.
#[derive(Clone, Copy, Debug)]
pub struct Style {
    pub caption: u32,
    pub margin: u32,
    pub x_label_area: u32,
    pub y_label_area: u32,
    pub tick_labels: u32,
    pub axis_desc: u32,
    pub cell_text: u32,
    pub legend: u32,
}

/// One heat map: cells over two axes, contours, an optional colour bar.
#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    /// Drawn in order, each cell's text right after it.
    pub cells: Vec<Cell>,
    pub contours: Vec<Contour>,
    pub colour_bar: Option<ColourBar>,
    pub style: Style,
}

/// Panels side by side under an optional title `(text, font size)`.
#[derive(Clone, Debug)]
pub struct Figure {
    pub size: (u32, u32),
    pub title: Option<(String, u32)>,
    pub panels: Vec<Panel>,
}

/// Width (px) a colour bar takes at the right of its panel.
const BAR_WIDTH: u32 = 130;

/// Draws `figure` into a PNG at `path`.
pub fn write(path: &Path, figure: &Figure) -> Result<(), PlotError> {
    write_png(path, figure.size, |buf| {
        let root = BitMapBackend::with_buffer(buf, figure.size).into_drawing_area();
        root.fill(&WHITE)?;
        let root = match &figure.title {
            Some((title, size)) => root.titled(title, ("sans-serif", *size))?,
            None => root,
        };
        let areas = root.split_evenly((1, figure.panels.len().max(1)));
        for (area, panel) in areas.iter().zip(&figure.panels) {
            draw_panel(area, panel)?;
        }
        root.present()?;
        Ok(())
    })
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

fn draw_panel(area: &Area<'_>, p: &Panel) -> Result<(), Box<dyn std::error::Error>> {
    let (chart_area, bar_area) = match &p.colour_bar {
        Some(_) => {
            let (a, b) = area.split_horizontally(area.dim_in_pixel().0 - BAR_WIDTH);
            (a, Some(b))
        }
        None => (area.clone(), None),
    };
    let s = &p.style;
    let mut chart = ChartBuilder::on(&chart_area)
        .caption(&p.title, ("sans-serif", s.caption))
        .margin(s.margin)
        .x_label_area_size(s.x_label_area)
        .y_label_area_size(s.y_label_area)
        .build_cartesian_2d(p.x.range(), p.y.range())?;
    let x_fmt = cell_label_formatter(&p.x);
    let y_fmt = cell_label_formatter(&p.y);
    let mut mesh = chart.configure_mesh();
    mesh.disable_mesh()
        .x_desc(&p.x.desc)
        .y_desc(&p.y.desc)
        .label_style(("sans-serif", s.tick_labels))
        .axis_desc_style(("sans-serif", s.axis_desc));
    if let Ticks::PerCell(labels) = &p.x.ticks {
        mesh.x_labels(labels.len().min(MAX_CELL_TICKS))
            .x_label_formatter(&x_fmt);
    }
    if let Ticks::PerCell(labels) = &p.y.ticks {
        mesh.y_labels(labels.len().min(MAX_CELL_TICKS))
            .y_label_formatter(&y_fmt);
    }
    mesh.draw()?;

    let (hx, hy) = (p.x.step / 2.0, p.y.step / 2.0);
    for c in &p.cells {
        let (x, y) = c.centre;
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x - hx, y - hy), (x + hx, y + hy)],
            c.colour.filled(),
        )))?;
        if let Some(text) = &c.text {
            chart.draw_series(std::iter::once(Text::new(
                text.clone(),
                (x - 0.22 * p.x.step, y + 0.12 * p.y.step),
                ("sans-serif", s.cell_text).into_font(),
            )))?;
        }
    }

    let nx = ((p.x.last - p.x.first) / p.x.step).round() as usize + 1;
    let ny = ((p.y.last - p.y.first) / p.y.step).round() as usize + 1;
    let to_plot = |(i, j): (f64, f64)| (p.x.first + i * p.x.step, p.y.first + j * p.y.step);
    for c in &p.contours {
        let style = ShapeStyle::from(&c.colour).stroke_width(c.width);
        let segments = contour(&c.values, nx, ny, c.level);
        chart
            .draw_series(
                segments
                    .into_iter()
                    .map(move |(a, b)| PathElement::new(vec![to_plot(a), to_plot(b)], style)),
            )?
            .label(c.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    if !p.contours.is_empty() {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", s.legend))
            .draw()?;
    }
    if let (Some(bar), Some(area)) = (&p.colour_bar, bar_area) {
        draw_colour_bar(&area, bar, s)?;
    }
    Ok(())
}

/// The tick formatter of a `PerCell` axis: a cell's label at its centre,
/// nothing between cells.
fn cell_label_formatter(axis: &Axis) -> impl Fn(&f64) -> String + '_ {
    move |v: &f64| match &axis.ticks {
        Ticks::PerCell(labels) => {
            let k = (v - axis.first) / axis.step;
            labels
                .get(k.round() as usize)
                .filter(|_| (k - k.round()).abs() < 1e-6)
                .cloned()
                .unwrap_or_default()
        }
        Ticks::Auto => format!("{v}"),
    }
}

fn draw_colour_bar(
    area: &Area<'_>,
    bar: &ColourBar,
    s: &Style,
) -> Result<(), Box<dyn std::error::Error>> {
    const SWATCH: i32 = 24;
    let area = area.margin(60, 60, 20, 50);
    let steps = area.dim_in_pixel().1.max(1) as i32;
    for k in 0..steps {
        let t = 1.0 - k as f64 / (steps - 1).max(1) as f64;
        area.draw(&Rectangle::new(
            [(0, k), (SWATCH, k + 1)],
            bar.scale.colour(t).filled(),
        ))?;
    }
    area.draw(&Rectangle::new(
        [(0, 0), (SWATCH, steps)],
        BLACK.stroke_width(1),
    ))?;
    let font = ("sans-serif", s.legend).into_font();
    for k in 0..=4 {
        let v = bar.max * (4 - k) as f64 / 4.0;
        let y = (k as f64 / 4.0 * (steps - 1) as f64) as i32;
        area.draw(&Text::new(
            format!("{v:.1}{}", bar.unit),
            (SWATCH + 6, y - 7),
            font.clone(),
        ))?;
    }
    if let Some((v, colour)) = bar.mark {
        let y = ((1.0 - v / bar.max) * (steps - 1) as f64) as i32;
        area.draw(&PathElement::new(
            vec![(0, y), (SWATCH, y)],
            colour.stroke_width(3),
        ))?;
    }
    Ok(())
}

/// A line segment in fractional grid coordinates.
pub type Segment = ((f64, f64), (f64, f64));

/// Marching squares over a row-major grid (`na` columns, `nb` rows) at
/// `level`, in fractional grid coordinates. Cells with a NaN corner are
/// skipped.
pub fn contour(values: &[f64], na: usize, nb: usize, level: f64) -> Vec<Segment> {
    let mut out = Vec::new();
    if values.len() < na * nb {
        return out;
    }
    let v = |i: usize, j: usize| values[j * na + i] - level;
    for j in 0..nb.saturating_sub(1) {
        for i in 0..na.saturating_sub(1) {
            // Corners counter-clockwise; edges between consecutive corners.
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let vals = corners.map(|(a, b)| v(a, b));
            if vals.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let mut pts: [(f64, f64); 4] = [(0.0, 0.0); 4];
            let mut n = 0;
            for e in 0..4 {
                let (p, q) = (e, (e + 1) % 4);
                let (vp, vq) = (vals[p], vals[q]);
                if (vp < 0.0) != (vq < 0.0) {
                    let t = vp / (vp - vq);
                    let (a, b) = (corners[p], corners[q]);
                    pts[n] = (
                        a.0 as f64 + t * (b.0 as f64 - a.0 as f64),
                        a.1 as f64 + t * (b.1 as f64 - a.1 as f64),
                    );
                    n += 1;
                }
            }
            if n >= 2 {
                out.push((pts[0], pts[1]));
            }
            if n == 4 {
                out.push((pts[2], pts[3]));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contour_of_a_ramp_is_a_straight_line() {
        // f = i on a 5x3 grid: the level 1.5 crosses every row between i = 1 and 2.
        let vals: Vec<f64> = (0..3).flat_map(|_| (0..5).map(|i| i as f64)).collect();
        let segs = contour(&vals, 5, 3, 1.5);
        assert_eq!(segs.len(), 2);
        for (p, q) in segs {
            assert!((p.0 - 1.5).abs() < 1e-12 && (q.0 - 1.5).abs() < 1e-12);
        }
    }

    #[test]
    fn contour_skips_undefined_cells_and_short_grids() {
        let mut vals: Vec<f64> = (0..3).flat_map(|_| (0..5).map(|i| i as f64)).collect();
        vals[1] = f64::NAN;
        assert_eq!(contour(&vals, 5, 3, 1.5).len(), 1);
        assert!(contour(&vals[..4], 5, 3, 1.5).is_empty());
    }

    #[test]
    fn colour_scales_run_from_their_first_to_their_last_colour() {
        assert_eq!(ColourScale::Viridis.colour(0.0), RGBColor(68, 1, 84));
        assert_eq!(ColourScale::Viridis.colour(1.0), RGBColor(253, 231, 37));
        assert_eq!(ColourScale::Viridis.colour(0.2), RGBColor(65, 68, 135));
        assert_eq!(ColourScale::GreenRed.colour(0.0), RGBColor(60, 180, 80));
        assert_eq!(ColourScale::GreenRed.colour(1.0), RGBColor(250, 30, 30));
        // Out of range and NaN are clamped, never wrap.
        assert_eq!(ColourScale::GreenRed.colour(2.0), RGBColor(250, 30, 30));
        assert_eq!(ColourScale::Viridis.colour(f64::NAN), RGBColor(68, 1, 84));
        assert_eq!(fade(RGBColor(0, 100, 255), 0.5), RGBColor(128, 178, 255));
    }

    #[test]
    fn a_cell_axis_labels_cell_centres_only() {
        let axis = Axis::cells("a", vec!["0.500".into(), "1.000".into()]);
        assert_eq!(axis.range(), -0.5..1.5);
        let f = cell_label_formatter(&axis);
        assert_eq!(f(&1.0), "1.000");
        assert_eq!(f(&0.5), "");
        assert_eq!(f(&3.0), "");
    }

    /// The decoded RGB pixels and width of a PNG.
    fn pixels(path: &Path) -> (Vec<u8>, usize) {
        let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
        let mut reader = png::Decoder::new(file).read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        (buf, info.width as usize)
    }

    #[test]
    fn cells_are_drawn_where_their_axis_puts_them() {
        let dir = std::env::temp_dir().join(format!("harness-heatmap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("cells.png");
        let colours = [
            RGBColor(200, 0, 0),
            RGBColor(0, 160, 0),
            RGBColor(0, 0, 200),
        ];
        let style = Style {
            caption: 12,
            margin: 10,
            x_label_area: 30,
            y_label_area: 40,
            tick_labels: 10,
            axis_desc: 10,
            cell_text: 10,
            legend: 10,
        };
        // Three cells in one row over x = 10, 20, 30: the middle one spans
        // the middle third of the plotting area, which holds the image centre.
        let panel = Panel {
            title: String::new(),
            x: Axis {
                desc: "x".into(),
                first: 10.0,
                last: 30.0,
                step: 10.0,
                ticks: Ticks::Auto,
            },
            y: Axis::cells("y", vec!["only".into()]),
            cells: (0..3)
                .map(|k| Cell {
                    centre: (10.0 + 10.0 * k as f64, 0.0),
                    colour: colours[k],
                    text: None,
                })
                .collect(),
            contours: Vec::new(),
            colour_bar: None,
            style,
        };
        let (w, h) = (600usize, 300usize);
        let figure = Figure {
            size: (w as u32, h as u32),
            title: None,
            panels: vec![panel],
        };
        write(&path, &figure).unwrap();
        let (px, width) = pixels(&path);
        assert_eq!(width, w);
        let at = |x: usize, y: usize| {
            let k = 3 * (y * w + x);
            RGBColor(px[k], px[k + 1], px[k + 2])
        };
        assert_eq!(at(w / 2, h / 2), colours[1]);
        // Left of centre by a third of the plot: the first cell; right: the last.
        assert_eq!(at(w / 2 - w / 4, h / 2), colours[0]);
        assert_eq!(at(w / 2 + w / 4, h / 2), colours[2]);
        // The corners are outside the plot: background.
        assert_eq!(at(2, 2), WHITE);
    }

    #[test]
    fn a_figure_is_written_as_png() {
        let dir = std::env::temp_dir().join(format!("harness-heatmap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("map.png");
        // Small fonts for a small figure.
        let style = Style {
            caption: 11,
            margin: 6,
            x_label_area: 30,
            y_label_area: 40,
            tick_labels: 9,
            axis_desc: 10,
            cell_text: 9,
            legend: 10,
        };
        let cells = (0..6)
            .map(|k| Cell {
                centre: ((k % 3) as f64, (k / 3) as f64),
                colour: ColourScale::GreenRed.colour(k as f64 / 5.0),
                text: Some(format!("{k}/5")),
            })
            .collect();
        let panel = Panel {
            title: "rates".into(),
            x: Axis::cells("x", vec!["1".into(), "2".into(), "3".into()]),
            y: Axis::cells("y", vec!["a".into(), "b".into()]),
            cells,
            contours: vec![Contour {
                values: (0..6).map(|k| (k % 3) as f64).collect(),
                level: 0.5,
                colour: BLACK,
                width: 2,
                label: "x = 1.5".into(),
            }],
            colour_bar: Some(ColourBar {
                scale: ColourScale::GreenRed,
                max: 1.0,
                unit: "",
                mark: Some((0.5, BLACK)),
            }),
            style,
        };
        let figure = Figure {
            size: (700, 400),
            title: Some(("two panels".into(), 20)),
            panels: vec![panel.clone(), panel],
        };
        write(&path, &figure).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        // Width and height in the IHDR chunk.
        assert_eq!(&bytes[16..24], &[0, 0, 2, 188, 0, 0, 1, 144]);
        assert!(matches!(
            write(&dir.join("missing/map.png"), &figure),
            Err(PlotError::Create(_))
        ));
    }
}
