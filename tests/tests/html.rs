//! The HTML documents (`versor doc --format html`, and the fragment rustdoc shows): checked in,
//! current, well-formed, and typeset by a real browser where one is installed.

use versor_cli::docgen::{self, Page};

/// Every checked-in page, by the path `docgen::shipped_pages` gives it.
const CHECKED_IN: &[(&str, &str)] = &[
    ("docs/derivation.html", include_str!("../../docs/derivation.html")),
    ("docs/derivations/axis-angle.html", include_str!("../../docs/derivations/axis-angle.html")),
    (
        "docs/derivations/axis-angle-angles.html",
        include_str!("../../docs/derivations/axis-angle-angles.html"),
    ),
    ("docs/derivations/euler-zyx.html", include_str!("../../docs/derivations/euler-zyx.html")),
    ("docs/derivations/euler-zyx-angles.html", include_str!("../../docs/derivations/euler-zyx-angles.html")),
    ("docs/derivations/facts.html", include_str!("../../docs/derivations/facts.html")),
    ("docs/derivations/forms.html", include_str!("../../docs/derivations/forms.html")),
    ("docs/derivations/jacobians.html", include_str!("../../docs/derivations/jacobians.html")),
    ("docs/derivations/rotate-vector.html", include_str!("../../docs/derivations/rotate-vector.html")),
    ("docs/derivations/shepperd.html", include_str!("../../docs/derivations/shepperd.html")),
    ("docs/derivations/sola.html", include_str!("../../docs/derivations/sola.html")),
    ("docs/derivations/trawny.html", include_str!("../../docs/derivations/trawny.html")),
];

const RUSTDOC_FRAGMENT: &str = include_str!("../../core/src/derivation.html");

fn checked_in(path: &str) -> &'static str {
    CHECKED_IN.iter().find(|(p, _)| *p == path).map(|(_, t)| *t).unwrap_or_else(|| {
        panic!("{path} is a shipped derivation's page but is not checked in (add it to CHECKED_IN)")
    })
}

#[test]
fn every_shipped_derivation_has_a_current_page() {
    let pages = docgen::shipped_pages();
    assert_eq!(pages.len(), versor_engine::kernel::SHIPPED.len(), "one page per shipped derivation");
    assert_eq!(pages.len(), CHECKED_IN.len(), "every page is checked in, and nothing else");
    let mut stale = Vec::new();
    for Page { path, command, fresh } in &pages {
        if let Err(e) = docgen::check_page(path, command, fresh, checked_in(path)) {
            stale.push(e);
        }
    }
    assert!(stale.is_empty(), "{}", stale.join("\n"));
}

#[test]
fn the_rustdoc_fragment_is_current() {
    if let Err(e) = docgen::check_page(
        "core/src/derivation.html",
        docgen::RUSTDOC_COMMAND,
        &docgen::annex_rustdoc(),
        RUSTDOC_FRAGMENT,
    ) {
        panic!("{e}");
    }
}

#[test]
fn a_stale_page_is_detected_and_names_the_command() {
    let page = &docgen::shipped_pages()[0];
    let stale = page.fresh.replacen("holds under (A.4)", "holds", 1);
    assert_ne!(stale, page.fresh, "the page should contain a verdict to alter");
    let err = docgen::check_page(&page.path, &page.command, &page.fresh, &stale).expect_err("stale");
    assert!(err.contains(docgen::HTML_COMMAND), "{err}");
    assert!(err.contains("docs/derivation.html") && err.contains("line "), "{err}");
}

/// Parses `text` as XML (the pages are written as well-formed XHTML-compatible HTML): every tag
/// closed and properly nested, every entity known. Returns the element names in document order.
fn xml_elements(text: &str) -> Vec<String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    let mut names = Vec::new();
    let mut depth = 0usize;
    loop {
        match reader.read_event() {
            Ok(Event::Start(e)) => {
                depth += 1;
                names.push(e.name().as_ref().to_string());
            }
            Ok(Event::Empty(e)) => names.push(e.name().as_ref().to_string()),
            Ok(Event::End(_)) => depth -= 1,
            Ok(Event::GeneralRef(r)) => {
                let name = r.to_string();
                let known = ["amp", "lt", "gt", "quot", "apos"].contains(&name.as_str())
                    || r.resolve_char_ref().ok().flatten().is_some();
                assert!(known, "unknown entity &{name}; at {}", reader.buffer_position());
            }
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!("not well-formed at byte {}: {e}", reader.error_position()),
        }
    }
    assert_eq!(depth, 0, "unclosed elements at the end");
    names
}

