//! The charts of `regolith sweep`: line charts as self-contained SVG files (no font file and
//! no dependency, they open in any browser), which metrics get a chart, and their axis labels.
//! Their axes are [`crate::axis`]'s, as are the time-series plots'.

use crate::axis::Axis;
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
/// Padding of each axis beyond the data, as a fraction of the data's span.
const PAD: f64 = 0.06;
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

/// Figures of a case's `summary.json` that say how the run went, not what it measured:
/// no chart of them is drawn.
pub const BOOKKEEPING: [&str; 10] = [
    "steps",
    "samples",
    "sim_time",
    "wall_seconds",
    "threads",
    "grain_steps_per_second",
    "dt",
    "critical_dt",
    "filter_window",
    "filter_order",
];

/// Whether `metric` is bookkeeping ([`BOOKKEEPING`]) rather than a result worth a chart.
pub fn is_bookkeeping(metric: &str) -> bool {
    BOOKKEEPING.contains(&metric)
}

/// Unit of a scenario key or summary metric, by the last part of its dotted name; `None`
/// when unknown.
pub fn unit_of(key: &str) -> Option<&'static str> {
    let name = key.rsplit('.').next().unwrap_or(key);
    Some(match name {
        "dt"
        | "critical_dt"
        | "duration"
        | "settle_time"
        | "interval"
        | "profile_interval"
        | "remove_at"
        | "sim_time"
        | "wall_seconds"
        | "drive_time"
        | "impact_time"
        | "peak_torque_time"
        | "last_contact_time"
        | "peak_high_force_time"
        | "stop_time" => "s",
        "length" | "depth" | "radius" | "radius_min" | "radius_max" | "thickness"
        | "lug_length" | "lug_width" | "x0" | "x" | "play" | "gap" | "pivot_height"
        | "bar_thickness" | "circle_radius" | "skin" | "mean_sinkage" | "distance"
        | "surface_height" | "penetration" | "max_penetration" | "initial_height"
        | "final_front" | "final_height" | "ymax" | "ymean" => "m",
        "mass" => "kg",
        "inertia" => "kg m^2",
        "density" | "bar_density" => "kg/m^3",
        "kn" | "kt" => "N/m",
        "cn" | "ct" => "N s/m",
        "young" => "Pa",
        "load"
        | "traction_load"
        | "high_force"
        | "mean_gross_traction"
        | "mean_drawbar_pull"
        | "max_contact_force"
        | "mean_reaction_force"
        | "settle_wheel_force_y" => "N",
        "torque" | "mean_torque" | "peak_torque" => "N m",
        "gain" => "N m s/rad",
        "omega" => "rad/s",
        "start_angle" => "rad",
        "speed" | "impact_speed" | "final_speed" => "m/s",
        "mean_power" => "W",
        "kinetic_energy" | "rotational_energy" => "J",
        "slip"
        | "mean_slip"
        | "friction"
        | "wall_friction"
        | "body_friction"
        | "rolling_friction"
        | "restitution"
        | "poisson"
        | "tractive_efficiency"
        | "aspect"
        | "runout_normalized"
        | "final_height_normalized"
        | "rest_fraction"
        | "at_rest"
        | "order"
        | "seed" => "-",
        "grains" | "lugs" | "contacts" | "peak_high_force_grains" => "count",
        "window" => "samples",
        _ => return None,
    })
}

/// Axis label of a key or metric: its name and, when known, its unit in brackets.
pub fn axis_label(key: &str) -> String {
    match unit_of(key) {
        Some(u) => format!("{key} [{u}]"),
        None => key.to_string(),
    }
}

