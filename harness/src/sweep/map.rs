//! The loss-of-control map: one panel per controller, cells of the two map
//! axes coloured by the fraction of runs that lost control, plus a panel of
//! where the paper's result holds (the conventional controller lost
//! control, the complemented kept it, on the same point).

use std::path::Path;

use plotters::prelude::*;

use super::{Row, SweepError, SweepSpec};
use crate::experiment::Variant;

struct Cell {
    x: usize,
    y: usize,
    hits: usize,
    total: usize,
}

fn colour(rate: f64) -> RGBColor {
    // Green (kept) to red (lost) through yellow.
    let r = rate.clamp(0.0, 1.0);
    if r < 0.5 {
        RGBColor((60.0 + 390.0 * r) as u8, 180, 80)
    } else {
        RGBColor(
            250,
            (180.0 - 300.0 * (r - 0.5)) as u8,
            (80.0 - 100.0 * (r - 0.5)) as u8,
        )
    }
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
    let plot_err = |message: String| SweepError::Io {
        path: path.to_path_buf(),
        message,
    };
    let size = (560 * panels.len() as u32, 560u32);
    crate::plot::write_png(path, size, |buf| {
        let root = BitMapBackend::with_buffer(buf, size).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(
            &format!("sweep {}: {} runs", spec.name, rows.len()),
            ("sans-serif", 22),
        )?;
        let areas = root.split_evenly((1, panels.len()));
        for (area, (title, cs, good)) in areas.iter().zip(&panels) {
            draw_panel(area, title, ax, ay, xs, ys, cs, *good)?;
        }
        root.present()?;
        Ok(())
    })
    .map_err(|e| plot_err(e.to_string()))
}

#[allow(clippy::too_many_arguments)]
fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    title: &str,
    ax: &str,
    ay: &str,
    xs: &[f64],
    ys: &[f64],
    cells: &[Cell],
    hits_are_good: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let (nx, ny) = (xs.len() as f64, ys.len() as f64);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 15))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5..nx - 0.5, -0.5..ny - 0.5)?;
    let xl = |v: &f64| {
        xs.get(v.round() as usize)
            .filter(|_| (v - v.round()).abs() < 1e-6)
            .map_or(String::new(), |x| format!("{x:.3}"))
    };
    let yl = |v: &f64| {
        ys.get(v.round() as usize)
            .filter(|_| (v - v.round()).abs() < 1e-6)
            .map_or(String::new(), |y| format!("{y:.3}"))
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(xs.len().min(12))
        .y_labels(ys.len().min(12))
        .x_label_formatter(&xl)
        .y_label_formatter(&yl)
        .x_desc(ax)
        .y_desc(ay)
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 14))
        .draw()?;
    for c in cells {
        let rate = c.hits as f64 / c.total as f64;
        // Red always marks the unwanted outcome.
        let rate = if hits_are_good { 1.0 - rate } else { rate };
        let (x, y) = (c.x as f64, c.y as f64);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
            colour(rate).filled(),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("{}/{}", c.hits, c.total),
            (x - 0.22, y + 0.12),
            ("sans-serif", 12).into_font(),
        )))?;
    }
    Ok(())
}
