//! Figures checked by their layout, on data the test did not pick by hand:
//! no legend box covers a data point or a sample of a drawn line, and no two
//! series of a chart look alike, for each chart kind (1D profiles, the
//! work-precision chart, the convergence chart with reference slopes and
//! ladder ticks); the 2D images' contours and schlieren values.

use kfvs::plot::{chart_layout, looks, ChartLayout, Figure, Series, Style};
use kfvs::two_d::image::{contour_segments, schlieren};

/// A small deterministic generator (64-bit LCG, Knuth's MMIX constants),
/// values in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Every point and every line sample (each pixel along a segment) of the
/// chart, in image pixels, computed here from the series.
fn samples(fig: &Figure, l: &ChartLayout) -> Vec<(f64, f64)> {
    let usable = |v: f64, log: bool| v.is_finite() && (!log || v > 0.0);
    let mut out = Vec::new();
    for s in &fig.series {
        let points: Vec<(f64, f64)> = s.x.iter().zip(s.y).map(|(&x, &y)| (x, y)).collect();
        let good = |p: &(f64, f64)| usable(p.0, fig.log_x) && usable(p.1, fig.log_y);
        for run in points.split(|p| !good(p)) {
            let px: Vec<(f64, f64)> = run.iter().map(|&(x, y)| l.pixel(x, y)).collect();
            out.extend(&px);
            if s.style == Style::Markers {
                continue;
            }
            for w in px.windows(2) {
                let n = ((w[1].0 - w[0].0).hypot(w[1].1 - w[0].1)).ceil() as usize;
                out.extend((1..n).map(|k| {
                    let t = k as f64 / n as f64;
                    (
                        w[0].0 + t * (w[1].0 - w[0].0),
                        w[0].1 + t * (w[1].1 - w[0].1),
                    )
                }));
            }
        }
    }
    out
}

/// The properties every chart must have.
fn check(fig: &Figure, what: &str) {
    for (w, h) in [(1000, 700), (1600, 700), (800, 600)] {
        let l = chart_layout(fig, w, h).expect("a layout");
        let (x0, y0, x1, y1) = l.legend.expect("a legend");
        let (x0, y0, x1, y1) = (f64::from(x0), f64::from(y0), f64::from(x1), f64::from(y1));
        assert!(x0 >= 0.0 && y0 >= 0.0 && x1 <= f64::from(w) && y1 <= f64::from(h));
        // Half a line width either side of a sample is drawn too.
        let hidden = samples(fig, &l)
            .into_iter()
            .filter(|&(x, y)| x >= x0 - 1.5 && x <= x1 + 1.5 && y >= y0 - 1.5 && y <= y1 + 1.5)
            .count();
        assert_eq!(
            hidden, 0,
            "{what} at {w} x {h}: the legend covers {hidden} samples"
        );
        for (i, a) in l.looks.iter().enumerate() {
            for b in &l.looks[i + 1..] {
                assert_ne!(a, b, "{what}: two series look alike: {a:?}");
            }
        }
    }
}

/// The labels of a precision chart: every flux at both orders, and the
/// particle lines of the kinetic fluxes at two particle counts.
fn precision_labels() -> Vec<String> {
    let fluxes = [
        "kaniel",
        "maxwell",
        "sanders-prendergast",
        "godunov",
        "hllc",
    ];
    let mut labels: Vec<String> = fluxes.iter().map(|f| f.to_string()).collect();
    labels.extend(fluxes.iter().map(|f| format!("{f}-o2")));
    for f in &fluxes[..3] {
        labels.extend([100, 1000].map(|ppc| format!("{f}-particles ppc={ppc}")));
    }
    labels
}