/// The chart as an SVG document.
pub fn to_svg(c: &Chart) -> String {
    let legend = c.series.len() > 1 || c.series.iter().any(|s| !s.label.is_empty());
    let (left, right, top, bottom) = (84.0, if legend { 190.0 } else { 24.0 }, 44.0, 58.0);
    let (pw, ph) = (WIDTH - left - right, HEIGHT - top - bottom);
    let xa = match &c.x_categories {
        Some(cats) => Axis::categories(cats),
        None => Axis::of(
            c.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)),
            PAD,
            7,
        ),
    };
    let ya = Axis::of(
        c.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)),
        PAD,
        6,
    );
    let sx = |x: f64| left + xa.fraction(x) * pw;
    let sy = |y: f64| top + ph - ya.fraction(y) * ph;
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
    for (y, label) in ya.labelled() {
        let py = sy(y);
        let _ = writeln!(
            s,
            "<line x1=\"{left}\" x2=\"{:.1}\" y1=\"{py:.1}\" y2=\"{py:.1}\" stroke=\"#e4e4e4\"/>\
             <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
            left + pw,
            left - 6.0,
            py + 4.0,
            esc(label)
        );
    }
    for (x, label) in xa.labelled() {
        let px = sx(x);
        let _ = writeln!(
            s,
            "<line x1=\"{px:.1}\" x2=\"{px:.1}\" y1=\"{top}\" y2=\"{:.1}\" stroke=\"#e4e4e4\"/>\
             <text x=\"{px:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            top + ph,
            top + ph + 18.0,
            esc(label)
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

    /// The numbers of an SVG's tick labels (`<text ...>LABEL</text>` after a grid line),
    /// y axis first.
    fn tick_texts(svg: &str) -> Vec<String> {
        svg.lines()
            .filter(|l| l.starts_with("<line") && l.contains("#e4e4e4"))
            .filter_map(|l| Some(l.rsplit_once("\">")?.1.strip_suffix("</text>")?.to_string()))
            .collect()
    }

    #[test]
    fn ticks_are_the_axis_routines_and_categories_are_named() {
        let c = Chart {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            x_categories: None,
            series: vec![Series {
                label: String::new(),
                points: vec![(2.0, 0.0037), (13.0, 0.0172)],
            }],
        };
        let ya = Axis::of([0.0037, 0.0172], PAD, 6);
        let xa = Axis::of([2.0, 13.0], PAD, 7);
        assert_eq!(xa.labels, ["2", "4", "6", "8", "10", "12"]);
        let want: Vec<String> = ya.labels.iter().chain(&xa.labels).cloned().collect();
        assert_eq!(tick_texts(&to_svg(&c)), want);
        assert_eq!(ya.labels[0], "0.005");
        let c = Chart {
            x_categories: Some(vec!["linear".into(), "hertz_mindlin".into()]),
            series: vec![Series {
                label: String::new(),
                points: vec![(0.0, 1.0), (1.0, 1.0)],
            }],
            ..c
        };
        let t = tick_texts(&to_svg(&c));
        assert_eq!(t[t.len() - 2..], ["linear", "hertz_mindlin"]);
        // A constant metric: widened 10 % each way, then padded, one label per tick.
        assert_eq!(t[..t.len() - 2], Axis::new(1.0, 1.0, PAD, 6).labels[..]);
    }

    #[test]
    fn labels_carry_units_and_bookkeeping_is_not_plotted() {
        assert_eq!(axis_label("control.slip"), "control.slip [-]");
        assert_eq!(axis_label("wheel.lug_length"), "wheel.lug_length [m]");
        assert_eq!(axis_label("mean_gross_traction"), "mean_gross_traction [N]");
        assert_eq!(axis_label("pendulum.omega"), "pendulum.omega [rad/s]");
        assert_eq!(axis_label("material.kn"), "material.kn [N/m]");
        assert_eq!(axis_label("something_new"), "something_new");
        for k in [
            "steps",
            "samples",
            "wall_seconds",
            "threads",
            "grain_steps_per_second",
        ] {
            assert!(is_bookkeeping(k), "{k}");
        }
        for k in [
            "mean_slip",
            "grains",
            "max_contact_force",
            "settle_time",
            "impact_time",
        ] {
            assert!(!is_bookkeeping(k), "{k}");
            assert!(unit_of(k).is_some(), "{k} has no unit");
        }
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
