//! `reproduce`'s report.html in a real browser (headless Chromium): every figure loads, the
//! visible text holds no Markdown markers, and on a phone-sized window the page does not
//! overflow sideways. Skipped, with the reason printed, where Chromium is absent; under
//! `CI=true` (where `.ci/run` installs Debian's `chromium`) a missing browser fails.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn chromium() -> Option<PathBuf> {
    ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.exists())
}

/// Loads `page` in headless Chromium at `width`×`height` and returns the DOM after load.
fn dump_dom(browser: &Path, page: &Path, profile: &Path, width: u32, height: u32) -> String {
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            &format!("--user-data-dir={}", profile.display()),
            &format!("--window-size={width},{height}"),
            "--virtual-time-budget=10000",
            "--dump-dom",
        ])
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs");
    assert!(
        out.status.success(),
        "chromium: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// What the probe script saw.
fn probe(dom: &str) -> serde_json::Value {
    let start = dom.find("<pre id=\"probe\">").expect("the probe ran") + 16;
    let end = start + dom[start..].find("</pre>").unwrap();
    let text = dom[start..end]
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&");
    serde_json::from_str(&text).unwrap()
}

#[test]
fn the_report_renders_in_a_browser() {
    let Some(browser) = chromium() else {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true but no Chromium: .ci/run installs Debian's chromium"
        );
        eprintln!("skipped: no Chromium here (Debian's `chromium`; .ci/run installs it)");
        return;
    };
    let dir = common::scratch("browser");
    let out = dir.join("reproduce");
    let _ = std::fs::remove_dir_all(&out);
    let run = common::run(&[
        "reproduce",
        "--quick",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    // A copy of the page with a probe that reports what the browser shows.
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let script = r#"<script>
window.addEventListener('load', () => {
  const imgs = [...document.images];
  const r = {
    images: imgs.length,
    loaded: imgs.filter(i => i.complete && i.naturalWidth > 0).length,
    overflow: document.documentElement.scrollWidth > window.innerWidth + 1,
    scrolling: [...document.querySelectorAll('table')]
      .filter(t => t.scrollWidth > t.clientWidth + 1).length,
    text: document.body.innerText,
  };
  const pre = document.createElement('pre');
  pre.id = 'probe';
  pre.textContent = JSON.stringify(r);
  document.body.appendChild(pre);
});
</script></body>"#;
    let page = dir.join("probe.html");
    std::fs::write(&page, html.replacen("</body>", script, 1)).unwrap();
    for (width, height) in [(1280, 900), (390, 844)] {
        let profile = dir.join(format!("profile-{width}"));
        let r = probe(&dump_dom(&browser, &page, &profile, width, height));
        let figures = html.matches("<img ").count();
        assert!(figures >= 7, "{figures} figures in the page");
        assert_eq!(r["images"], figures, "{width}px");
        assert_eq!(r["loaded"], figures, "{width}px: not every figure loaded");
        assert_eq!(
            r["overflow"], false,
            "{width}px: the page overflows sideways"
        );
        // Issue 29, item 13: on a desktop window every table fits (none scrolls sideways,
        // hiding columns from a screenshot); on a phone wide ones may scroll.
        if width >= 1280 {
            assert_eq!(r["scrolling"], 0, "{width}px: a table scrolls sideways");
        }
        let text = r["text"].as_str().unwrap();
        assert!(text.contains("Table 3"), "{width}px: no report text");
        assert!(
            !text.contains(". channel exponents"),
            "a sentence starts in lower case"
        );
        assert!(
            text.contains("not flown: R = 0.165 m") || text.contains("Not flown — R = 0.165 m")
        );
        let retrim = text
            .split("vertical 6 m/s, re-trimmed to ")
            .nth(1)
            .unwrap_or("");
        let rpm: f64 = retrim
            .split(" rpm")
            .next()
            .unwrap_or("")
            .parse()
            .unwrap_or(0.0);
        assert!(
            rpm > 10_000.0,
            "the re-trimmed case's rotor speed: `{}`",
            &retrim[..retrim.len().min(30)]
        );
        // The paper it reproduces and the command that made it.
        assert!(text.contains("Quantitative Stability Analysis of an Unmanned Tethered Quadrotor"));
        assert!(text.contains("tetherlyap reproduce --quick"));
        for marker in ["**", "`", "](", "|---", "<img", "\\*"] {
            assert!(
                !text.contains(marker),
                "{width}px: literal Markdown `{marker}` in the visible text"
            );
        }
    }
}
