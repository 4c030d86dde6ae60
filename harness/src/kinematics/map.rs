//! A singularity map's files: the cells as CSV, and the heat map of min
//! Omega with the joint-limit boundary, the Omega_lim contour and the
//! det J = 0 line (drawn by [`crate::heatmap`]).

use std::io::Write;
use std::path::{Path, PathBuf};

use plotters::style::{RGBColor, BLACK};
use robot::{GridAxis, MapCell, MapSummary, Pose, POSE_AXES};

use crate::heatmap::{self, Axis, ColourBar, ColourScale, Contour, Figure, Panel, Style, Ticks};
use crate::plot::PlotError;

/// Why a map file was not written.
#[derive(Debug, thiserror::Error)]
pub enum MapOutputError {
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot draw {path}: {message}")]
    Plot { path: PathBuf, message: String },
}

/// A map as asked for: two axes, the pose that fixes the other two
/// coordinates, and the Omega threshold (deg) drawn as a contour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapGrid {
    pub x: GridAxis,
    pub y: GridAxis,
    pub at: Pose,
    pub omega_lim: f64,
}

/// A map as written: its grid, what it says, where it went.
#[derive(Clone, Copy, Debug)]
pub struct MapReport<'a> {
    pub grid: MapGrid,
    pub summary: MapSummary,
    pub csv: &'a Path,
    /// `None` when no PNG was asked for.
    pub png: Option<&'a Path>,
}

/// The CSV's columns, one row per cell.
pub const CSV_HEADER: &str =
    "x_m,z_m,theta_rad,psi_rad,min_omega_deg,min_pair,det_j,within_limits,limit_margin,reachable";

/// Writes `cells` as CSV (SI units, 9 decimals; empty where undefined).
pub fn write_csv(path: &Path, cells: &[MapCell]) -> Result<(), MapOutputError> {
    let io = |source| MapOutputError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::create(path).map_err(io)?;
    let mut w = std::io::BufWriter::new(file);
    let num = |v: f64| {
        if v.is_finite() {
            format!("{v:.9}")
        } else {
            String::new()
        }
    };
    let mut body = || -> std::io::Result<()> {
        writeln!(w, "{CSV_HEADER}")?;
        for c in cells {
            writeln!(
                w,
                "{:.9},{:.9},{:.9},{:.9},{},{},{},{},{},{}",
                c.x[0],
                c.x[1],
                c.x[2],
                c.x[3],
                num(c.min_omega),
                c.min_pair,
                num(c.det_j),
                c.within_limits,
                num(c.limit_margin),
                c.reachable
            )?;
        }
        w.flush()
    };
    body().map_err(io)
}

/// Writes the heat map of `cells` (from `Robot::omega_map` over `grid`) as PNG.
pub fn write_png(path: &Path, cells: &[MapCell], grid: &MapGrid) -> Result<(), MapOutputError> {
    heatmap::write(path, &figure(cells, grid)).map_err(|e| match e {
        PlotError::Create(source) => MapOutputError::Io {
            path: path.to_path_buf(),
            source,
        },
        PlotError::Draw(message) => MapOutputError::Plot {
            path: path.to_path_buf(),
            message,
        },
    })
}

const STYLE: Style = Style {
    caption: 20,
    margin: 14,
    x_label_area: 48,
    y_label_area: 70,
    tick_labels: 15,
    axis_desc: 17,
    cell_text: 14,
    legend: 14,
};
const UNREACHABLE: RGBColor = RGBColor(200, 200, 200);
const OMEGA_LIM: RGBColor = RGBColor(230, 30, 30);
const DET_ZERO: RGBColor = RGBColor(255, 0, 255);
/// How far a cell outside the joint limits is faded towards white.
const OUTSIDE_FADE: f64 = 0.65;

/// A pose coordinate as shown: lengths in m, angles in deg.
fn display(coord: usize, v: f64) -> f64 {
    if coord >= 2 {
        v.to_degrees()
    } else {
        v
    }
}

fn axis(g: GridAxis) -> Axis {
    let (first, last) = (display(g.coord, g.min), display(g.coord, g.max));
    Axis {
        desc: match g.coord {
            0 => "x_m (m)",
            1 => "z_m (m)",
            2 => "θ (deg)",
            _ => "ψ (deg)",
        }
        .to_string(),
        first,
        last,
        step: (last - first) / (g.steps - 1) as f64,
        ticks: Ticks::Auto,
    }
}

