//! The HTML gait report (issue #14): built by the CLI (`analyze --report`) and by the service
//! (`Accept: text/html`), rendered in headless Chromium to PNG, and read back: every figure is
//! there, the page is not blank, every number printed in a figure is the embedded result's
//! number at the printed precision, the CLI and the service give the same file, and a report
//! whose reconstruction check fails says so first.
//!
//! Chromium is needed for the rendering checks: absent, they are skipped with a printed line
//! (a failure when `GAITDECOMP_REQUIRE_SHARED=1`, as in CI, where `.ci/run` installs it).

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common;
use crate::support::*;
use reqwest::blocking::multipart::{Form, Part};
use serde_json::Value;

const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/trials/default_swing");
const MODEL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/fixtures/models/gaitdecomp_default_23dof.osim"
);

/// The README's first command (the built-in model's swing fixture) with `extra` flags.
fn fixture_args(extra: &[&str]) -> Vec<String> {
    let f = |n: &str| format!("{FIXTURE}/{n}");
    let mut a: Vec<String> = [
        "analyze",
        "--model",
        MODEL,
        "--actuators",
        &f("swing_reserve_actuators.xml"),
        "--kinematics",
        &f("swing_Kinematics_q.sto"),
        "--speeds",
        &f("swing_Kinematics_u.sto"),
        "--accelerations",
        &f("swing_Kinematics_dudt.sto"),
        "--forces",
        &f("swing_Actuation_force.sto"),
        "--external-loads",
        &f("swing_grf.xml"),
        "--contact",
        "weld",
        "--contact-bodies",
        "calcn_l",
        "--side",
        "r",
        "--integration",
        "cubic",
        "--from",
        "0",
        "--to",
        "0.143",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    a.extend(extra.iter().map(|s| s.to_string()));
    a
}

/// Runs the CLI; returns its stdout (the JSON) and stderr.
fn run_cli(args: &[String]) -> (Vec<u8>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitdecomp"))
        .args(args)
        .output()
        .expect("run the CLI");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "CLI failed: {err}");
    (out.stdout, err)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gaitdecomp-report-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// The embedded result document.
fn embedded(html: &str) -> Value {
    let open = r#"<script type="application/json" id="gaitdecomp-result">"#;
    let i = html.find(open).expect("embedded result") + open.len();
    let j = i + html[i..].find("</script>").expect("script end");
    serde_json::from_str(&html[i..j]).expect("embedded JSON")
}

/// The attributes of the element whose start tag is `tag` (`<text a="b" ...>`).
fn attributes(tag: &str) -> std::collections::BTreeMap<String, String> {
    let mut out = std::collections::BTreeMap::new();
    let mut rest = tag;
    while let Some(eq) = rest.find("=\"") {
        let name = rest[..eq]
            .rsplit([' ', '<'])
            .next()
            .unwrap_or("")
            .to_string();
        let after = &rest[eq + 2..];
        let end = after.find('"').unwrap();
        out.insert(
            name,
            after[..end].replace("&quot;", "\"").replace("&amp;", "&"),
        );
        rest = &after[end + 1..];
    }
    out
}

/// Every printed number (element with `data-value`): its attributes and its text.
fn printed_numbers(html: &str) -> Vec<(std::collections::BTreeMap<String, String>, String)> {
    let mut out = Vec::new();
    let mut at = 0;
    while let Some(k) = html[at..].find(" data-value=\"") {
        let pos = at + k;
        let start = html[..pos].rfind('<').unwrap();
        let end = pos + html[pos..].find('>').unwrap();
        let text_end = end + html[end..].find("</").unwrap();
        out.push((
            attributes(&html[start..end]),
            html[end + 1..text_end].to_string(),
        ));
        at = end;
    }
    out
}

/// Checks every printed number against the embedded document; returns how many, per figure.
fn check_numbers(html: &str, doc: &Value) -> Vec<usize> {
    let mut per_figure = vec![0; 6];
    for (n, count) in per_figure.iter_mut().enumerate().skip(1) {
        let open = format!(r#"<figure id="fig{n}">"#);
        let i = html
            .find(&open)
            .unwrap_or_else(|| panic!("figure {n} missing"));
        let j = i + html[i..].find("</figure>").unwrap();
        let fig = &html[i..j];
        assert!(
            fig.contains("<svg") && fig.contains("</svg>"),
            "figure {n} has no svg"
        );
        assert!(fig.contains("<figcaption>"), "figure {n} has no caption");
        *count = printed_numbers(fig).len();
    }
    let all = printed_numbers(html);
    assert!(!all.is_empty(), "no printed numbers");
    for (a, text) in &all {
        let prec: usize = a["data-precision"].parse().unwrap();
        let scale: f64 = a["data-scale"].parse().unwrap();
        let sum: f64 = a["data-source"]
            .split(' ')
            .map(|p| {
                doc.pointer(p)
                    .and_then(Value::as_f64)
                    .unwrap_or_else(|| panic!("{p} is not a number in the embedded document"))
            })
            .sum();
        let expected = sum * scale;
        let mut want = format!("{expected:.prec$}");
        if want.starts_with('-') && want[1..].chars().all(|c| c == '0' || c == '.') {
            want.remove(0);
        }
        assert_eq!(
            a["data-value"], want,
            "printed {text} from {} (×{scale}, {prec} decimals)",
            a["data-source"]
        );
        let printed: f64 = a["data-value"].parse().unwrap();
        assert!(
            (printed - expected).abs() <= 0.5 * 10f64.powi(-(prec as i32)) * (1.0 + 1e-9),
            "{printed} vs {expected}"
        );
        // the text shows that number (typographic minus, explicit plus, unit)
        let shown = text.replace('\u{2212}', "-").replace('+', "");
        assert!(
            shown.contains(a["data-value"].as_str()),
            "text '{text}' does not show {}",
            a["data-value"]
        );
    }
    per_figure
}

/// Chromium's command, or None (then the caller skips: printed, recorded; CI fails).
fn chromium() -> Option<String> {
    for c in ["chromium", "chromium-browser", "google-chrome"] {
        let found = Command::new("sh")
            .args(["-c", &format!("command -v {c}")])
            .output()
            .is_ok_and(|o| o.status.success());
        if found {
            return Some(c.to_string());
        }
    }
    if std::env::var("GAITDECOMP_REQUIRE_SHARED").is_ok_and(|v| v == "1") {
        panic!("GAITDECOMP_REQUIRE_SHARED=1 but chromium is not installed (.ci/run installs it)");
    }
    use std::io::Write;
    let thread = std::thread::current();
    let test = thread.name().unwrap_or("a test");
    let _ = writeln!(
        std::io::stderr().lock(),
        "skipped: {test}: chromium not found; the report's rendering check did not run"
    );
    common::record_skip(test, "chromium missing");
    None
}

/// Renders `html` (a file) in headless Chromium at A4 proportions (1240×3508 px, 150 dpi);
/// returns (width, height, RGB pixels).
fn render_png(browser: &str, html: &Path, png: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let profile = tmp(&format!(
        "profile-{}",
        png.file_stem().unwrap().to_string_lossy()
    ));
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
            &format!("--user-data-dir={}", profile.display()),
            &format!("--screenshot={}", png.display()),
            "--window-size=1240,3508",
            &format!("file://{}", html.display()),
        ])
        .output()
        .expect("run chromium");
    assert!(
        png.is_file(),
        "chromium wrote no screenshot: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(png).unwrap()));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let pixels = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|c| {
            if channels >= 3 {
                [c[0], c[1], c[2]]
            } else {
                [c[0], c[0], c[0]]
            }
        })
        .collect();
    (info.width, info.height, pixels)
}

