//! A bounded load test on loopback: 10× the pool's capacity (workers + queue) in concurrent
//! clients, a fixed number of requests each (that bounds it). Every answer is the correct result
//! or a 503 with Retry-After; memory (RSS of this process, which runs the server) stays bounded;
//! right after the burst the queue is empty and the next request is served with the same result.
//! No wall-clock budget is asserted (a loaded or slow machine is not a failure): the times are
//! printed for information, and speed is measured by `tools/bench/service_load.sh`.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::support::*;

#[test]
fn ten_times_capacity_gives_results_or_503_and_recovers() {
    let (workers, queue) = (2, 2);
    let server = start(|c| {
        c.workers = workers;
        c.queue = queue;
    });
    let url = format!("{}/v1/induced-positions", server.url());
    let req = standing_request(30, Some(20.0));
    let body = reqwest::blocking::Body::from(serde_json::to_vec(&req).unwrap());
    let body_bytes = serde_json::to_vec(&req).unwrap();
    let _ = body;
    let r = client()
        .post(&url)
        .header("content-type", "application/json")
        .body(body_bytes.clone())
        .send()
        .unwrap();
    assert_eq!(r.status().as_u16(), 200);
    // the exact bytes of the answer: results under load must be identical
    let reference_bytes = Arc::new(r.bytes().unwrap());
    let reference = numbers(&serde_json::from_slice(&reference_bytes).unwrap());
    let body_bytes = Arc::new(body_bytes);
    let rss0 = rss_kb();

    let clients = 10 * (workers + queue);
    let per_client = 4;
    let start = Instant::now();
    let ok = Arc::new(AtomicUsize::new(0));
    let busy = Arc::new(AtomicUsize::new(0));
    let mut peak_rss = rss0.unwrap_or(0);
    let handles: Vec<_> = (0..clients)
        .map(|_| {
            let (url, body, reference_bytes) =
                (url.clone(), body_bytes.clone(), reference_bytes.clone());
            let (ok, busy) = (ok.clone(), busy.clone());
            std::thread::spawn(move || {
                let cl = client();
                for _ in 0..per_client {
                    let r = cl
                        .post(&url)
                        .header("content-type", "application/json")
                        .body(body.as_ref().clone())
                        .send()
                        .expect("answer");
                    let retry = r.headers().get("retry-after").is_some();
                    let s = r.status().as_u16();
                    if s == 200 {
                        let got = r.bytes().expect("body");
                        assert!(got == *reference_bytes, "a result under load differs");
                        ok.fetch_add(1, Ordering::SeqCst);
                        continue;
                    }
                    let (s, _, v) = answer(r);
                    match s {
                        503 => {
                            assert!(retry, "503 without Retry-After");
                            assert_eq!(v["type"], "urn:gaitdecomp:problem:overloaded");
                            busy.fetch_add(1, Ordering::SeqCst);
                        }
                        other => panic!("unexpected status {other}: {v}"),
                    }
                }
            })
        })
        .collect();
    while !handles.iter().all(|h| h.is_finished()) {
        std::thread::sleep(Duration::from_millis(20));
        peak_rss = peak_rss.max(rss_kb().unwrap_or(0));
    }
    for h in handles {
        h.join().expect("client thread");
    }
    let elapsed = start.elapsed();
    let (n_ok, n_busy) = (ok.load(Ordering::SeqCst), busy.load(Ordering::SeqCst));
    assert_eq!(
        n_ok + n_busy,
        clients * per_client,
        "every request answered"
    );
    assert!(
        n_ok > 0 && n_busy > 0,
        "ok {n_ok}, 503 {n_busy}: the load should saturate the pool"
    );
    // recovers: the queue is empty and the next request is served, with the same result
    let t = Instant::now();
    let (s, _, v) = post_json(&url, &req);
    assert_eq!(s, 200);
    assert_eq!(numbers(&v), reference);
    let recovery = t.elapsed();
    let (_, _, ready) = get(&format!("{}/readyz", server.url()));
    assert_eq!(ready["queue_depth"], 0);
    let growth_mb = (peak_rss as f64 - rss0.unwrap_or(0) as f64) / 1024.0;
    println!(
        "load: {clients} clients x {per_client} requests (30 frames, built-in model) in {:.2} s: {n_ok} results, {n_busy} x 503; RSS {} -> peak {} kB (+{growth_mb:.1} MB); next request after the burst {:.1} ms",
        elapsed.as_secs_f64(),
        rss0.unwrap_or(0),
        peak_rss,
        recovery.as_secs_f64() * 1e3
    );
    assert!(growth_mb < 300.0, "RSS grew by {growth_mb:.1} MB");
}
