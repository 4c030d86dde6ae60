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

/// Draws the map of `rows` into a PNG at `path` if `spec` asks for one.
pub fn draw_map(spec: &SweepSpec, rows: &[Row], path: &Path) -> Result<(), SweepError> {
    let Some(figure) = figure(spec, rows)? else {
        return Ok(());
    };
    heatmap::write(path, &figure).map_err(|e| SweepError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// The map's panels, `None` if the spec has no `[map]`.
fn figure(spec: &SweepSpec, rows: &[Row]) -> Result<Option<Figure>, SweepError> {
    let Some((ax, ay)) = &spec.map else {
        return Ok(None);
    };
    // A parsed spec's map axes are grid axes; one built in code is checked here.
    let names = spec.parameter_names();
    let axis = |name: &String| {
        let column = names.iter().position(|n| n == name);
        let grid = spec.grid.iter().find(|g| &g.name == name);
        match (column, grid) {
            (Some(k), Some(g)) => Ok((k, &g.values)),
            _ => Err(SweepError::Spec {
                file: spec.name.clone(),
                field: "map".into(),
                message: format!("\"{name}\" is not a grid axis"),
            }),
        }
    };
    let ((kx, xs), (ky, ys)) = (axis(ax)?, axis(ay)?);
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
    Ok(Some(Figure {
        size: (560 * panels.len() as u32, 560),
        title: Some((format!("sweep {}: {} runs", spec.name, rows.len()), 22)),
        panels,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heatmap::Ticks;

    const SPEC: &str = r#"
name = "m"
stop_time = 1.0
variants = ["conventional", "complemented"]
[grid]
"controller.Omega_lim" = [1.0, 2.0]
"leg.effort_scale" = [0.5, 1.0, 1.5]
[map]
x = "leg.effort_scale"
y = "controller.Omega_lim"
"#;

    /// One run per controller and point; the conventional one loses
    /// control at effort 1.5, the complemented one nowhere.
    fn rows() -> Vec<Row> {
        let mut out = Vec::new();
        for (p, (omega_lim, effort)) in [1.0, 2.0]
            .into_iter()
            .flat_map(|o| [0.5, 1.0, 1.5].map(move |e| (o, e)))
            .enumerate()
        {
            for v in [Variant::Conventional, Variant::Complemented] {
                out.push(Row {
                    index: out.len(),
                    fields: vec![out.len().to_string(), v.label().into(), p.to_string()],
                    wall_s: 0.0,
                    variant: v,
                    params: vec![omega_lim, effort],
                    lost: v == Variant::Conventional && effort == 1.5,
                });
            }
        }
        out
    }

    #[test]
    fn one_panel_per_controller_and_one_for_the_paper_s_result() {
        let spec = SweepSpec::parse(SPEC, "m.toml").unwrap();
        let f = figure(&spec, &rows()).unwrap().unwrap();
        assert_eq!(f.size, (3 * 560, 560));
        assert_eq!(f.title, Some(("sweep m: 12 runs".to_string(), 22)));
        let [conv, comp, paper] = &f.panels[..] else {
            panic!("three panels, got {}", f.panels.len());
        };
        assert_eq!(conv.title, "conventional: loss-of-control rate");
        assert!(matches!(&conv.x.ticks, Ticks::PerCell(l) if l == &["0.500", "1.000", "1.500"]));
        assert_eq!(
            (conv.x.desc.as_str(), conv.y.desc.as_str()),
            ("leg.effort_scale", "controller.Omega_lim")
        );
        let red = ColourScale::GreenRed.colour(1.0);
        let green = ColourScale::GreenRed.colour(0.0);
        for p in [conv, comp, paper] {
            assert_eq!(p.cells.len(), 6);
        }
        for c in &conv.cells {
            let lost = c.centre.0 == 2.0;
            assert_eq!(c.colour, if lost { red } else { green }, "{c:?}");
            assert_eq!(c.text.as_deref(), Some(if lost { "1/1" } else { "0/1" }));
        }
        assert!(comp.cells.iter().all(|c| c.colour == green));
        // Where the paper's result holds is the good outcome: green there, red elsewhere.
        for c in &paper.cells {
            let holds = c.centre.0 == 2.0;
            assert_eq!(c.colour, if holds { green } else { red }, "{c:?}");
        }
    }

    #[test]
    fn no_map_without_axes_and_a_wrong_axis_is_named() {
        let mut spec = SweepSpec::parse(SPEC, "m.toml").unwrap();
        spec.map = Some(("leg.effort_scale".into(), "robot.warp".into()));
        let e = figure(&spec, &rows()).unwrap_err().to_string();
        assert!(
            e.contains("robot.warp") && e.contains("not a grid axis"),
            "{e}"
        );
        spec.map = None;
        assert!(figure(&spec, &rows()).unwrap().is_none());
        assert!(draw_map(&spec, &rows(), Path::new("/nonexistent/m.png")).is_ok());
    }
}
