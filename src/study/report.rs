//! Files of the studies: CSV tables and figures (no printing).

use std::path::Path;

use super::order::OrderRow;
use super::precision::PrecisionRow;
use super::stability::{largest_ok, StabilityRow};
use crate::error::{KfvsError, Result};
use crate::plot::{draw_heatmap_png, draw_png, Figure, Heatmap, Series, Style};

/// Write rows as CSV with a header (serde field names).
pub fn write_csv<T: serde::Serialize>(path: &Path, rows: &[T]) -> Result<()> {
    let io = |e: csv::Error| KfvsError::io("write", path, std::io::Error::other(e.to_string()));
    let mut w = csv::Writer::from_path(path).map_err(io)?;
    for r in rows {
        w.serialize(r).map_err(io)?;
    }
    w.flush().map_err(|e| KfvsError::io("write", path, e))
}

/// The methods of a set of rows, in first-seen order.
fn method_names<'a>(names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for n in names {
        if !out.iter().any(|o| o == n) {
            out.push(n.to_string());
        }
    }
    out
}

/// `precision.png` (L1(rho) against seconds) and `precision-n.png` (against n),
/// one line per method, log-log; failed points are left out.
pub fn precision_figures(dir: &Path, case: &str, rows: &[PrecisionRow]) -> Result<()> {
    // A line per method and particle count.
    let key = |r: &PrecisionRow| match r.ppc {
        Some(p) => format!("{} ppc={p}", r.method),
        None => r.method.clone(),
    };
    let keys: Vec<String> = rows.iter().map(key).collect();
    let methods = method_names(keys.iter().map(String::as_str));
    // Per method: its name, seconds, n and L1(rho) of the successful points.
    type Line = (String, Vec<f64>, Vec<f64>, Vec<f64>);
    let data: Vec<Line> = methods
        .iter()
        .map(|m| {
            let mine: Vec<&PrecisionRow> = rows
                .iter()
                .filter(|r| &key(r) == m && r.l1_rho.is_some())
                .collect();
            (
                m.clone(),
                mine.iter().map(|r| r.seconds).collect(),
                mine.iter().map(|r| r.n as f64).collect(),
                mine.iter().map(|r| r.l1_rho.unwrap_or(f64::NAN)).collect(),
            )
        })
        .collect();
    for (file, x_label, use_time) in [
        (
            "precision.png",
            "wall seconds of the time loop (median)",
            true,
        ),
        ("precision-n.png", "cells n", false),
    ] {
        let series = data
            .iter()
            .map(|(m, t, n, e)| Series {
                label: m.clone(),
                x: if use_time { t } else { n },
                y: e,
                style: Style::LineMarkers,
            })
            .collect();
        let fig = Figure {
            title: format!(
                "work-precision, {case}: L1(rho) against {}",
                if use_time { "time" } else { "n" }
            ),
            x_label: x_label.into(),
            y_label: "L1 error of density".into(),
            series,
            log_x: true,
            log_y: true,
        };
        draw_png(&fig, &dir.join(file), 1000, 700)?;
    }
    Ok(())
}

pub type StabilityGrid = (Vec<String>, Vec<String>, Vec<Vec<Option<f64>>>);

/// Methods, cases and the largest stable CFL of each (method, case).
pub fn stability_grid(rows: &[StabilityRow]) -> StabilityGrid {
    let methods = method_names(rows.iter().map(|r| r.method.as_str()));
    let cases = method_names(rows.iter().map(|r| r.case.as_str()));
    let grid = methods
        .iter()
        .map(|m| cases.iter().map(|c| largest_ok(rows, m, c)).collect())
        .collect();
    (methods, cases, grid)
}

/// `order.csv` is written by [`write_csv`]; this is the printed table.
pub fn order_table(rows: &[OrderRow], rates: &[(String, Option<f64>)]) -> String {
    let mut s = format!(
        "{:<24} {:>6} {:>12} {:>8}\n",
        "method", "n", "L1_rho", "order"
    );
    for r in rows {
        s += &format!(
            "{:<24} {:>6} {:>12} {:>8}\n",
            r.method,
            r.n,
            r.l1_rho
                .map(|e| format!("{e:.4e}"))
                .unwrap_or_else(|| r.status.clone()),
            r.order_rho.map(|o| format!("{o:.3}")).unwrap_or_default()
        );
    }
    s += "\nfitted order of L1(rho) over the ladder:\n";
    for (m, rate) in rates {
        s += &format!(
            "{:<24} {}\n",
            m,
            rate.map(|r| format!("{r:.3}"))
                .unwrap_or_else(|| "failed".into())
        );
    }
    s
}

/// `stability.png`: the method x case grid coloured by the largest CFL up
/// to which every run of the sweep is `ok`.
pub fn stability_figure(
    path: &Path,
    n: usize,
    (min, max, step): (f64, f64, f64),
    methods: &[String],
    cases: &[String],
    grid: &[Vec<Option<f64>>],
) -> Result<()> {
    let cell_text = grid
        .iter()
        .map(|row| {
            row.iter()
                .map(|v| match v {
                    Some(c) => format!("{c:.1}"),
                    None => format!("<{min}"),
                })
                .collect()
        })
        .collect();
    // A case where even the smallest CFL fails is drawn at the bottom of the scale.
    let values = grid
        .iter()
        .map(|row| row.iter().map(|v| Some(v.unwrap_or(0.0))).collect())
        .collect();
    let h = Heatmap {
        title: format!("stability map: largest CFL that stays ok (n = {n})"),
        row_labels: methods.to_vec(),
        column_labels: cases.to_vec(),
        values,
        cell_text,
        value_range: (0.0, max),
        colour_label: "largest CFL with every run up to it ok".into(),
        note: Some(format!(
            "CFL swept {min} ... {max} in steps of {step}, measured against each flux's largest signal speed; not ok = new extrema beyond 5% of the exact range, negative rho or p, or non-finite"
        )),
    };
    draw_heatmap_png(&h, path, 1400, 800)?;
    Ok(())
}
