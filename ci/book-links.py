#!/usr/bin/env python3
"""Checks the built mdBook (docs/book by default) for broken internal links: every relative
href or src of every page must name a file of the book, and a #fragment an id in it.
Links to the web (a scheme) are not followed. Exit 1 with the list of broken links."""
import html.parser
import os
import sys
import urllib.parse

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "docs/book")


class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.links, self.ids = [], set()

    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k in ("id", "name") and v:
                self.ids.add(v)
            if k in ("href", "src") and v:
                self.links.append(v)


pages = {}
for d, _, files in os.walk(root):
    for f in files:
        if f.endswith(".html"):
            p = Page()
            with open(os.path.join(d, f), encoding="utf-8") as fh:
                p.feed(fh.read())
            pages[os.path.join(d, f)] = p

# mdBook's own pages and assets are not ours to check.
skip = {"print.html", "404.html", "toc.html"}
broken = []
for path, page in sorted(pages.items()):
    if os.path.basename(path) in skip:
        continue
    for link in page.links:
        u = urllib.parse.urlsplit(link)
        if u.scheme or link.startswith("//") or link.startswith("mailto:"):
            continue
        target = path if not u.path else os.path.normpath(
            os.path.join(os.path.dirname(path), urllib.parse.unquote(u.path)))
        rel = os.path.relpath(path, root)
        if not os.path.exists(target):
            broken.append(f"{rel}: {link}: no file {os.path.relpath(target, root)}")
        elif u.fragment and target.endswith(".html"):
            ids = pages[target].ids if target in pages else set()
            if urllib.parse.unquote(u.fragment) not in ids:
                broken.append(f"{rel}: {link}: no #{u.fragment} in {os.path.relpath(target, root)}")

print(f"book-links: {len(pages)} pages, {len(broken)} broken internal links")
for b in broken:
    print("  " + b)
sys.exit(1 if broken else 0)