#[test]
fn every_page_is_well_formed_and_has_mathematics() {
    for Page { path, fresh, .. } in docgen::shipped_pages() {
        let names = xml_elements(&fresh);
        let count = |n: &str| names.iter().filter(|x| *x == n).count();
        assert!(count("math") > 5, "{path}: {} <math> elements", count("math"));
        assert!(count("mi") > 20 && count("mo") > 20, "{path}");
        assert_eq!(count("script"), 0, "{path}: no script");
        assert_eq!(count("link"), 0, "{path}: nothing fetched");
        assert!(!fresh.contains("http://") && !fresh.contains("https://"), "{path}: no network");
        assert!(!fresh.contains("\\frac") && !fresh.contains("$$"), "{path}: no LaTeX left");
    }
}

#[test]
fn the_annex_page_shows_badges_errata_side_by_side_and_kernels() {
    let page = docgen::annex_html();
    for needle in [
        "<span class=\"label\">(A.38)</span>",
        "<span class=\"badge b-under\">holds under (A.4), (A.7)",
        "<span class=\"badge b-holds\">holds</span>",
        "<span class=\"badge b-hypothesis\">hypothesis</span>",
        "<span class=\"badge b-erratum\">erratum</span>",
        "<div class=\"printed\"><h4>printed</h4>",
        "<div class=\"reading\"><h4>corrected, and checked</h4>",
        "<h2 id=\"kernels\">Generated kernels</h2>",
        "<code>rotation_unit</code>",
        "9 mul",
        "Expanded entries compared",
        "<mtable>",
        "<span class=\"badge b-verified\">verified</span>",
        "prefers-color-scheme: dark",
    ] {
        assert!(page.contains(needle), "missing {needle:?}");
    }
    // One section per labelled equation of the annex, each with an anchor.
    let r = versor_engine::replay(versor_engine::ANNEX_A_NAME, versor_engine::ANNEX_A, &Default::default());
    for item in r.items.iter().filter(|i| i.label.is_some() && !i.links.is_empty()) {
        let id = format!("id=\"eq-{}\"", item.label.as_deref().unwrap_or_default());
        assert!(page.contains(&id), "missing {id}");
    }
}

#[test]
fn a_failing_file_shows_the_counterexample_in_mathml() {
    let src = include_str!("../../docs/examples/flipped.versor");
    let page = docgen::document_html("flipped.versor", src, &Default::default(), Vec::new());
    xml_elements(&page);
    // The point's q0, typeset as a number (a fraction, not as text).
    let r = versor_engine::replay("flipped.versor", src, &Default::default());
    let Some(versor_engine::check::Verdict::Fails(f)) = r.item("F.2").map(|i| &i.links[0].verdict) else {
        panic!("(F.2) fails")
    };
    let q0 = f.point.iter().find(|(v, _)| r.var_name(*v) == "q0").map(|(_, x)| x).expect("q0");
    assert!(q0.as_rational().is_some_and(|x| !x.is_integer()), "a fractional q0: {q0}");
    let q0 =
        format!("<msub><mi>q</mi><mn>0</mn></msub><mo>=</mo>{}", versor_engine::report::mathml::number(q0));
    for needle in [
        "<span class=\"badge b-fails\">FAILS</span>",
        "<span class=\"badge b-not-verified\">NOT verified</span>",
        "<div class=\"failure\">",
        "entry (1,2) differs",
        "Counterexample (which satisfies (F.1))",
        q0.as_str(),
    ] {
        assert!(page.contains(needle), "missing {needle:?}");
    }
    assert!(q0.contains("<mfrac>"), "{q0}");
    // Not a shipped derivation: no kernels are claimed for it.
    assert!(!page.contains("Generated kernels"));
}

