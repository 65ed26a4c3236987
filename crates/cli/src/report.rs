//! A small document model rendered twice: Markdown (figures beside it as SVG) and
//! self-contained HTML (figures embedded as PNG).

use anyhow::{Context, Result};
use base64::Engine;
use std::path::Path;

/// A block of the report.
pub enum Block {
    /// Heading of a level (1–3).
    Heading(u8, String),
    /// A paragraph (plain text; `**bold**` allowed in Markdown, shown as is in HTML).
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

    /// Self-contained HTML: the PNG of every figure embedded.
    pub fn html(&self, dir: &Path, title: &str) -> Result<String> {
        let mut out = format!(
            "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{}</title>\n<style>body{{font-family:sans-serif;max-width:1050px;margin:2em auto;line-height:1.45}}table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #bbb;padding:3px 8px;text-align:right}}th{{background:#eee}}img{{max-width:100%}}figcaption{{font-style:italic}}</style></head><body>\n",
            esc(title)
        );
        for b in &self.blocks {
            match b {
                Block::Heading(l, t) => out += &format!("<h{l}>{}</h{l}>\n", esc(t)),
                Block::Para(t) => out += &format!("<p>{}</p>\n", esc(t).replace("**", "")),
                Block::List(items) => {
                    out += "<ul>\n";
                    for i in items {
                        out += &format!("<li>{}</li>\n", esc(i).replace("**", ""));
                    }
                    out += "</ul>\n";
                }
                Block::Table(h, rows) => {
                    out += "<table><tr>";
                    for c in h {
                        out += &format!("<th>{}</th>", esc(c));
                    }
                    out += "</tr>\n";
                    for r in rows {
                        out += "<tr>";
                        for c in r {
                            out += &format!("<td>{}</td>", esc(c));
                        }
                        out += "</tr>\n";
                    }
                    out += "</table>\n";
                }
                Block::Figure(stem, cap) => {
                    let png = dir.join(format!("{stem}.png"));
                    let bytes = std::fs::read(&png)
                        .with_context(|| format!("cannot read {}", png.display()))?;
                    let b64 = base64::engine::general_purpose::STANDARD.encode(bytes);
                    out += &format!(
                        "<figure><img alt=\"{}\" src=\"data:image/png;base64,{b64}\"><figcaption>{}</figcaption></figure>\n",
                        esc(cap),
                        esc(cap)
                    );
                }
            }
        }
        out += "</body></html>\n";
        Ok(out)
    }
}
