//! Line charts as self-contained SVG files: no font file and no dependency, they open in any
//! browser. Kept apart from the sweep logic so that it can move to `regolith-viz` later.

use std::fmt::Write;

/// One line of a chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend entry (empty: no legend).
    pub label: String,
    /// (x, y) points, drawn in x order.
    pub points: Vec<(f64, f64)>,
}

/// A chart of one or more lines with markers.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// Title above the plot area.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Names of x = 0, 1, 2, ... when the x values are categories rather than numbers.
    pub x_categories: Option<Vec<String>>,
    /// The lines.
    pub series: Vec<Series>,
}

const WIDTH: f64 = 680.0;
const HEIGHT: f64 = 440.0;
const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

/// Escapes text for SVG.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Axis range of values, padded; a single value gets a range around it.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - d, hi + d);
    }
    let pad = 0.06 * (hi - lo);
    (lo - pad, hi + pad)
}

/// About `n` round tick values inside [lo, hi], and the step between them.
pub fn ticks(lo: f64, hi: f64, n: usize) -> (Vec<f64>, f64) {
    let raw = (hi - lo) / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let t = (first..=last).map(|k| k as f64 * step).collect();
    (t, step)
}

/// A tick label with as many decimals as the step needs.
pub fn tick_label(v: f64, step: f64) -> String {
    let big = v.abs().max(step);
    if v == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&big) {
        return format!("{v:.2e}");
    }
    let decimals =
        (-step.log10().floor()).max(0.0) as usize + usize::from(step_has_half(step) && step < 10.0);
    format!("{v:.decimals$}")
}

fn step_has_half(step: f64) -> bool {
    let m = step / 10f64.powf(step.log10().floor());
    (m - 2.5).abs() < 1e-9
}

