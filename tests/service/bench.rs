//! End-to-end latency (p50/p99) and throughput of `POST /v1/induced-positions` for a 100-frame
//! interval, on the built-in model and (when ../shared is present) on gait2354, as JSON and as
//! the HTML report (`Accept: text/html`). Ignored by default; run with
//! `tools/bench/service_load.sh` (release build, loopback only, bounded).

use std::time::{Duration, Instant};

use crate::common;
use crate::support::*;
use serde_json::json;

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i]
}

/// Concurrent clients of the throughput run.
const CLIENTS: usize = 2;

/// `n_latency` sequential requests, then `2 * n_latency` from `CLIENTS` clients at once.
fn bench(name: &str, url: &str, req: &serde_json::Value, n_latency: usize) {
    bench_accepting(name, url, req, n_latency, "application/json")
}

/// The same, answered in `accept` (the HTML report: `text/html`).
fn bench_accepting(name: &str, url: &str, req: &serde_json::Value, n_latency: usize, accept: &str) {
    let body = serde_json::to_vec(req).unwrap();
    // With GAITDECOMP_BENCH_BODIES=<dir>, the request bodies are written there instead (for
    // tools/bench/profile_request.sh).
    if let Ok(dir) = std::env::var("GAITDECOMP_BENCH_BODIES") {
        let slug: String = name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() {
                    c.to_ascii_lowercase()
                } else {
                    '-'
                }
            })
            .collect();
        let path = std::path::Path::new(&dir).join(format!("{}.json", slug.trim_matches('-')));
        std::fs::write(&path, &body).unwrap();
        println!("wrote {}: {name}", path.display());
        return;
    }
    bench_body(name, url, &body, "application/json", accept, n_latency);
}

/// `n` sequential requests of `body` (p50, p99), then `2n` from `CLIENTS` clients at once
/// (analyses/s); each answered 200 in `accept`. Returns the p50 (ms) and the rate.
fn bench_body(
    name: &str,
    url: &str,
    body: &[u8],
    content_type: &str,
    accept: &str,
    n: usize,
) -> (f64, f64) {
    let send = |cl: &reqwest::blocking::Client| {
        let r = cl
            .post(url)
            .header("content-type", content_type)
            .header("accept", accept)
            .body(body.to_vec())
            .send()
            .unwrap();
        assert_eq!(r.status().as_u16(), 200);
        assert!(r.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with(accept));
        r.bytes().unwrap().len()
    };
    let cl = client();
    let size = send(&cl);
    let mut lat: Vec<f64> = (0..n)
        .map(|_| {
            let t = Instant::now();
            send(&cl);
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    lat.sort_by(f64::total_cmp);
    let n_throughput = 2 * n;
    let t = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..CLIENTS {
            s.spawn(|| {
                let cl = client();
                for _ in 0..n_throughput / CLIENTS {
                    send(&cl);
                }
            });
        }
    });
    let rate = (n_throughput / CLIENTS * CLIENTS) as f64 / t.elapsed().as_secs_f64();
    let p50 = percentile(&lat, 0.5);
    println!(
        "{name}: request {} kB, answer {} kB; sequential latency p50 {p50:.2} ms, p99 {:.2} ms ({n} requests); throughput {rate:.0} analyses/s ({CLIENTS} clients, {n_throughput} requests)",
        body.len() / 1024,
        size / 1024,
        percentile(&lat, 0.99)
    );
    (p50, rate)
}

/// `n` pairs of timed requests (ms), `a` and `b` alternately first (so that both see the same
/// load on a shared machine): each side's times and the pairs' ratios b/a, sorted.
fn paired(n: usize, a: impl Fn() -> f64, b: impl Fn() -> f64) -> [Vec<f64>; 3] {
    let (mut ta, mut tb, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        let (x, y) = if i % 2 == 0 {
            let x = a();
            (x, b())
        } else {
            let y = b();
            (a(), y)
        };
        ta.push(x);
        tb.push(y);
        ratio.push(y / x);
    }
    for v in [&mut ta, &mut tb, &mut ratio] {
        v.sort_by(f64::total_cmp);
    }
    [ta, tb, ratio]
}

/// The HTML report against the JSON answer of the same request, sent alternately `n` times
/// each (so that both see the same load on a shared machine): each one's p50 and the median of
/// the pairs' ratios.
fn bench_report_vs_json(name: &str, url: &str, req: &serde_json::Value, n: usize) {
    let body = serde_json::to_vec(req).unwrap();
    let cl = client();
    let send = |accept: &str| {
        let t = Instant::now();
        let r = cl
            .post(url)
            .header("content-type", "application/json")
            .header("accept", accept)
            .body(body.clone())
            .send()
            .unwrap();
        assert_eq!(r.status().as_u16(), 200);
        r.bytes().unwrap();
        t.elapsed().as_secs_f64() * 1e3
    };
    send("application/json");
    send("text/html");
    let [json, html, ratio] = paired(n, || send("application/json"), || send("text/html"));
    println!(
        "{name}: JSON (values at t1) p50 {:.1} ms, HTML report p50 {:.1} ms; HTML/JSON: median of {n} pairs {:.2}× (interquartile {:.2}–{:.2}×)",
        percentile(&json, 0.5),
        percentile(&html, 0.5),
        percentile(&ratio, 0.5),
        percentile(&ratio, 0.25),
        percentile(&ratio, 0.75)
    );
}