/// The rendered page is not blank and shows the figures' colours.
fn check_png(browser: &str, html: &Path, name: &str) {
    let png = tmp(&format!("{name}.png"));
    let (w, h, px) = render_png(browser, html, &png);
    assert_eq!((w, h), (1240, 3508), "{name}: screenshot size");
    let ink = px.iter().filter(|p| p.iter().any(|&c| c < 200)).count();
    let share = ink as f64 / px.len() as f64;
    // Okabe–Ito blue (#0072B2) and vermillion (#D55E00): the swing and stance bars
    let near = |p: &[u8; 3], q: [u8; 3]| p.iter().zip(q).all(|(a, b)| a.abs_diff(b) < 12);
    let blue = px.iter().filter(|p| near(p, [0x00, 0x72, 0xB2])).count();
    let vermillion = px.iter().filter(|p| near(p, [0xD5, 0x5E, 0x00])).count();
    println!(
        "{name}: {} ({w}×{h}): {:.1} % of the pixels inked, {blue} blue, {vermillion} vermillion",
        png.display(),
        100.0 * share
    );
    assert!(
        share > 0.02,
        "{name}: the page looks blank ({ink} inked pixels)"
    );
    assert!(
        blue > 2000 && vermillion > 2000,
        "{name}: the figures' bars are not drawn"
    );
}