#[test]
fn profile_charts_keep_the_legend_off_the_data() {
    let mut rng = Lcg(7);
    for trial in 0..12 {
        let n = 50 + (rng.next() * 200.0) as usize;
        let x: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) / n as f64).collect();
        // A Riemann-like profile with a random jump place, heights and smearing.
        let (x0, left, right) = (0.2 + 0.6 * rng.next(), 0.1 + rng.next(), 0.1 + rng.next());
        let exact: Vec<f64> = x
            .iter()
            .map(|&x| if x < x0 { left } else { right })
            .collect();
        let labels = [
            "kaniel",
            "kaniel (2nd order, van-leer)",
            "maxwell",
            "godunov (2nd order, van-leer)",
            "kaniel (particles)",
        ];
        let ys: Vec<Vec<f64>> = (0..labels.len())
            .map(|k| {
                let width = 0.005 + 0.02 * k as f64 * rng.next();
                let mid = (left + right) / 2.0;
                x.iter()
                    .map(|&x| mid - (right - left) / 2.0 * ((x0 - x) / width).tanh())
                    .collect()
            })
            .collect();
        let mut series = vec![Series {
            label: "exact".into(),
            x: &x,
            y: &exact,
            style: Style::Line,
        }];
        let style = if trial % 2 == 0 {
            Style::LineMarkers
        } else {
            Style::Line
        };
        for (label, y) in labels.iter().zip(&ys) {
            series.push(Series {
                label: label.to_string(),
                x: &x,
                y,
                style,
            });
        }
        let fig = Figure {
            title: "seed, n = 100, t = 0.2: density rho".into(),
            subtitle: "t_end = 0.2, n = 100, CFL = 0.8, gamma = 1.4".into(),
            x_label: "x".into(),
            y_label: "density rho".into(),
            series,
            ..Figure::default()
        };
        check(&fig, &format!("profile {trial}"));
    }
}

#[test]
fn precision_and_convergence_charts_keep_the_legend_off_the_data() {
    let mut rng = Lcg(11);
    let ladder = [25.0, 50.0, 100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0];
    for trial in 0..8 {
        let labels = precision_labels();
        let lines: Vec<(Vec<f64>, Vec<f64>)> = (labels.iter())
            .map(|label| {
                let order = if label.contains("-o2") {
                    2.0
                } else if label.contains("particles") {
                    0.1
                } else {
                    1.0
                };
                let (c, cost) = (0.5 + 2.0 * rng.next(), 1e-6 * (1.0 + 20.0 * rng.next()));
                let n = if label.contains("particles") {
                    &ladder[..5]
                } else {
                    &ladder[..]
                };
                let err = n
                    .iter()
                    .map(|&n: &f64| c * n.powf(-order) * (1.0 + 0.3 * rng.next()))
                    .collect();
                let x = if trial % 2 == 0 {
                    n.to_vec()
                } else {
                    n.iter().map(|&n| cost * n * n).collect()
                };
                (x, err)
            })
            .collect();
        let series = (labels.iter().zip(&lines))
            .map(|(label, (x, y))| Series {
                label: label.clone(),
                x,
                y,
                style: Style::LineMarkers,
            })
            .collect();
        let convergence = trial % 2 == 0;
        let fig = Figure {
            title: "work-precision, seed: L1(rho)".into(),
            subtitle: "t_end = 0.2, CFL = 0.8, gamma = 1.4".into(),
            x_label: "n".into(),
            y_label: "L1 error of density".into(),
            series,
            log_x: true,
            log_y: true,
            slopes: if convergence { vec![1.0, 2.0] } else { vec![] },
            x_ticks: if convergence { ladder.to_vec() } else { vec![] },
        };
        check(&fig, &format!("precision {trial}"));
        if convergence {
            let l = chart_layout(&fig, 1000, 700).unwrap();
            assert_eq!(l.x_ticks(), ladder, "a labelled tick at every ladder point");
            assert_eq!(l.looks.len(), labels.len() + 2, "two reference slopes");
        }
    }
}

#[test]
fn looks_follow_flux_and_order() {
    let labels = precision_labels();
    let (x, y) = ([1.0, 2.0], [1.0, 2.0]);
    let series = labels
        .iter()
        .map(|l| Series {
            label: l.clone(),
            x: &x,
            y: &y,
            style: Style::Line,
        })
        .collect();
    let fig = Figure {
        series,
        ..Figure::default()
    };
    let looks = looks(&fig);
    let at = |name: &str| looks[labels.iter().position(|l| l == name).unwrap()];
    for flux in ["kaniel", "maxwell", "sanders-prendergast"] {
        let (first, second) = (at(flux), at(&format!("{flux}-o2")));
        let particles = at(&format!("{flux}-particles ppc=100"));
        assert_eq!(first.colour, second.colour, "one colour per flux");
        assert_eq!(first.colour, particles.colour);
        let dashes = [first.dash, second.dash, particles.dash];
        assert_eq!(
            dashes,
            [
                kfvs::plot::Dash::Solid,
                kfvs::plot::Dash::Dashed,
                kfvs::plot::Dash::Dotted
            ]
        );
        // The two particle counts differ by their marker only.
        let other = at(&format!("{flux}-particles ppc=1000"));
        assert!(other.marker.is_some() && other.marker != particles.marker);
    }
    assert_ne!(at("kaniel").colour, at("maxwell").colour);
}