#[test]
fn hostile_text_is_escaped() {
    let src = "> <script>alert(1)</script> & \"quotes\"\nsymbols a\n(X.1) a = a\n(X.2) a = <a a a>\n";
    let page = docgen::document_html("x<y>.versor", src, &Default::default(), Vec::new());
    let names = xml_elements(&page);
    assert!(!names.iter().any(|n| n == "script" || n == "y"), "markup from the file leaked");
    assert!(page.contains("&lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;quotes&quot;"));
    assert!(page.contains("x&lt;y&gt;.versor"));
    assert!(page.contains("<span class=\"badge b-error\">error"), "the type error is shown");
}

#[test]
fn the_rustdoc_fragment_is_one_html_block() {
    let (summary, block) = RUSTDOC_FRAGMENT.split_once("\n\n").expect("a summary line, then the block");
    assert!(!summary.contains('<'), "the summary is plain Markdown");
    // A blank line would end Markdown's HTML block and expose the rest to Markdown.
    assert!(!block.contains("\n\n"), "a blank line inside the HTML block");
    assert!(block.starts_with("<div class=\"versor-doc\">"));
    let names = xml_elements(block);
    assert!(names.iter().filter(|n| *n == "math").count() > 50);
    assert!(!block.contains('$') && !block.contains("\\frac"), "no LaTeX");
    let lib = include_str!("../../core/src/lib.rs");
    assert!(lib.contains("#[doc = include_str!(\"derivation.html\")]"), "lib.rs shows the fragment");
}

mod chromium {
    //! Renders the annex page in headless Chromium (Debian's `chromium`). Skipped, with the
    //! reason printed, where it is not installed; `.ci/run` does not need it.

    use std::path::{Path, PathBuf};
    use std::process::Command;

    const CHROMIUM: &str = "/usr/bin/chromium";