/// The chart as an SVG document.
pub fn to_svg(c: &Chart) -> String {
    let legend = c.series.len() > 1 || c.series.iter().any(|s| !s.label.is_empty());
    let (left, right, top, bottom) = (84.0, if legend { 190.0 } else { 24.0 }, 44.0, 58.0);
    let (pw, ph) = (WIDTH - left - right, HEIGHT - top - bottom);
    let (x0, x1) = match &c.x_categories {
        Some(cats) => (-0.5, cats.len().max(1) as f64 - 0.5),
        None => range(c.series.iter().flat_map(|s| s.points.iter().map(|p| p.0))),
    };
    let (y0, y1) = range(c.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let sx = |x: f64| left + (x - x0) / (x1 - x0) * pw;
    let sy = |y: f64| top + ph - (y - y0) / (y1 - y0) * ph;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{HEIGHT}\" \
         viewBox=\"0 0 {WIDTH} {HEIGHT}\" font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(
        s,
        "<rect width=\"{WIDTH}\" height=\"{HEIGHT}\" fill=\"white\"/>\n\
         <text x=\"{}\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">{}</text>",
        left + pw / 2.0,
        esc(&c.title)
    );
    // Grid, ticks and tick labels.
    let (yt, ystep) = ticks(y0, y1, 6);
    for y in yt {
        let py = sy(y);
        let _ = writeln!(
            s,
            "<line x1=\"{left}\" x2=\"{:.1}\" y1=\"{py:.1}\" y2=\"{py:.1}\" stroke=\"#e4e4e4\"/>\
             <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
            left + pw,
            left - 6.0,
            py + 4.0,
            esc(&tick_label(y, ystep))
        );
    }
    let xticks: Vec<(f64, String)> = match &c.x_categories {
        Some(cats) => cats
            .iter()
            .enumerate()
            .map(|(k, n)| (k as f64, n.clone()))
            .collect(),
        None => {
            let (xt, xstep) = ticks(x0, x1, 7);
            xt.into_iter().map(|x| (x, tick_label(x, xstep))).collect()
        }
    };
    for (x, label) in xticks {
        let px = sx(x);
        let _ = writeln!(
            s,
            "<line x1=\"{px:.1}\" x2=\"{px:.1}\" y1=\"{top}\" y2=\"{:.1}\" stroke=\"#e4e4e4\"/>\
             <text x=\"{px:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            top + ph,
            top + ph + 18.0,
            esc(&label)
        );
    }
    let _ = writeln!(
        s,
        "<rect x=\"{left}\" y=\"{top}\" width=\"{pw:.1}\" height=\"{ph:.1}\" fill=\"none\" \
         stroke=\"#333\"/>\n\
         <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\n\
         <text x=\"18\" y=\"{:.1}\" text-anchor=\"middle\" transform=\"rotate(-90 18 {:.1})\">{}</text>",
        left + pw / 2.0,
        HEIGHT - 16.0,
        esc(&c.x_label),
        top + ph / 2.0,
        top + ph / 2.0,
        esc(&c.y_label)
    );
    // Lines and markers.
    for (k, series) in c.series.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        let mut pts: Vec<(f64, f64)> = series
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let path: Vec<String> = pts
            .iter()
            .map(|&(x, y)| format!("{:.1},{:.1}", sx(x), sy(y)))
            .collect();
        if pts.len() > 1 {
            let _ = writeln!(
                s,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"{color}\" stroke-width=\"2\"/>",
                path.join(" ")
            );
        }
        for &(x, y) in &pts {
            let _ = writeln!(
                s,
                "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"4\" fill=\"{color}\"><title>{}</title></circle>",
                sx(x),
                sy(y),
                esc(&format!("{x}, {y}"))
            );
        }
        if legend {
            let ly = top + 10.0 + 20.0 * k as f64;
            let lx = left + pw + 16.0;
            let _ = writeln!(
                s,
                "<line x1=\"{lx:.1}\" x2=\"{:.1}\" y1=\"{ly:.1}\" y2=\"{ly:.1}\" stroke=\"{color}\" \
                 stroke-width=\"2\"/><circle cx=\"{:.1}\" cy=\"{ly:.1}\" r=\"4\" fill=\"{color}\"/>\
                 <text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
                lx + 24.0,
                lx + 12.0,
                lx + 30.0,
                ly + 4.0,
                esc(&series.label)
            );
        }
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside() {
        let (t, step) = ticks(0.0037, 0.0172, 6);
        assert_eq!(step, 0.0025);
        assert!(t.iter().all(|v| (0.0037..=0.0172).contains(v)), "{t:?}");
        assert_eq!(tick_label(t[0], step), "0.0050");
        let (t, step) = ticks(2.0, 13.0, 6);
        assert_eq!(step, 2.0);
        assert_eq!(t, [2.0, 4.0, 6.0, 8.0, 10.0, 12.0]);
        assert_eq!(tick_label(4.0, step), "4");
    }

    #[test]
    fn svg_has_a_line_and_marker_per_point_and_a_legend() {
        let c = Chart {
            title: "mean_sinkage vs slip".into(),
            x_label: "control.slip".into(),
            y_label: "mean_sinkage".into(),
            x_categories: None,
            series: vec![
                Series {
                    label: "lug_length=0.01".into(),
                    points: vec![(0.3, 2.0), (0.1, 1.0), (0.2, 1.5)],
                },
                Series {
                    label: "lug_length=0.015 & <more>".into(),
                    points: vec![(0.1, 3.0), (0.2, f64::NAN)],
                },
            ],
        };
        let svg = to_svg(&c);
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        assert_eq!(svg.matches("<polyline").count(), 1);
        assert_eq!(svg.matches("<circle").count(), 4 + 2);
        assert!(svg.contains("&amp; &lt;more&gt;"));
        // Points are drawn in x order: the polyline's x coordinates increase.
        let line = svg.lines().find(|l| l.starts_with("<polyline")).unwrap();
        let xs: Vec<f64> = line
            .split('"')
            .nth(1)
            .unwrap()
            .split(' ')
            .map(|p| p.split(',').next().unwrap().parse().unwrap())
            .collect();
        assert!(xs.windows(2).all(|w| w[0] < w[1]), "{xs:?}");
    }
}
