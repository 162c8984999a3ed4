//! A report as a document: headings, text, tables and figures, written as `report.md` (figures
//! linked as `.svg` files beside it) and as a self-contained `report.html` (figures inline, no
//! external resource). Deterministic: no timestamps.

use std::fmt::Write as _;

use super::svg::esc;

/// One block of a report.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A section heading.
    Heading(String),
    /// A paragraph (plain text).
    Text(String),
    /// A table: header cells and rows.
    Table {
        /// Column headers.
        head: Vec<String>,
        /// Rows of cells.
        rows: Vec<Vec<String>>,
    },
    /// A figure: file stem (`<stem>.svg`), caption and the SVG document.
    Figure {
        /// File stem.
        stem: String,
        /// Caption.
        caption: String,
        /// The SVG text.
        svg: String,
    },
}

/// A titled list of blocks.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Document {
    /// Report title.
    pub title: String,
    /// Content in order.
    pub blocks: Vec<Block>,
}

impl Document {
    /// A document with a title and no content.
    pub fn new(title: &str) -> Self {
        Document { title: title.into(), blocks: Vec::new() }
    }

    /// Appends a block.
    pub fn push(&mut self, block: Block) {
        self.blocks.push(block);
    }

    /// Appends a figure from its stem, caption and SVG text.
    pub fn figure(&mut self, stem: &str, caption: &str, svg: String) {
        self.blocks.push(Block::Figure { stem: stem.into(), caption: caption.into(), svg });
    }

    /// The Markdown text; figures are image links to `<stem>.svg`.
    pub fn markdown(&self) -> String {
        let mut out = format!("# {}\n\n", self.title);
        for b in &self.blocks {
            match b {
                Block::Heading(h) => _ = write!(out, "## {h}\n\n"),
                Block::Text(t) => _ = write!(out, "{t}\n\n"),
                Block::Table { head, rows } => {
                    let cells = |r: &[String]| {
                        format!("| {} |\n", r.iter().map(|c| c.replace('|', "\\|")).collect::<Vec<_>>().join(" | "))
                    };
                    out.push_str(&cells(head));
                    out.push_str(&format!("|{}\n", "---|".repeat(head.len())));
                    rows.iter().for_each(|r| out.push_str(&cells(r)));
                    out.push('\n');
                }
                Block::Figure { stem, caption, .. } => _ = write!(out, "![{caption}]({stem}.svg)\n\n*{caption}*\n\n"),
            }
        }
        out
    }

    /// A self-contained HTML page: inline SVG, inline CSS, no scripts, no external URLs.
    pub fn html(&self) -> String {
        let mut out = String::from("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
        let _ = writeln!(out, "<title>{}</title>", esc(&self.title));
        out.push_str(STYLE);
        let _ = write!(out, "</head>\n<body>\n<h1>{}</h1>\n", esc(&self.title));
        for b in &self.blocks {
            match b {
                Block::Heading(h) => _ = writeln!(out, "<h2>{}</h2>", esc(h)),
                Block::Text(t) => _ = writeln!(out, "<p>{}</p>", esc(t)),
                Block::Table { head, rows } => {
                    out.push_str("<div class=\"table\">\n<table>\n<tr>");
                    head.iter().for_each(|h| _ = write!(out, "<th>{}</th>", esc(h)));
                    out.push_str("</tr>\n");
                    for r in rows {
                        out.push_str("<tr>");
                        r.iter().for_each(|c| _ = write!(out, "<td>{}</td>", cell(c)));
                        out.push_str("</tr>\n");
                    }
                    out.push_str("</table>\n</div>\n");
                }
                Block::Figure { caption, svg, .. } => {
                    // Inline SVG needs no namespace declaration in HTML.
                    let svg = svg.replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1);
                    let _ = writeln!(out, "<figure>\n{svg}<figcaption>{}</figcaption>\n</figure>", esc(caption));
                }
            }
        }
        out.push_str("</body>\n</html>\n");
        out
    }

    /// Every file of the report: `report.md`, `report.html` and one `<stem>.svg` per figure.
    pub fn files(&self) -> Vec<(String, String)> {
        let mut files = vec![("report.md".to_string(), self.markdown()), ("report.html".to_string(), self.html())];
        for b in &self.blocks {
            if let Block::Figure { stem, svg, .. } = b {
                files.push((format!("{stem}.svg"), svg.clone()));
            }
        }
        files
    }
}

/// The page style. Text and figures keep a 1100 px column; a table may use the whole window
/// (less 2em a side), centred on the page, and scrolls sideways only when even that is too
/// narrow. Table text is small; headers wrap between words, cells only after `, ` or `; ` (see
/// [`cell`]).
const STYLE: &str = "<style>\nbody { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }\n\
.table { width: calc(100vw - 4em); margin: 1em 0 1em calc(50% - 50vw + 2em); overflow-x: auto; }\n\
table { border-collapse: collapse; margin: 0 auto; font-size: 12px; }\n\
th, td { border: 1px solid #ccc; padding: 2px 4px; text-align: right; }\n\
th { background: #f2f2f2; vertical-align: bottom; }\nfigure { margin: 1.5em 0; overflow-x: auto; }\n\
figcaption { font-style: italic; color: #555; }\n</style>\n";

/// A table cell as HTML: escaped, and breakable only after `, ` and `; `, so that a number
/// with its unit (`20.00°`, `holding by 10.00°`) stays on one line while a list may wrap.
fn cell(text: &str) -> String {
    let mut out = String::new();
    let mut prev = ' ';
    for ch in text.chars() {
        if ch == ' ' && prev != ',' && prev != ';' {
            out.push('\u{a0}');
        } else {
            out.push(ch);
        }
        prev = ch;
    }
    esc(&out)
}

/// A table as fixed-width text (terminal output), columns padded to their widest cell: names
/// (the `candidate` column) flush left, numbers flush right.
pub fn text_table(head: &[String], rows: &[Vec<String>]) -> String {
    let width =
        |i: usize| rows.iter().map(|r| r[i].chars().count()).chain([head[i].chars().count()]).max().unwrap_or(0);
    let widths: Vec<usize> = (0..head.len()).map(width).collect();
    let line = |cells: &[String]| {
        let padded: Vec<String> = cells
            .iter()
            .zip(&widths)
            .zip(head)
            .map(|((c, w), h)| if h == "candidate" { format!("{c:<w$}") } else { format!("{c:>w$}") })
            .collect();
        format!("{}\n", padded.join("  ").trim_end())
    };
    let mut out = line(head);
    rows.iter().for_each(|r| out.push_str(&line(r)));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn html_cells_break_only_after_commas_and_semicolons() {
        assert_eq!(cell("elevation 20.00°, tilt 0.00°"), "elevation\u{a0}20.00°, tilt\u{a0}0.00°");
        assert_eq!(cell("holding by 10.00°; a < b"), "holding\u{a0}by\u{a0}10.00°; a\u{a0}&lt;\u{a0}b");
        let mut doc = Document::new("t");
        doc.push(Block::Table { head: vec!["a b".into()], rows: vec![vec!["1 m".into()], vec!["2".into()]] });
        let html = doc.html();
        assert!(html.contains("<div class=\"table\">\n<table>\n<tr><th>a b</th></tr>"), "{html}");
        assert_eq!(html.matches("<td>").count(), 2);
        assert!(html.contains("<td>1\u{a0}m</td>"));
    }
}
