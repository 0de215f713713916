//! `bench-plot`: one PNG line plot from one of bench/run.sh's CSV files, a
//! curve per series (e.g. radfarm and rpict, error against wall time).
//! No Radiance counterpart: Radiance has no plotting program.
//!
//!   bench-plot --font DejaVuSans.ttf --csv error_time.csv --x time_s \
//!     --y mean_rel --series program --where scene=conference --where mode=single \
//!     --logx --logy --legend ur --title "..." --xlabel "wall time (s)" --ylabel "..." --out f.png
//!
//! The CSV files have a header line and no quoted fields. Points of a series
//! are joined in order of x; a log axis is drawn as log10 of the values
//! with the tick labels written back in the values' own units.

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::path::PathBuf;

#[derive(Default)]
struct Args {
    font: PathBuf,
    csv: PathBuf,
    x: String,
    y: String,
    series: Vec<String>,
    filters: Vec<(String, String)>,
    logx: bool,
    logy: bool,
    legend: String,
    title: String,
    xlabel: String,
    ylabel: String,
    out: PathBuf,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args::default();
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        if flag == "--logx" || flag == "--logy" {
            *(if flag == "--logx" {
                &mut a.logx
            } else {
                &mut a.logy
            }) = true;
            continue;
        }
        let v = it.next().ok_or(format!("{flag} needs a value"))?;
        match flag.as_str() {
            "--font" => a.font = v.into(),
            "--csv" => a.csv = v.into(),
            "--x" => a.x = v,
            "--y" => a.y = v,
            "--series" => a.series = v.split(',').map(String::from).collect(),
            "--where" => {
                let (k, val) = v
                    .split_once('=')
                    .ok_or(format!("--where {v}: not COL=VALUE"))?;
                a.filters.push((k.into(), val.into()));
            }
            "--legend" => a.legend = v,
            "--title" => a.title = v,
            "--xlabel" => a.xlabel = v,
            "--ylabel" => a.ylabel = v,
            "--out" => a.out = v.into(),
            _ => return Err(format!("unknown option {flag}")),
        }
    }
    if a.csv.as_os_str().is_empty() || a.out.as_os_str().is_empty() || a.x.is_empty() {
        return Err(
            "usage: bench-plot --font F --csv F --x COL --y COL --series COL --out F.png".into(),
        );
    }
    Ok(a)
}

/// The (x, y) points of each series, in the axes' coordinates, in the
/// order the series first appear in the file.
type Series = Vec<(String, Vec<(f64, f64)>)>;

fn read_series(a: &Args) -> Result<Series, String> {
    let text = std::fs::read_to_string(&a.csv).map_err(|e| format!("{}: {e}", a.csv.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or(format!("{}: no column {name}", a.csv.display()))
    };
    let (xi, yi) = (col(&a.x)?, col(&a.y)?);
    let si = a
        .series
        .iter()
        .map(|s| col(s))
        .collect::<Result<Vec<_>, _>>()?;
    let fi = a
        .filters
        .iter()
        .map(|(k, v)| Ok((col(k)?, v.as_str())))
        .collect::<Result<Vec<_>, String>>()?;
    let axis = |v: f64, log: bool| if log { v.log10() } else { v };
    let mut out = Series::new();
    for (n, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != header.len() || fi.iter().any(|(i, v)| f[*i] != *v) {
            continue;
        }
        let num = |i: usize| {
            f[i].parse::<f64>().map_err(|_| {
                format!(
                    "{}:{}: \"{}\" is not a number",
                    a.csv.display(),
                    n + 2,
                    f[i]
                )
            })
        };
        let (x, y) = (axis(num(xi)?, a.logx), axis(num(yi)?, a.logy));
        if x.is_finite() && y.is_finite() {
            let key = si.iter().map(|&i| f[i]).collect::<Vec<_>>().join(" ");
            match out.iter_mut().find(|(k, _)| *k == key) {
                Some((_, pts)) => pts.push((x, y)),
                None => out.push((key, vec![(x, y)])),
            }
        }
    }
    for (_, pts) in &mut out {
        pts.sort_by(|p, q| p.0.total_cmp(&q.0));
    }
    if out.is_empty() {
        return Err(format!("{}: no rows match", a.csv.display()));
    }
    Ok(out)
}

/// The range of values with a margin of 5% each side (at least 0.05).
fn span(v: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
        (l.min(x), h.max(x))
    });
    let m = ((hi - lo) * 0.05).max(0.05);
    lo - m..hi + m
}

/// A tick label: the value (10^v on a log axis) to 2 significant digits
/// there, 3 decimals at most on a linear one.
fn tick(v: f64, log: bool) -> String {
    let (v, digits) = if log {
        let x = 10f64.powf(v);
        (x, (1 - x.abs().log10().floor() as i32).max(0) as usize)
    } else {
        (v, 3)
    };
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn legend_position(name: &str) -> SeriesLabelPosition {
    match name {
        "ul" => SeriesLabelPosition::UpperLeft,
        "ll" => SeriesLabelPosition::LowerLeft,
        "lr" => SeriesLabelPosition::LowerRight,
        _ => SeriesLabelPosition::UpperRight,
    }
}

fn draw(a: &Args, series: &Series) -> Result<(), Box<dyn std::error::Error>> {
    let (w, h) = (800u32, 560u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let xs = span(series.iter().flat_map(|s| &s.1).map(|p| p.0));
        let ys = span(series.iter().flat_map(|s| &s.1).map(|p| p.1));
        let mut chart = ChartBuilder::on(&root)
            .caption(&a.title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(xs, ys)?;
        chart
            .configure_mesh()
            .x_desc(&a.xlabel)
            .y_desc(&a.ylabel)
            .x_label_formatter(&|v| tick(*v, a.logx))
            .y_label_formatter(&|v| tick(*v, a.logy))
            .label_style(("sans-serif", 14))
            .draw()?;
        for (k, (name, pts)) in series.iter().enumerate() {
            let c = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
            chart.draw_series(pts.iter().map(|p| Circle::new(*p, 4, c.filled())))?;
        }
        chart
            .configure_series_labels()
            .position(legend_position(&a.legend))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()?;
        root.present()?;
    }
    image::RgbImage::from_raw(w, h, buf)
        .ok_or("plot buffer has the wrong size")?
        .save(&a.out)?;
    Ok(())
}

fn main() {
    let run = || -> Result<(), Box<dyn std::error::Error>> {
        let a = parse_args()?;
        let font: &'static [u8] = Box::leak(
            std::fs::read(&a.font)
                .map_err(|e| format!("font {}: {e}", a.font.display()))?
                .into_boxed_slice(),
        );
        register_font("sans-serif", FontStyle::Normal, font)
            .map_err(|_| format!("{}: not a font ab_glyph reads", a.font.display()))?;
        let series = read_series(&a)?;
        draw(&a, &series)
    };
    if let Err(e) = run() {
        eprintln!("bench-plot: {e}");
        std::process::exit(1);
    }
}
