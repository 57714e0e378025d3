//! Shared output helpers: JSON arrays and aligned text tables.

use nalgebra::Vector3;
use std::fmt::Write;

/// A vector as a JSON array.
pub fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// A right-aligned text table with a header row.
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these column titles.
    pub fn new(header: &[&str]) -> Self {
        Table {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row (one cell per column).
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    /// The table as text, columns padded to their widest cell.
    pub fn render(&self) -> String {
        let mut width: Vec<usize> = self.header.iter().map(|h| visible_width(h)).collect();
        for row in &self.rows {
            for (w, cell) in width.iter_mut().zip(row) {
                *w = (*w).max(visible_width(cell));
            }
        }
        let mut out = String::new();
        for row in std::iter::once(&self.header).chain(&self.rows) {
            let line: Vec<String> = row
                .iter()
                .zip(&width)
                .map(|(cell, w)| format!("{}{cell}", " ".repeat(w - visible_width(cell))))
                .collect();
            let _ = writeln!(out, "{}", line.join("  ").trim_end());
        }
        out
    }
}

/// The characters of `text` a terminal shows: without the ANSI styles (`ESC [ … m`)
/// of [`crate::ui::paint`], which are dropped when colour is off.
fn visible_width(text: &str) -> usize {
    let mut width = 0;
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        if c == '\x1b' {
            chars.by_ref().find(|&c| c == 'm');
        } else {
            width += 1;
        }
    }
    width
}

/// A number for people: fixed decimals, and no "-0.000".
pub fn num(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn styled_cells_are_padded_by_the_width_they_show() {
        let mut t = Table::new(&["use"]);
        t.row(vec![crate::ui::paint(crate::ui::BAD, "120.0 %")]);
        t.row(vec!["5.0 %".into()]);
        let plain: String = anstream::adapter::strip_str(&t.render()).to_string();
        assert_eq!(plain, "    use\n120.0 %\n  5.0 %\n");
    }
}