/// A server as deployed (one worker per core), with room for the throughput run.
fn bench_server(models_dir: Option<std::path::PathBuf>) -> gaitdecomp::service::Server {
    start(|c| {
        c.workers = gaitdecomp::service::config::default_workers();
        c.queue = 64;
        c.deadline = Duration::from_secs(120);
        c.models_dir = models_dir;
    })
}

#[test]
#[ignore]
fn service_latency_and_throughput() {
    let server = bench_server(None);
    let url = format!("{}/v1/induced-positions", server.url());
    let mut req = standing_request(100, Some(20.0));
    bench(
        "built-in model, 100 frames, 42 muscles, values at t1 (default)",
        &url,
        &req,
        60,
    );
    req["time_series"] = json!(true);
    bench(
        "built-in model, 100 frames, 42 muscles, with time_series",
        &url,
        &req,
        60,
    );
    // The built-in model's swing fixture (toe-off onwards, weld contact on the stance foot),
    // 100 frames of it.
    let mut swing: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/fixtures/trials/default_swing/request.json"
        ))
        .unwrap(),
    )
    .unwrap();
    swing["interval"] = json!({"from_s": 0.0, "to_s": 0.099});
    bench(
        "built-in model swing fixture, 100 frames (0-0.099 s), values at t1 (default)",
        &url,
        &swing,
        60,
    );
    // The HTML report (Accept: text/html): the analysis with the reconstruction's series,
    // drawn; against the JSON answer, interleaved.
    bench_report_vs_json("built-in model swing fixture, 100 frames", &url, &swing, 60);
    bench_accepting(
        "built-in model swing fixture, 100 frames, HTML report (Accept: text/html)",
        &url,
        &swing,
        60,
        "text/html",
    );
    swing["time_series"] = json!(true);
    bench(
        "built-in model swing fixture, 100 frames, with time_series",
        &url,
        &swing,
        60,
    );
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let t = shared.join("opensim/trials/gait2354_walk1");
    let (mut req, _) = shared_trial_request(
        &shared.join("opensim/models/gait2354_subject01.osim"),
        Some(&t.join("gait2354_CMC_Actuators.xml")),
        &t.join("subject01_walk1_Kinematics_q.sto"),
        &t.join("subject01_walk1_Kinematics_u.sto"),
        &t.join("subject01_walk1_Kinematics_dudt.sto"),
        &t.join("subject01_walk1_Actuation_force.sto"),
        &t.join("subject01_walk1_grf.xml"),
    );
    let time: Vec<f64> = floats(&req["kinematics"]["time_s"]);
    let i0 = time.len().saturating_sub(100);
    let i1 = (i0 + 99).min(time.len() - 1);
    req["interval"] = json!({"from_s": time[i0], "to_s": time[i1]});
    req["side"] = json!("r");
    bench(
        &format!(
            "gait2354, {} frames ({:.3}-{:.3} s), inline model",
            i1 - i0 + 1,
            time[i0],
            time[i1]
        ),
        &url,
        &req,
        30,
    );
    // The CMC trial has 54 frames over the swing; the same swing on 100 frames (the CMC
    // states and forces interpolated linearly onto 100 equally spaced times) costs what a
    // 100-frame trial costs.
    let (t0, t1) = (time[0], time[time.len() - 1]);
    let grid: Vec<f64> = (0..100).map(|i| t0 + (t1 - t0) * i as f64 / 99.0).collect();
    for key in ["coordinates", "speeds", "accelerations"] {
        resample(&mut req["kinematics"][key], &time, &grid);
    }
    req["kinematics"]["time_s"] = json!(grid);
    let force_time = floats(&req["actuator_forces"]["time_s"]);
    resample(&mut req["actuator_forces"]["forces_N"], &force_time, &grid);
    req["actuator_forces"]["time_s"] = json!(grid);
    req["interval"] = json!({"from_s": t0, "to_s": t1});
    bench(
        &format!("gait2354, 100 frames ({t0:.3}-{t1:.3} s, CMC resampled), inline model"),
        &url,
        &req,
        30,
    );
    drop(server);
    // The same request with the model registered at start (`--models-dir`): a lab that sends
    // many trials of one subject saves the .osim parse of every request.
    let dir = scratch("bench-models");
    std::fs::copy(
        shared.join("opensim/models/gait2354_subject01.osim"),
        dir.join("gait2354_subject01.osim"),
    )
    .unwrap();
    std::fs::copy(
        t.join("gait2354_CMC_Actuators.xml"),
        dir.join("gait2354_subject01.actuators.xml"),
    )
    .unwrap();
    let server = bench_server(Some(dir));
    let url = format!("{}/v1/induced-positions", server.url());
    req["model"] = json!({"id": "gait2354_subject01"});
    bench(
        &format!("gait2354, 100 frames ({t0:.3}-{t1:.3} s, CMC resampled), registered model"),
        &url,
        &req,
        30,
    );
    bench_report_vs_json(
        &format!("gait2354, 100 frames ({t0:.3}-{t1:.3} s, CMC resampled), registered model"),
        &url,
        &req,
        40,
    );
    bench_accepting(
        &format!("gait2354, 100 frames ({t0:.3}-{t1:.3} s, CMC resampled), registered model, HTML report"),
        &url,
        &req,
        30,
        "text/html",
    );
    // What most labs have: inverse kinematics (q only, degrees) and the ground reaction; the
    // speeds and accelerations derived from q, the muscle forces by static optimization, the
    // left swing found from the ground reaction.
    let ik = gaitdecomp::io::storage::Storage::read(&t.join("subject01_walk1_ik.mot")).unwrap();
    let model = gaitdecomp::model::parse_osim(
        &std::fs::read_to_string(shared.join("opensim/models/gait2354_subject01.osim")).unwrap(),
    )
    .unwrap();
    let mut coordinates = serde_json::Map::new();
    for (i, l) in ik.labels.iter().enumerate() {
        if model.coordinate_index(l).is_some() {
            coordinates.insert(l.clone(), json!(ik.column_at(i)));
        }
    }
    let mut ik_req = json!({
        "model": {"id": "gait2354_subject01"},
        "kinematics": {"time_s": ik.time, "angle_unit": "deg", "coordinates": coordinates},
        "actuator_forces": {"from": "static_optimization"},
        "external_loads": req["external_loads"].clone(),
        "side": "l",
        "interval": {"start_event": "toe-off", "end_event": "peak-knee-flexion"},
    });
    bench(
        "gait2354 left swing from IK + GRF only (q filtered and differentiated, forces by static optimization), registered model",
        &url,
        &ik_req,
        30,
    );
    bench_accepting("the same, HTML report", &url, &ik_req, 30, "text/html");
    bench_report_vs_json("the same (IK + GRF only)", &url, &ik_req, 30);
    ik_req["time_series"] = json!(true);
    bench("the same with time_series", &url, &ik_req, 30);
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