#[test]
fn contours_cross_their_levels_and_schlieren_is_in_range() {
    let mut rng = Lcg(3);
    let (nx, ny) = (40, 30);
    let (cx, cy) = (rng.next() * 40.0, rng.next() * 30.0);
    // A ring: values rise with the distance from a random centre.
    let values: Vec<f64> = (0..nx * ny)
        .map(|c| (((c % nx) as f64 - cx).hypot((c / nx) as f64 - cy)).sqrt())
        .collect();
    let levels = [1.5, 3.0, 4.5];
    let (w, h) = (400.0, 300.0);
    let segments = contour_segments(&values, (nx, ny), &levels, (w, h));
    assert!(!segments.is_empty());
    // Every end point lies on a level: the value there, interpolated
    // bilinearly between the cell centres, is one of the levels.
    let value_at = |(px, py): (f64, f64)| {
        let (i, j) = (px / w * nx as f64 - 0.5, (h - py) / h * ny as f64 - 0.5);
        let (i0, j0) = (
            i.floor().min(nx as f64 - 2.0) as usize,
            j.floor().min(ny as f64 - 2.0) as usize,
        );
        let (a, b) = (i - i0 as f64, j - j0 as f64);
        let v = |i: usize, j: usize| values[j * nx + i];
        (1.0 - a) * (1.0 - b) * v(i0, j0)
            + a * (1.0 - b) * v(i0 + 1, j0)
            + (1.0 - a) * b * v(i0, j0 + 1)
            + a * b * v(i0 + 1, j0 + 1)
    };
    for end in segments.iter().flatten() {
        let v = value_at(*end);
        let off = levels
            .iter()
            .map(|l| (v - l).abs())
            .fold(f64::MAX, f64::min);
        assert!(off < 0.2, "contour point {end:?} has value {v}");
    }
    let s = schlieren(&values, (nx, ny), (0.1, 0.1), 15.0);
    assert!(s.iter().all(|&v| (0.0..=1.0).contains(&v)));
    let darkest = s.iter().copied().fold(1.0, f64::min);
    assert!(
        (darkest - (-15f64).exp()).abs() < 1e-12,
        "the steepest cell is exp(-k)"
    );
    assert!(schlieren(&[2.0; 12], (4, 3), (1.0, 1.0), 15.0)
        .iter()
        .all(|&v| v == 1.0));
}

/// Re-draws the committed work-precision and vortex charts from their CSV
/// files in `plots/` (the CSV files stay as they are; their timings are not
/// measured again): `cargo test --release --test figures -- --ignored replot`.
#[test]
#[ignore]
fn replot_committed_figures() {
    use kfvs::study::{precision, vortex2d};
    let plots = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("plots");
    let rows = |dir: &std::path::Path, file: &str| csv::Reader::from_path(dir.join(file)).unwrap();
    let ladder = |mut ns: Vec<usize>| {
        ns.sort_unstable();
        ns.dedup();
        ns
    };
    for (dir, case) in [("precision", "seed"), ("precision-smooth", "density-wave")] {
        let dir = plots.join(dir);
        let header = std::fs::read_to_string(dir.join("precision.txt")).unwrap();
        assert!(header.starts_with(&format!("work-precision, {case}, cfl 0.8\n")));
        let read: Vec<precision::PrecisionRow> = rows(&dir, "precision.csv")
            .deserialize()
            .map(Result::unwrap)
            .collect();
        let ns = ladder(
            read.iter()
                .filter(|r| r.ppc.is_none())
                .map(|r| r.n)
                .collect(),
        );
        let s = kfvs::study::scenario::find(case).unwrap();
        precision::figures(&dir, &s, (&ns, 0.8), &read).unwrap();
    }
    let dir = plots.join("vortex");
    let header = std::fs::read_to_string(dir.join("vortex.txt")).unwrap();
    assert!(header.lines().next().unwrap().ends_with(", cfl 0.8"));
    let read: Vec<vortex2d::VortexRow> = rows(&dir, "vortex.csv")
        .deserialize()
        .map(Result::unwrap)
        .collect();
    let gamma = kfvs::two_d::cases::case2d("vortex").unwrap().gamma;
    vortex2d::figures(
        &dir,
        &read,
        (&ladder(read.iter().map(|r| r.n).collect()), 0.8, gamma),
    )
    .unwrap();
}