/// Structure, numbers and rendering of one report.
fn check_report(html_path: &Path, name: &str, stdout_doc: &Value) {
    let html = std::fs::read_to_string(html_path).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"), "{name}");
    // self-contained: no external resource, no script but the data
    for bad in ["http://", "https://", "<link", "<img", "src=\""] {
        let hits: Vec<&str> = html.matches(bad).collect();
        let allowed =
            bad == "http://" && html.matches("http://www.w3.org/2000/svg").count() == hits.len();
        assert!(
            hits.is_empty() || allowed,
            "{name}: the report refers to {bad}"
        );
    }
    assert_eq!(
        html.matches("<script").count(),
        1,
        "{name}: one script, the data"
    );
    assert_eq!(html.matches("<figure ").count(), 5, "{name}: five figures");
    assert_eq!(html.matches("<figcaption>").count(), 5, "{name}");
    let doc = embedded(&html);
    // the embedded document is the analysis's (but its per-contributor series)
    for key in [
        "reconstruction_check",
        "at_t1",
        "grouped_at_t1",
        "per_unit_force_at_t1",
        "events",
    ] {
        assert_eq!(doc[key], stdout_doc[key], "{name}: embedded {key}");
    }
    assert_eq!(
        doc["joint_moment_decomposition"]["grouped_at_t1"],
        stdout_doc["joint_moment_decomposition"]["grouped_at_t1"]
    );
    let per_figure = check_numbers(&html, &doc);
    println!(
        "{name}: printed numbers per figure 1–5: {:?}",
        &per_figure[1..]
    );
    for (n, count) in per_figure.iter().enumerate().skip(1) {
        assert!(*count >= 4, "{name}: figure {n} prints {count} numbers");
    }
    // the first paragraph is the reconstruction check
    let first_p = &html[html.find("<p").unwrap()..];
    assert!(
        first_p.starts_with(r#"<p class="check valid" id="reconstruction-check">"#),
        "{name}"
    );
    if let Some(browser) = chromium() {
        check_png(&browser, html_path, name);
    }
}

#[test]
fn fixture_swing_report() {
    let path = tmp("fixture.html");
    let (stdout, _) = run_cli(&fixture_args(&["--report", path.to_str().unwrap()]));
    let doc: Value = serde_json::from_slice(&stdout).unwrap();
    check_report(&path, "fixture swing", &doc);
    let html = std::fs::read_to_string(&path).unwrap();
    // the model's convention in words, on the axes too
    assert!(html.contains("knee flexion is negative knee_angle_r"));
    assert!(html.contains("← flexion (negative knee_angle_r)"));
    assert!(html.contains("extension (positive knee_angle_r) →"));
}

#[test]
fn report_leaves_the_json_as_asked() {
    // --report runs with the time series (Fig. 1); --no-time-series still leaves them out of
    // stdout, which is then what it is without --report
    let path = tmp("no-ts.html");
    let (with, _) = run_cli(&fixture_args(&[
        "--no-time-series",
        "--report",
        path.to_str().unwrap(),
    ]));
    let (without, _) = run_cli(&fixture_args(&["--no-time-series"]));
    assert!(with == without, "stdout differs with --report");
    let html = std::fs::read_to_string(&path).unwrap();
    assert!(
        embedded(&html)["time_series"]["observed"].is_array(),
        "Fig. 1's series"
    );
    assert!(embedded(&html)["time_series"].get("contributors").is_none());
}

#[test]
fn gait2354_left_swing_report() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait2354_walk1");
    let f = |n: &str| t.join(n).to_str().unwrap().to_string();
    let path = tmp("gait2354.html");
    let args: Vec<String> = [
        "analyze",
        "--model",
        shared
            .join("opensim/models/gait2354_subject01.osim")
            .to_str()
            .unwrap(),
        "--actuators",
        &f("gait2354_CMC_Actuators.xml"),
        "--kinematics",
        &f("subject01_walk1_Kinematics_q.sto"),
        "--speeds",
        &f("subject01_walk1_Kinematics_u.sto"),
        "--accelerations",
        &f("subject01_walk1_Kinematics_dudt.sto"),
        "--forces",
        &f("subject01_walk1_Actuation_force.sto"),
        "--external-loads",
        &f("subject01_walk1_grf.xml"),
        "--side",
        "l",
        "--events",
        "toe-off,peak-knee-flexion",
        "--report",
        path.to_str().unwrap(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let (stdout, _) = run_cli(&args);
    let doc: Value = serde_json::from_slice(&stdout).unwrap();
    check_report(&path, "gait2354 left swing", &doc);
    let html = std::fs::read_to_string(&path).unwrap();
    assert!(html.contains("Induced position analysis: left swing, knee_angle_l"));
    assert!(html.contains("subject01_walk1_Kinematics_q.sto"));
}

#[test]
fn failed_reconstruction_says_so_first() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    // The whole gait2392 CMC trial (0.53–1.989 s): its contributions do not add up.
    let t = shared.join("opensim/trials/gait2392_walk1");
    let f = |n: &str| t.join(n).to_str().unwrap().to_string();
    let path = tmp("gait2392.html");
    let args: Vec<String> = [
        "analyze",
        "--model",
        shared
            .join("opensim/models/gait2392_subject01.osim")
            .to_str()
            .unwrap(),
        "--actuators",
        &f("gait2392_CMC_Actuators.xml"),
        "--kinematics",
        &f("subject01_walk1_Kinematics_q.sto"),
        "--speeds",
        &f("subject01_walk1_Kinematics_u.sto"),
        "--accelerations",
        &f("subject01_walk1_Kinematics_dudt.sto"),
        "--forces",
        &f("subject01_walk1_Actuation_force.sto"),
        "--external-loads",
        &f("subject01_walk1_grf.xml"),
        "--side",
        "r",
        "--no-time-series",
        "--report",
        path.to_str().unwrap(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let (stdout, _) = run_cli(&args);
    let doc: Value = serde_json::from_slice(&stdout).unwrap();
    assert_eq!(doc["reconstruction_check"]["valid"], false);
    let html = std::fs::read_to_string(&path).unwrap();
    // the first heading, then the first paragraph: the check, failed, and why
    let h1 = html.find("<h1>").unwrap();
    let p = html.find("<p").unwrap();
    assert!(
        h1 < p && html[h1..p].matches('<').count() == 2,
        "the check follows the title"
    );
    let para_end = p + html[p..].find("</p>").unwrap();
    let para = &html[p..para_end];
    assert!(
        para.starts_with(
            r#"<p class="check invalid" id="reconstruction-check">Reconstruction check: NOT valid."#
        ),
        "{para}"
    );
    for name in doc["reconstruction_check"]["coordinates_exceeding"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .filter(|c| c.ends_with("_r") && !c.starts_with("mtp") && !c.starts_with("subtalar"))
        .filter(|c| {
            ["knee", "hip_flexion", "ankle"]
                .iter()
                .any(|j| c.starts_with(j))
        })
    {
        assert!(para.contains(name), "the paragraph names {name}: {para}");
    }
    assert!(para.contains("Why, for knee_angle_r"), "{para}");
    assert!(para.contains("not dynamically consistent"), "{para}");
    // and that part in two: the forces against the inverse-dynamics moments, the contact model
    assert!(
        para.contains("because the actuator forces do not produce the net joint moments")
            && para.contains("do not satisfy the contact model's equations"),
        "{para}"
    );
    // its numbers are the document's too
    check_numbers(&html, &embedded(&html));
}

/// The lab's fixture files as a multipart form, each part named by its file's name.
fn fixture_form(options: Value) -> Form {
    let part = |p: &str| {
        let path = Path::new(p);
        Part::text(std::fs::read_to_string(path).unwrap())
            .file_name(path.file_name().unwrap().to_string_lossy().into_owned())
    };
    let f = |n: &str| format!("{FIXTURE}/{n}");
    Form::new()
        .part("options", Part::text(options.to_string()))
        .part("model", part(MODEL))
        .part("actuators", part(&f("swing_reserve_actuators.xml")))
        .part("kinematics", part(&f("swing_Kinematics_q.sto")))
        .part("speeds", part(&f("swing_Kinematics_u.sto")))
        .part("accelerations", part(&f("swing_Kinematics_dudt.sto")))
        .part("forces", part(&f("swing_Actuation_force.sto")))
        .part("external_loads", part(&f("swing_grf.xml")))
        .part("grf", part(&f("swing_grf.mot")))
}

fn fixture_options() -> Value {
    serde_json::json!({
        "contact": {"model": "weld", "bodies": ["calcn_l"]},
        "side": "r",
        "integration": "cubic",
        "interval": {"from_s": 0.0, "to_s": 0.143},
    })
}

#[test]
fn cli_and_service_give_the_same_report() {
    let path = tmp("cli.html");
    run_cli(&fixture_args(&["--report", path.to_str().unwrap()]));
    let cli = std::fs::read_to_string(&path).unwrap();
    let server = start(|_| {});
    let url = format!("{}/v1/induced-positions", server.url());
    let r = client()
        .post(&url)
        .header("accept", "text/html")
        .multipart(fixture_form(fixture_options()))
        .send()
        .unwrap();
    assert_eq!(r.status().as_u16(), 200);
    assert_eq!(r.headers()["content-type"], "text/html; charset=utf-8");
    assert_eq!(r.headers()["vary"], "accept");
    let service = r.text().unwrap();
    if service != cli {
        let i = service
            .bytes()
            .zip(cli.bytes())
            .position(|(a, b)| a != b)
            .unwrap_or(service.len().min(cli.len()));
        panic!(
            "the service's report differs from the CLI's at byte {i}: service …{}… CLI …{}…",
            &service[i.saturating_sub(80)..(i + 80).min(service.len())],
            &cli[i.saturating_sub(80)..(i + 80).min(cli.len())]
        );
    }
    // the JSON request (the fixture's request.json) answers the report too, whose header then
    // says how the model and the trial were sent (no file names)
    let mut req: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{FIXTURE}/request.json")).unwrap())
            .unwrap();
    req["interval"] = serde_json::json!({"from_s": 0.0, "to_s": 0.143});
    let r = client()
        .post(&url)
        .header("content-type", "application/json")
        .header("accept", "text/html;q=0.9, application/json;q=0.5")
        .body(req.to_string())
        .send()
        .unwrap();
    assert_eq!(r.status().as_u16(), 200);
    assert_eq!(r.headers()["content-type"], "text/html; charset=utf-8");
    let html = r.text().unwrap();
    assert!(html.contains("kinematics sent in the request (no file name)"));
    check_numbers(&html, &embedded(&html));
}

#[test]
fn accept_is_negotiated() {
    let server = start(|_| {});
    let url = format!("{}/v1/induced-positions", server.url());
    let req = standing_request(10, Some(20.0));
    let send = |accept: Option<&str>| {
        let mut b = client()
            .post(&url)
            .header("content-type", "application/json")
            .body(req.to_string());
        if let Some(a) = accept {
            b = b.header("accept", a);
        }
        answer(b.send().unwrap())
    };
    for a in [
        None,
        Some("*/*"),
        Some("application/json"),
        Some("text/html;q=0.2, application/*"),
    ] {
        let (s, ct, body) = send(a);
        assert_eq!((s, ct.as_str()), (200, "application/json"), "{a:?}");
        assert!(body["reconstruction_check"].is_object(), "{a:?}");
    }
    let (s, ct, body) = send(Some("text/html"));
    assert_eq!((s, ct.as_str()), (200, "text/html; charset=utf-8"));
    assert!(body.as_str().unwrap().starts_with("<!DOCTYPE html>"));
    for a in [
        "image/png",
        "application/problem+json",
        "text/html;q=0, application/json;q=0",
    ] {
        let (s, ct, p) = send(Some(a));
        assert_eq!((s, ct.as_str()), (406, "application/problem+json"), "{a}");
        assert_eq!(p["type"], "urn:gaitdecomp:problem:not-acceptable");
        assert!(p["title"].is_string());
        let detail = p["detail"].as_str().unwrap();
        assert!(
            detail.contains("application/json") && detail.contains("text/html"),
            "{detail}"
        );
    }
    // the multipart request negotiates the same way
    let r = client()
        .post(&url)
        .header("accept", "image/png")
        .multipart(fixture_form(fixture_options()))
        .send()
        .unwrap();
    assert_eq!(r.status().as_u16(), 406);
    // the other analysis routes answer JSON only: text/html is 406 there
    let (s, _, p) = answer(
        client()
            .post(format!("{}/v1/induced-accelerations", server.url()))
            .header("content-type", "application/json")
            .header("accept", "text/html")
            .body("{}")
            .send()
            .unwrap(),
    );
    assert_eq!(
        (s, p["type"].as_str().unwrap()),
        (406, "urn:gaitdecomp:problem:not-acceptable")
    );
    let (s, _, p) = answer(
        client()
            .post(format!("{}/v1/models/inspect", server.url()))
            .header("content-type", "application/json")
            .header("accept", "image/png")
            .body("{}")
            .send()
            .unwrap(),
    );
    assert_eq!(
        (s, p["type"].as_str().unwrap()),
        (406, "urn:gaitdecomp:problem:not-acceptable")
    );
    // the GET routes answer their one type whatever Accept says (probes must not fail on it)
    for path in [
        "/healthz",
        "/readyz",
        "/metrics",
        "/v1/models",
        "/openapi.json",
    ] {
        let r = client()
            .get(format!("{}{path}", server.url()))
            .header("accept", "image/png")
            .send()
            .unwrap();
        assert_eq!(r.status().as_u16(), 200, "{path}");
    }
}

#[test]
fn report_without_forces_says_what_is_missing() {
    // no actuator forces: only the net-joint-moment decomposition; Figs. 2, 3 and 5 say in
    // their place why they are missing, Figs. 1 and 4 are drawn from the joint moments
    let path = tmp("no-forces.html");
    let args: Vec<String> = fixture_args(&["--report", path.to_str().unwrap()])
        .into_iter()
        .scan(false, |skip, a| {
            // drop "--forces <file>"
            let keep = !*skip && a != "--forces";
            *skip = a == "--forces";
            Some((keep, a))
        })
        .filter(|(keep, _)| *keep)
        .map(|(_, a)| a)
        .collect();
    assert!(!args.iter().any(|a| a.contains("Actuation_force")));
    run_cli(&args);
    let html = std::fs::read_to_string(&path).unwrap();
    let per_figure = check_numbers(&html, &embedded(&html));
    assert!(per_figure[1] >= 4 && per_figure[4] >= 4, "{per_figure:?}");
    for n in [2, 3, 5] {
        assert_eq!(per_figure[n], 0, "figure {n}");
        let i = html.find(&format!(r#"<figure id="fig{n}">"#)).unwrap();
        assert!(
            html[i..].contains("the actuator forces were not given"),
            "figure {n}"
        );
    }
    assert!(html.contains("none given: only the decomposition by net joint moment"));
}

#[test]
fn rajagopal_report_names_flexion_by_its_own_sign() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    // knee flexion is positive knee_angle_r in Rajagopal2016 (negative in gait2354)
    let t = shared.join("opensim/trials/rajagopal2016_walk");
    let f = |n: &str| t.join(n).to_str().unwrap().to_string();
    let path = tmp("rajagopal.html");
    let args: Vec<String> = [
        "analyze",
        "--model",
        shared
            .join("opensim/models/Rajagopal2016.osim")
            .to_str()
            .unwrap(),
        "--kinematics",
        &f("rajagopal2016_walk_Kinematics_q.sto"),
        "--speeds",
        &f("rajagopal2016_walk_Kinematics_u.sto"),
        "--accelerations",
        &f("rajagopal2016_walk_Kinematics_dudt.sto"),
        "--forces",
        &f("rajagopal2016_walk_Actuation_force.sto"),
        "--external-loads",
        &f("grf_walk.xml"),
        "--side",
        "r",
        "--events",
        "toe-off,peak-knee-flexion",
        "--no-time-series",
        "--report",
        path.to_str().unwrap(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    run_cli(&args);
    let html = std::fs::read_to_string(&path).unwrap();
    assert!(html.contains("in this model knee flexion is positive knee_angle_r"));
    assert!(html.contains("← extension (negative knee_angle_r)"));
    assert!(html.contains("flexion (positive knee_angle_r) →"));
    assert!(html.contains("↑ flexion (positive)   ↓ extension (negative)"));
    assert!(!html.contains("← flexion (negative knee_angle_r)"));
    check_numbers(&html, &embedded(&html));
}

#[test]
fn hostile_text_stays_text_and_bad_documents_are_errors() {
    use gaitdecomp::report::html;
    let (stdout, _) = run_cli(&fixture_args(&["--no-time-series"]));
    let mut doc: Value = serde_json::from_slice(&stdout).unwrap();
    let hostile = "</script><script>alert(1)</script><!-- & \"quoted\" <b>bold</b>";
    doc["warnings"] = serde_json::json!([hostile]);
    // a non-finite ratio is null in JSON: printed as n/a, not a panic
    doc["grouped_at_t1"]["knee_angle_r"]["gravity"] = Value::Null;
    let model = gaitdecomp::model::parse_osim(&std::fs::read_to_string(MODEL).unwrap()).unwrap();
    let ctx = html::Context::for_model(&model, "<model>.osim", "trial </script>");
    let out = html::render(&doc, &ctx).unwrap();
    assert_eq!(out.matches("<script").count(), 1, "one script element");
    assert_eq!(out.matches("</script>").count(), 1, "closed once");
    assert!(out.contains("&lt;/script&gt;&lt;script&gt;alert(1)"));
    assert!(out.contains("trial &lt;/script&gt;"));
    assert_eq!(
        embedded(&out)["warnings"][0],
        hostile,
        "the embedded text is the text"
    );
    // Fig. 1 without series says so in its place
    assert!(out.contains("The result has no time series"));
    // documents that are not induced-positions results: an error, not a panic
    for bad in [
        serde_json::json!({}),
        serde_json::json!([1, 2]),
        serde_json::json!({"reconstruction_check": {"valid": "yes"}}),
    ] {
        assert!(html::render(&bad, &ctx).is_err(), "{bad}");
    }
    // a document with its lists cut short renders (the figures say what is missing)
    let mut short = doc.clone();
    short["coordinates"] = serde_json::json!(["knee_angle_r"]);
    short["q0"] = serde_json::json!([]);
    short["per_unit_force_at_t1"]["muscles"] = serde_json::json!({});
    short["muscle_joints_spanned"] = serde_json::json!({});
    assert!(html::render(&short, &ctx).is_ok());
}
