//! Assembles the page: the template (`assets/report.html`) with its style, the vendored uPlot,
//! the page script and the data inlined, so that the file needs nothing beside it.

use crate::{Kind, Problem};
use serde_json::{json, Value};

const TEMPLATE: &str = include_str!("../assets/report.html");
const STYLE: &str = include_str!("../assets/report.css");
const SCRIPT: &str = include_str!("../assets/report.js");
const UPLOT_JS: &str = include_str!("../assets/vendor/uplot/uPlot.iife.min.js");
const UPLOT_CSS: &str = include_str!("../assets/vendor/uplot/uPlot.min.css");

/// JSON that is safe inside a `<script>` element (no `</script>` or `<!--` can appear).
fn script_json(v: &Value) -> String {
    v.to_string().replace('<', "\\u003c")
}

/// The whole page of `kind` titled `title`, from its data and base64 frame bytes.
pub fn assemble(kind: Kind, title: &str, content: (Value, String), problems: &[Problem]) -> String {
    let (data, frames) = content;
    let page = json!({
        "kind": kind.name(),
        "title": title,
        "version": env!("CARGO_PKG_VERSION"),
        "problems": problems.iter().map(|p| json!({"file": p.file, "message": p.message}))
            .collect::<Vec<_>>(),
        "data": data,
    });
    // Each placeholder once, in this order, so that no inlined text is searched again.
    let mut out = String::with_capacity(TEMPLATE.len() + frames.len() + 200_000);
    let mut rest = TEMPLATE;
    let parts: [(&str, &str); 6] = [
        (
            "{{TITLE}}",
            &html_escape(&format!("regolith {}: {title}", kind.name())),
        ),
        ("{{UPLOT_CSS}}", UPLOT_CSS),
        ("{{STYLE}}", STYLE),
        ("{{DATA}}", &script_json(&page)),
        ("{{FRAMES}}", &frames),
        (
            "{{SCRIPTS}}",
            &format!("<script>{UPLOT_JS}</script>\n<script>{SCRIPT}</script>"),
        ),
    ];
    for (mark, text) in parts {
        let at = rest
            .find(mark)
            .expect("the template has every placeholder in order");
        out.push_str(&rest[..at]);
        out.push_str(text);
        rest = &rest[at + mark.len()..];
    }
    out.push_str(rest);
    out
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_cannot_close_its_script_element() {
        let p = assemble(
            Kind::Run,
            "a<b",
            (
                json!({"scenario": "</script><script>alert(1)</script>"}),
                "QUJD".into(),
            ),
            &[],
        );
        assert_eq!(
            p.matches("</script>").count(),
            4,
            "only the page's own elements"
        );
        assert!(p.contains("<title>regolith run: a&lt;b</title>"));
        assert!(p.contains(">QUJD</script>"));
        assert!(!p.contains("{{"), "every placeholder filled");
    }
}
