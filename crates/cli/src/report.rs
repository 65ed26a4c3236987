//! A small document model rendered as Markdown (figures beside it as SVG), and that
//! Markdown rendered to self-contained HTML (figures embedded as PNG).

use anyhow::{Context, Result};
use base64::Engine;
use pulldown_cmark::{CowStr, Event, Options, Parser, Tag};
use std::path::Path;

/// A block of the report.
pub enum Block {
    /// Heading of a level (1–3).
    Heading(u8, String),
    /// A paragraph (Markdown: `**bold**`, `` `code` ``).
    Para(String),
    /// A bulleted list.
    List(Vec<String>),
    /// A table: header and rows.
    Table(Vec<String>, Vec<Vec<String>>),
    /// A figure: file stem in the output folder (`.svg` and `.png` exist) and caption.
    Figure(String, String),
}

/// A report under construction.
#[derive(Default)]
pub struct Report {
    blocks: Vec<Block>,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl Report {
    /// Adds a block.
    pub fn push(&mut self, b: Block) {
        self.blocks.push(b);
    }

    /// Markdown, figures linked as SVG beside the file.
    pub fn markdown(&self) -> String {
        let mut out = String::new();
        for b in &self.blocks {
            match b {
                Block::Heading(l, t) => out += &format!("{} {t}\n\n", "#".repeat(*l as usize)),
                Block::Para(t) => out += &format!("{t}\n\n"),
                Block::List(items) => {
                    for i in items {
                        out += &format!("- {i}\n");
                    }
                    out += "\n";
                }
                Block::Table(h, rows) => {
                    out += &format!("| {} |\n", h.join(" | "));
                    out += &format!("|{}|\n", vec!["---"; h.len()].join("|"));
                    for r in rows {
                        out += &format!("| {} |\n", r.join(" | "));
                    }
                    out += "\n";
                }
                Block::Figure(stem, cap) => out += &format!("![{cap}]({stem}.svg)\n\n*{cap}*\n\n"),
            }
        }
        out
    }

    /// Self-contained HTML rendered from the same Markdown by a Markdown parser
    /// (pulldown-cmark, with tables): every figure's PNG embedded, readable on a phone
    /// (the viewport follows the device; wide tables scroll).
    pub fn html(&self, dir: &Path, title: &str) -> Result<String> {
        let md = self.markdown();
        let mut missing = None;
        let events = Parser::new_ext(&md, Options::ENABLE_TABLES).map(|ev| match ev {
            Event::Start(Tag::Image {
                link_type,
                dest_url,
                title,
                id,
            }) => {
                let stem = dest_url.strip_suffix(".svg").unwrap_or(&dest_url);
                let png = dir.join(format!("{stem}.png"));
                let dest_url = match std::fs::read(&png) {
                    Ok(bytes) => CowStr::from(format!(
                        "data:image/png;base64,{}",
                        base64::engine::general_purpose::STANDARD.encode(bytes)
                    )),
                    Err(e) => {
                        missing.get_or_insert((png, e));
                        dest_url
                    }
                };
                Event::Start(Tag::Image {
                    link_type,
                    dest_url,
                    title,
                    id,
                })
            }
            other => other,
        });
        let mut body = String::new();
        pulldown_cmark::html::push_html(&mut body, events);
        if let Some((png, e)) = missing {
            return Err(e).with_context(|| format!("cannot read {}", png.display()));
        }
        Ok(format!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n<style>{STYLE}</style></head><body>\n{body}</body></html>\n",
            esc(title)
        ))
    }
}

/// The page's style: one readable column, tables that scroll rather than overflow; numbers
/// never break, a table's last column (its notes) wraps.
const STYLE: &str = "body{font-family:system-ui,sans-serif;max-width:1050px;margin:1.5em auto;padding:0 1em;line-height:1.5}\
table{border-collapse:collapse;margin:1em 0;display:block;overflow-x:auto;max-width:100%}\
td,th{border:1px solid #bbb;padding:2px 6px;text-align:right;white-space:nowrap;font-size:0.92em}th{background:#eee}\
td:last-child{white-space:normal}\
img{max-width:100%;height:auto}code{background:#f3f3f3;padding:0 .2em;border-radius:3px}";