/// Each series of the object `map` (on `time`), linearly interpolated onto `grid`.
fn resample(map: &mut serde_json::Value, time: &[f64], grid: &[f64]) {
    for series in map.as_object_mut().unwrap().values_mut() {
        let y = floats(series);
        let at = |t: f64| {
            let k = time.partition_point(|&s| s <= t).clamp(1, time.len() - 1);
            let w = (t - time[k - 1]) / (time[k] - time[k - 1]);
            y[k - 1] + w * (y[k] - y[k - 1])
        };
        *series = json!(grid.iter().map(|&t| at(t)).collect::<Vec<f64>>());
    }
}

/// A multipart/form-data body of `parts` (name, file name, contents), with a fixed boundary:
/// built once, sent as the same bytes every time.
fn multipart_body(parts: &[(&str, Option<&str>, Vec<u8>)]) -> (Vec<u8>, String) {
    let boundary = "gaitdecomp-bench-boundary-7d1f0c";
    let mut body = Vec::new();
    for (name, file, contents) in parts {
        body.extend_from_slice(format!("--{boundary}\r\n").as_bytes());
        match file {
            Some(f) => body.extend_from_slice(
                format!("Content-Disposition: form-data; name=\"{name}\"; filename=\"{f}\"\r\nContent-Type: application/octet-stream\r\n\r\n").as_bytes(),
            ),
            None => body.extend_from_slice(
                format!("Content-Disposition: form-data; name=\"{name}\"\r\nContent-Type: application/json\r\n\r\n").as_bytes(),
            ),
        }
        body.extend_from_slice(contents);
        body.extend_from_slice(b"\r\n");
    }
    body.extend_from_slice(format!("--{boundary}--\r\n").as_bytes());
    (body, format!("multipart/form-data; boundary={boundary}"))
}