    fn chromium() -> Option<&'static str> {
        if Path::new(CHROMIUM).exists() {
            Some(CHROMIUM)
        } else {
            eprintln!("SKIPPED: {CHROMIUM} is not installed (apt-get install chromium to run this test)");
            None
        }
    }

    fn temp_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("versor-html-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("temp dir");
        dir
    }

    fn run(bin: &str, dir: &Path, extra: &[String], page: &Path) -> std::process::Output {
        let profile = dir.join("profile");
        let mut args: Vec<String> = [
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--force-color-profile=srgb",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        args.push(format!("--user-data-dir={}", profile.display()));
        args.extend(extra.iter().cloned());
        args.push(format!("file://{}", page.display()));
        let out = Command::new(bin).args(&args).output().expect("chromium runs");
        assert!(out.status.success(), "chromium failed: {}", String::from_utf8_lossy(&out.stderr));
        out
    }

    /// Renders `page` to a PNG of the given size and returns its RGBA pixels.
    pub fn screenshot(page: &Path, out: &Path, width: u32, height: u32) -> Option<Vec<u8>> {
        let bin = chromium()?;
        let dir = temp_dir("shot");
        let _ = std::fs::remove_file(out);
        run(
            bin,
            &dir,
            &[format!("--screenshot={}", out.display()), format!("--window-size={width},{height}")],
            page,
        );
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(out).expect("a PNG was written")));
        let mut reader = decoder.read_info().expect("a PNG");
        let mut buf = vec![0; reader.output_buffer_size().expect("size")];
        let info = reader.next_frame(&mut buf).expect("a frame");
        assert_eq!((info.width, info.height), (width, height), "the asked size");
        let rgba: Vec<u8> = match info.color_type {
            png::ColorType::Rgba => buf[..info.buffer_size()].to_vec(),
            png::ColorType::Rgb => {
                buf[..info.buffer_size()].chunks(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect()
            }
            other => panic!("unexpected PNG colour type {other:?}"),
        };
        let _ = std::fs::remove_dir_all(&dir);
        Some(rgba)
    }

    /// The fraction of pixels that differ from the top-left (background) pixel.
    pub fn ink(rgba: &[u8]) -> f64 {
        let bg = &rgba[..4];
        let px = rgba.chunks(4).filter(|p| p.iter().zip(bg).any(|(a, b)| a.abs_diff(*b) > 24)).count();
        px as f64 / (rgba.len() / 4) as f64
    }

    #[test]
    fn the_annex_page_renders_as_typeset_mathematics() {
        let dir = temp_dir("annex");
        let page = dir.join("derivation.html");
        std::fs::write(&page, versor_cli::docgen::annex_html()).expect("write the page");
        let Some(rgba) = screenshot(&page, &dir.join("shot.png"), 1200, 2000) else { return };
        let ink = ink(&rgba);
        assert!(ink > 0.02 && ink < 0.6, "the page looks blank or flooded: {:.1}% ink", ink * 100.0);
        // Distinct colours: text, the badges' green and blue, the rules.
        let green = rgba.chunks(4).filter(|p| p[1] > 100 && p[0] < 60 && p[2] < 90).count();
        assert!(green > 200, "no green badge pixels ({green})");
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// MathML is laid out as mathematics, not as inline text: a copy of the page with a probe
    /// script (the checked-in page has none) measures the boxes, and `--dump-dom` reports them.
    #[test]
    fn the_browser_lays_out_mathml() {
        let Some(bin) = chromium() else { return };
        let dir = temp_dir("dom");
        let page = dir.join("probe.html");
        let probe = r#"<script>
addEventListener('load', () => {
  const ns = 'http://www.w3.org/1998/Math/MathML';
  const all = document.querySelectorAll('math');
  const mathml = [...all].filter(m => m.namespaceURI === ns).length;
  // A fraction stacks its numerator above its denominator; a subscript is set lower than its
  // base and in a smaller font (MathML's script level); a matrix is a table several rows high.
  // Each: how many are shown (the expanded entries are in closed <details>, with empty boxes),
  // and how many of those are laid out so.
  const box = e => e.getBoundingClientRect();
  const count = (tag, ok) => { const e = [...document.getElementsByTagNameNS(ns, tag)].filter(x => box(x).height > 0); return [e.length, e.filter(ok).length]; };
  const fr = count('mfrac', f => box(f.children[0]).bottom <= box(f.children[1]).top + 1);
  const size = e => parseFloat(getComputedStyle(e).fontSize);
  const sub = count('msub', s => box(s.children[1]).top > box(s.children[0]).top + 1 && size(s.children[1]) < size(s.children[0]));
  const tab = count('mtable', t => t.children.length < 2 || box(t).height > 1.5 * box(t.children[0]).height);
  document.body.setAttribute('data-probe', [all.length, mathml, ...fr, ...sub, ...tab].join(' '));
});
</script>"#;
        let html = versor_cli::docgen::annex_html().replace("</body>", &format!("{probe}</body>"));
        std::fs::write(&page, html).expect("write the probe page");
        let out = run(bin, &dir, &["--dump-dom".to_string(), "--window-size=1200,2000".to_string()], &page);
        let dom = String::from_utf8_lossy(&out.stdout);
        let probe = dom
            .split("data-probe=\"")
            .nth(1)
            .and_then(|s| s.split('"').next())
            .unwrap_or_else(|| panic!("the probe did not run: {}", &dom[..dom.len().min(400)]));
        let n: Vec<usize> = probe.split(' ').map(|x| x.parse().expect("a count")).collect();
        let [all, mathml, fractions, stacked, subs, lowered, tables, tall] = n[..] else {
            panic!("probe {probe}")
        };
        assert!(all > 50, "{all} math elements");
        assert_eq!(mathml, all, "every <math> is in the MathML namespace");
        assert!(fractions > 0 && stacked == fractions, "{stacked} of {fractions} fractions stacked");
        assert!(subs > 50 && lowered == subs, "{lowered} of {subs} subscripts lowered");
        assert!(tables > 5 && tall == tables, "{tall} of {tables} tables laid out in rows");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
