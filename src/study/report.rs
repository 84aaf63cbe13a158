//! The one way every study writes its results (no printing): rows as CSV,
//! aligned text tables, and line charts of rows grouped by method.

use std::path::Path;

use super::Rates;
use crate::error::Result;
use crate::plot::{draw_png, Figure, Series, Style};

/// The x label of charts against the time loop's wall time.
pub const SECONDS: &str = "wall seconds of the time loop (median)";

/// Write rows as CSV with a header (serde field names), as every CSV is
/// written ([`crate::output::write_csv_with`]: never cut off, listed in the
/// folder's manifest).
pub fn write_csv<T: serde::Serialize>(path: &Path, rows: &[T]) -> Result<()> {
    crate::output::write_csv_with(path, |w| rows.iter().try_for_each(|r| w.serialize(r)))
}

/// The name of `value` as the command line spells it (kebab-case, as serde
/// spells it in CSV).
pub fn name(value: impl clap::ValueEnum) -> String {
    let named = value.to_possible_value();
    named.map_or_else(String::new, |v| v.get_name().to_string())
}

/// `items` grouped by `key`, the groups in first-seen order.
pub fn by_key<T, K: PartialEq>(
    items: impl IntoIterator<Item = T>,
    key: impl Fn(&T) -> K,
) -> Vec<(K, Vec<T>)> {
    let mut groups: Vec<(K, Vec<T>)> = Vec::new();
    for item in items {
        let k = key(&item);
        match groups.iter_mut().find(|(g, _)| *g == k) {
            Some((_, mine)) => mine.push(item),
            None => groups.push((k, vec![item])),
        }
    }
    groups
}

/// One line of an aligned text table: the cells padded to `widths` as
/// printf pads them (right-aligned; left-aligned for a negative width), one
/// space apart; a width 0 marks a last free-text column, two spaces apart.
pub fn aligned<S: AsRef<str>>(widths: &[isize], cells: impl IntoIterator<Item = S>) -> String {
    let mut s = String::new();
    for (k, (&width, cell)) in widths.iter().zip(cells).enumerate() {
        let (cell, pad) = (cell.as_ref(), width.unsigned_abs());
        s += match (k, width) {
            (0, _) => "",
            (_, 0) => "  ",
            _ => " ",
        };
        s += &if width < 0 {
            format!("{cell:<pad$}")
        } else {
            format!("{cell:>pad$}")
        };
    }
    s + "\n"
}

/// The fitted rate of each method, a line each (`failed` for none).
pub fn rates_text(rates: &Rates) -> String {
    let rate = |r: &Option<f64>| r.map_or_else(|| "failed".into(), |r| format!("{r:.3}"));
    rates
        .iter()
        .map(|(m, r)| format!("{m:<24} {}\n", rate(r)))
        .collect()
}

/// One chart of [`draw_charts`]: its file, title, axis labels `(x, y)`, the
/// point `(x, y)` of a row (a row whose `y` is None is left out), and its
/// [`Marks`].
pub type Chart<'a, R> = (
    &'a str,
    String,
    (&'a str, &'a str),
    fn(&R) -> (f64, Option<f64>),
    Marks<'a>,
);

/// The orders of a chart's reference slopes and the x values of its
/// labelled ticks (a grid ladder); both empty for neither.
pub type Marks<'a> = (&'a [f64], &'a [f64]);

/// The point `(x, y)` of a row whose `y` is known.
fn drawn((x, y): (f64, Option<f64>)) -> Option<(f64, f64)> {
    Some((x, y?))
}

/// Draw each chart into `dir` as a 1000 x 700 line chart with markers, axes
/// logarithmic as `(log_x, log_y)`, `subtitle` under the title: one line per
/// group of rows (its key in the legend) through the points of the rows that
/// have one.
pub fn draw_charts<R>(
    dir: &Path,
    subtitle: &str,
    (log_x, log_y): (bool, bool),
    groups: &[(String, Vec<&R>)],
    charts: &[Chart<'_, R>],
) -> Result<()> {
    for (file, title, (x_label, y_label), point, (slopes, x_ticks)) in charts {
        let points: Vec<(Vec<f64>, Vec<f64>)> = groups
            .iter()
            .map(|(_, rows)| rows.iter().map(|r| point(r)).filter_map(drawn).unzip())
            .collect();
        let series = groups
            .iter()
            .zip(&points)
            .map(|((label, _), (x, y))| Series {
                label: label.clone(),
                x,
                y,
                style: Style::LineMarkers,
            })
            .collect();
        let fig = Figure {
            title: title.clone(),
            subtitle: subtitle.into(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            series,
            log_x,
            log_y,
            slopes: slopes.to_vec(),
            x_ticks: x_ticks.to_vec(),
        };
        draw_png(&fig, &dir.join(file), 1000, 700)?;
    }
    Ok(())
}