/// The lab's request of issue #12: gait2354_walk1's own files (the model inline, the CMC
/// actuators, q/u/u̇, the actuator forces, the ExternalLoads .xml and its .mot) as multipart to
/// `POST /v1/induced-positions`, the left swing from toe-off to peak knee flexion (found from
/// the data); with and without the time series, alternated (their ratio, paired). Prints
/// `BENCH {json}` lines that `tools/bench/http_vs_opensim.py` reads; with
/// `GAITDECOMP_BENCH_ANSWER=<file>` the answer (values at t1) is written there first.
#[test]
#[ignore]
fn multipart_left_swing() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let n: usize = std::env::var("GAITDECOMP_BENCH_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    let t = shared.join("opensim/trials/gait2354_walk1");
    let read = |p: std::path::PathBuf| std::fs::read(p).unwrap();
    let trial_files = [
        ("actuators", "gait2354_CMC_Actuators.xml"),
        ("kinematics", "subject01_walk1_Kinematics_q.sto"),
        ("speeds", "subject01_walk1_Kinematics_u.sto"),
        ("accelerations", "subject01_walk1_Kinematics_dudt.sto"),
        ("forces", "subject01_walk1_Actuation_force.sto"),
        ("external_loads", "subject01_walk1_grf.xml"),
        ("grf", "subject01_walk1_grf.mot"),
    ];
    let parts = |options: serde_json::Value| {
        let mut parts = vec![
            ("options", None, options.to_string().into_bytes()),
            (
                "model",
                Some("gait2354_subject01.osim"),
                read(shared.join("opensim/models/gait2354_subject01.osim")),
            ),
        ];
        parts.extend(
            trial_files
                .iter()
                .map(|&(part, file)| (part, Some(file), read(t.join(file)))),
        );
        parts
    };
    let options = json!({"side": "l", "interval": {"start_event": "toe-off", "end_event": "peak-knee-flexion"}});
    let (body, ct) = multipart_body(&parts(options.clone()));
    let mut with_series = options;
    with_series["time_series"] = json!(true);
    let (body_series, _) = multipart_body(&parts(with_series));
    if let Ok(dir) = std::env::var("GAITDECOMP_BENCH_BODIES") {
        // For tools/bench/profile_request.sh (its content type is the fixed boundary's).
        let path = std::path::Path::new(&dir).join("gait2354-left-swing-files.multipart");
        std::fs::write(&path, &body).unwrap();
        println!("wrote {}", path.display());
        return;
    }
    let server = bench_server(None);
    let url = format!("{}/v1/induced-positions", server.url());
    let cl = client();
    let r = cl
        .post(&url)
        .header("content-type", &ct)
        .body(body.clone())
        .send()
        .unwrap();
    assert_eq!(r.status().as_u16(), 200);
    let answer = r.bytes().unwrap();
    if let Ok(path) = std::env::var("GAITDECOMP_BENCH_ANSWER") {
        std::fs::write(path, &answer).unwrap();
    }
    let doc: serde_json::Value = serde_json::from_slice(&answer).unwrap();
    let method = find_method(&doc).expect("the answer names its frames");
    println!(
        "BENCH {}",
        json!({"t0_s": method["t0_s"], "t1_s": method["t1_s"], "n_frames": method["n_frames"],
               "request_bytes": body.len()})
    );
    let (p50, rate) = bench_body(
        "gait2354 left swing, the lab's files as multipart, inline model, values at t1",
        &url,
        &body,
        &ct,
        "application/json",
        n,
    );
    // With and without the time series, alternated so that both see the same load.
    let send = |b: &[u8]| {
        let t = Instant::now();
        let r = cl
            .post(&url)
            .header("content-type", &ct)
            .body(b.to_vec())
            .send()
            .unwrap();
        assert_eq!(r.status().as_u16(), 200);
        r.bytes().unwrap();
        t.elapsed().as_secs_f64() * 1e3
    };
    let [without, with, ratio] = paired(n / 2, || send(&body), || send(&body_series));
    println!(
        "the same with time_series: p50 {:.2} ms against {:.2} ms without; with/without: median of {} pairs {:.2}× (interquartile {:.2}–{:.2}×)",
        percentile(&with, 0.5),
        percentile(&without, 0.5),
        n / 2,
        percentile(&ratio, 0.5),
        percentile(&ratio, 0.25),
        percentile(&ratio, 0.75)
    );
    println!(
        "BENCH {}",
        json!({"p50_ms": p50, "analyses_per_s": rate, "clients": CLIENTS,
               "time_series_p50_ms": percentile(&with, 0.5),
               "time_series_ratio_median": percentile(&ratio, 0.5)})
    );
}

/// The first `method` object of a document (it names the frames analysed).
fn find_method(v: &serde_json::Value) -> Option<&serde_json::Value> {
    match v {
        serde_json::Value::Object(m) => m
            .get("method")
            .filter(|m| m.get("n_frames").is_some())
            .or_else(|| m.values().find_map(find_method)),
        _ => None,
    }
}