/// The map as a one-panel heat map: min Omega on a scale from 0 to the
/// larger of the map's maximum and 2 Omega_lim (at most 90 deg); cells
/// outside the limits faded, unreachable ones grey.
fn figure(cells: &[MapCell], grid: &MapGrid) -> Figure {
    let MapGrid {
        x: a,
        y: b,
        at,
        omega_lim,
    } = *grid;
    let fixed: Vec<String> = (0..4)
        .filter(|&k| k != a.coord && k != b.coord)
        .map(|k| match k {
            0 | 1 => format!("{} = {:.3} m", POSE_AXES[k], at[k]),
            _ => format!(
                "{} = {:.1}°",
                if k == 2 { "θ" } else { "ψ" },
                at[k].to_degrees()
            ),
        })
        .collect();
    let vmax = cells
        .iter()
        .filter(|c| c.reachable && c.min_omega.is_finite())
        .map(|c| c.min_omega)
        .fold(0.0f64, f64::max)
        .max(omega_lim * 2.0)
        .min(90.0);
    let scale = ColourScale::Viridis;
    let colour = |c: &MapCell| {
        if !c.reachable {
            UNREACHABLE
        } else if c.within_limits {
            scale.colour(c.min_omega / vmax)
        } else {
            heatmap::fade(scale.colour(c.min_omega / vmax), OUTSIDE_FADE)
        }
    };
    let grid = |f: fn(&MapCell) -> f64| cells.iter().map(f).collect::<Vec<f64>>();
    let panel = Panel {
        title: format!(
            "min Ω (deg) over {} × {}, {}",
            POSE_AXES[a.coord],
            POSE_AXES[b.coord],
            fixed.join(", ")
        ),
        x: axis(a),
        y: axis(b),
        cells: cells
            .iter()
            .map(|c| heatmap::Cell {
                centre: (
                    display(a.coord, c.x[a.coord]),
                    display(b.coord, c.x[b.coord]),
                ),
                colour: colour(c),
                text: None,
            })
            .collect(),
        contours: vec![
            Contour {
                values: grid(|c| c.limit_margin),
                level: 0.0,
                colour: BLACK,
                width: 3,
                label: "joint-limit boundary (faded: outside)".to_string(),
            },
            Contour {
                values: grid(|c| c.min_omega),
                level: omega_lim,
                colour: OMEGA_LIM,
                width: 3,
                label: format!("min Ω = Ω_lim = {omega_lim}°"),
            },
            Contour {
                values: grid(|c| c.det_j),
                level: 0.0,
                colour: DET_ZERO,
                width: 2,
                label: "det J = 0 (Type II singularity)".to_string(),
            },
        ],
        colour_bar: Some(ColourBar {
            scale,
            max: vmax,
            unit: "°",
            mark: Some((omega_lim, OMEGA_LIM)),
        }),
        style: STYLE,
    };
    Figure {
        size: (1000, 720),
        title: None,
        panels: vec![panel],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use robot::Robot;

    fn map() -> (Vec<MapCell>, MapGrid) {
        let a = GridAxis {
            coord: 3,
            min: -45f64.to_radians(),
            max: 15f64.to_radians(),
            steps: 13,
        };
        let b = GridAxis {
            coord: 1,
            min: 0.65,
            max: 0.85,
            steps: 5,
        };
        let grid = MapGrid {
            x: a,
            y: b,
            at: Pose::NEUTRAL,
            omega_lim: 2.0,
        };
        (
            Robot::paper().omega_map(&Pose::NEUTRAL, a, b).unwrap(),
            grid,
        )
    }

    #[test]
    fn the_figure_shows_the_map_in_degrees_with_three_contours() {
        let (cells, grid) = map();
        let f = figure(&cells, &grid);
        let p = &f.panels[0];
        assert_eq!(p.title, "min Ω (deg) over psi × z, x = 0.000 m, θ = 0.0°");
        assert!((p.x.first + 45.0).abs() < 1e-12 && (p.x.last - 15.0).abs() < 1e-12);
        assert!((p.x.step - 5.0).abs() < 1e-12 && (p.y.step - 0.05).abs() < 1e-12);
        assert_eq!(p.cells.len(), 65);
        assert_eq!(p.contours.len(), 3);
        assert!(p.contours.iter().all(|c| c.values.len() == 65));
        // The top row (z = 0.85 m) is above actuator 4's stroke: faded.
        let top = &p.cells[64];
        assert!(!cells[64].within_limits && cells[64].reachable);
        let bar = p.colour_bar.as_ref().unwrap();
        assert_eq!(
            top.colour,
            heatmap::fade(
                bar.scale.colour(cells[64].min_omega / bar.max),
                OUTSIDE_FADE
            )
        );
        assert!(bar.max >= 4.0 && bar.max <= 90.0);
    }

    #[test]
    fn csv_and_png_are_written_and_a_bad_path_is_named() {
        let (cells, grid) = map();
        let dir =
            std::env::temp_dir().join(format!("harness-kinematics-map-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        write_csv(&dir.join("m.csv"), &cells).unwrap();
        let csv = std::fs::read_to_string(dir.join("m.csv")).unwrap();
        assert_eq!(csv.lines().next(), Some(CSV_HEADER));
        assert_eq!(csv.lines().count(), 66);
        write_png(&dir.join("m.png"), &cells, &grid).unwrap();
        let e = write_png(&dir.join("no/m.png"), &cells, &grid).unwrap_err();
        assert!(e.to_string().starts_with("cannot write ") && e.to_string().contains("no/m.png"));
    }
}
