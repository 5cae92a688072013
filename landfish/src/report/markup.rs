//! What every writer of the report's page shares (`html` for the page,
//! `animation` for the animated SVG, `sweeps` for the sweep sections):
//! escaping text for HTML, and a figure's SVG ready to inline.

pub(super) fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

pub(super) fn figure<'a>(figures: &'a [(String, String)], name: &str) -> &'a str {
    figures
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, svg)| svg.trim_start_matches(|c| c != '<'))
        .unwrap_or("")
}
