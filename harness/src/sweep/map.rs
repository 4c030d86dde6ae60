//! The loss-of-control map: one panel per controller, cells of the two map
//! axes coloured by the fraction of runs that lost control (green none, red
//! all), plus a panel of where the paper's result holds (the conventional
//! controller lost control, the complemented kept it, on the same point).
//! Drawn by [`crate::heatmap`].

use std::path::Path;

use super::{Row, SweepError, SweepSpec};
use crate::experiment::Variant;
use crate::heatmap::{self, Axis, ColourScale, Figure, Panel, Style};

const STYLE: Style = Style {
    caption: 15,
    margin: 12,
    x_label_area: 44,
    y_label_area: 60,
    tick_labels: 12,
    axis_desc: 14,
    cell_text: 12,
    legend: 14,
};

/// Runs of one grid point: how many hit the panel's outcome.
struct Cell {
    x: usize,
    y: usize,
    hits: usize,
    total: usize,
}

/// Rates per cell of `(x_axis, y_axis)` for the rows chosen by `pick`.
fn cells(
    xs: &[f64],
    ys: &[f64],
    kx: usize,
    ky: usize,
    rows: &[&Row],
    hit: &dyn Fn(&Row) -> Option<bool>,
) -> Vec<Cell> {
    let mut out: Vec<Cell> = Vec::new();
    for r in rows {
        let Some(h) = hit(r) else { continue };
        let x = xs.iter().position(|v| *v == r.params[kx]);
        let y = ys.iter().position(|v| *v == r.params[ky]);
        let (Some(x), Some(y)) = (x, y) else { continue };
        match out.iter_mut().find(|c| c.x == x && c.y == y) {
            Some(c) => {
                c.hits += h as usize;
                c.total += 1;
            }
            None => out.push(Cell {
                x,
                y,
                hits: h as usize,
                total: 1,
            }),
        }
    }
    out
}

pub fn draw_map(spec: &SweepSpec, rows: &[Row], path: &Path) -> Result<(), SweepError> {
    let Some((ax, ay)) = &spec.map else {
        return Ok(());
    };
    let names = spec.parameter_names();
    let kx = names
        .iter()
        .position(|n| n == ax)
        .expect("map axes are grid axes");
    let ky = names
        .iter()
        .position(|n| n == ay)
        .expect("map axes are grid axes");
    let xs = &spec.grid.iter().find(|g| &g.name == ax).unwrap().values;
    let ys = &spec.grid.iter().find(|g| &g.name == ay).unwrap().values;
    let mut panels: Vec<(String, Vec<Cell>, bool)> = Vec::new();
    let all: Vec<&Row> = rows.iter().collect();
    for &v in &spec.variants {
        let c = cells(xs, ys, kx, ky, &all, &|r: &Row| {
            (r.variant == v).then_some(r.lost)
        });
        panels.push((format!("{}: loss-of-control rate", v.label()), c, false));
    }
    if spec.variants.contains(&Variant::Conventional)
        && spec.variants.contains(&Variant::Complemented)
    {
        // Pair the two controllers on each point.
        let point = |r: &Row| r.fields[2].clone();
        let conv: std::collections::HashMap<String, bool> = rows
            .iter()
            .filter(|r| r.variant == Variant::Conventional)
            .map(|r| (point(r), r.lost))
            .collect();
        let c = cells(xs, ys, kx, ky, &all, &|r: &Row| {
            (r.variant == Variant::Complemented).then(|| {
                conv.get(&point(r))
                    .is_some_and(|lost_conv| *lost_conv && !r.lost)
            })
        });
        panels.push((
            "paper's result holds (conventional lost, complemented kept)".into(),
            c,
            true,
        ));
    }
    let labels = |vs: &[f64]| vs.iter().map(|v| format!("{v:.3}")).collect::<Vec<_>>();
    let panels = panels
        .into_iter()
        .map(|(title, cells, hits_are_good)| Panel {
            title,
            x: Axis::cells(ax, labels(xs)),
            y: Axis::cells(ay, labels(ys)),
            cells: cells
                .iter()
                .map(|c| {
                    let rate = c.hits as f64 / c.total as f64;
                    // Red always marks the unwanted outcome.
                    let bad = if hits_are_good { 1.0 - rate } else { rate };
                    heatmap::Cell {
                        centre: (c.x as f64, c.y as f64),
                        colour: ColourScale::GreenRed.colour(bad),
                        text: Some(format!("{}/{}", c.hits, c.total)),
                    }
                })
                .collect(),
            contours: Vec::new(),
            colour_bar: None,
            style: STYLE,
        })
        .collect::<Vec<_>>();
    let figure = Figure {
        size: (560 * panels.len() as u32, 560),
        title: Some((format!("sweep {}: {} runs", spec.name, rows.len()), 22)),
        panels,
    };
    heatmap::write(path, &figure).map_err(|e| SweepError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}
