//! Prometheus metrics through `prometheus-client` (the Prometheus project's Rust client): requests
//! by route, method and status; a latency histogram per route; the pool's gauges; rejections;
//! panics; deadlines. Exposed in the Prometheus text format 0.0.4 (`text/plain; version=0.0.4`,
//! what scrapers ask for by default), not OpenMetrics: no `# EOF` line, counters named with their
//! `_total` suffix in `# HELP`/`# TYPE` too. One registry per server, so that servers in one
//! process (the tests') count apart.

use prometheus_client::encoding::{prometheus_text, EncodeLabelSet};
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use prometheus_client::metrics::histogram::Histogram;
use prometheus_client::registry::Registry;

/// Upper bounds of the latency buckets (s).
pub const BUCKETS: &[f64] = &[
    0.001, 0.0025, 0.005, 0.01, 0.02, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0, 60.0,
];

/// The content type of [`Metrics::render`]'s text.
pub const CONTENT_TYPE: &str = prometheus_text::CONTENT_TYPE;

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
struct RequestLabels {
    route: String,
    method: String,
    status: u16,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
struct RouteLabel {
    route: String,
}

type LatencyFamily = Family<RouteLabel, Histogram, fn() -> Histogram>;

fn latency_histogram() -> Histogram {
    Histogram::new(BUCKETS.iter().copied())
}

/// The service's metrics: the counters the routes and the middleware update, the gauges set
/// from the pool when scraped, and the registry that writes them all.
#[derive(Debug)]
pub struct Metrics {
    registry: Registry,
    requests: Family<RequestLabels, Counter>,
    latency: LatencyFamily,
    queue_depth: Gauge,
    workers_busy: Gauge,
    workers: Gauge,
    queue_capacity: Gauge,
    pub rejected_overloaded: Counter,
    pub deadline_exceeded: Counter,
    pub panics: Counter,
}

impl Default for Metrics {
    /// Every metric registered, in the order they are exposed. The registry adds the final
    /// period of each help text, and `_total` to counters' names.
    fn default() -> Self {
        let m = Metrics {
            registry: Registry::default(),
            requests: Family::default(),
            latency: LatencyFamily::new_with_constructor(latency_histogram),
            queue_depth: Gauge::default(),
            workers_busy: Gauge::default(),
            workers: Gauge::default(),
            queue_capacity: Gauge::default(),
            rejected_overloaded: Counter::default(),
            deadline_exceeded: Counter::default(),
            panics: Counter::default(),
        };
        let mut r = Registry::default();
        r.register(
            "gaitdecomp_requests",
            "HTTP requests answered, by route, method and status",
            m.requests.clone(),
        );
        r.register(
            "gaitdecomp_request_duration_seconds",
            "Time from request to response, by route",
            m.latency.clone(),
        );
        r.register(
            "gaitdecomp_queue_depth",
            "Analyses waiting for a worker",
            m.queue_depth.clone(),
        );
        r.register(
            "gaitdecomp_workers_busy",
            "Analyses running",
            m.workers_busy.clone(),
        );
        r.register("gaitdecomp_workers", "Worker threads", m.workers.clone());
        r.register(
            "gaitdecomp_queue_capacity",
            "Room in the queue",
            m.queue_capacity.clone(),
        );
        r.register(
            "gaitdecomp_rejected",
            "Requests refused with 503 because the queue was full",
            m.rejected_overloaded.clone(),
        );
        r.register(
            "gaitdecomp_deadline_exceeded",
            "Analyses that passed the deadline (504)",
            m.deadline_exceeded.clone(),
        );
        r.register(
            "gaitdecomp_panics",
            "Analyses that panicked (500)",
            m.panics.clone(),
        );
        Metrics { registry: r, ..m }
    }
}

impl Metrics {
    /// Records one answered request.
    pub fn observe(&self, route: &str, method: &str, status: u16, seconds: f64) {
        self.requests
            .get_or_create(&RequestLabels {
                route: route.to_string(),
                method: method.to_string(),
                status,
            })
            .inc();
        self.latency
            .get_or_create(&RouteLabel {
                route: route.to_string(),
            })
            .observe(seconds);
    }

    /// The exposition text, with the pool's gauges as they are now.
    pub fn render(
        &self,
        queue_depth: usize,
        running: usize,
        workers: usize,
        queue: usize,
    ) -> String {
        for (gauge, v) in [
            (&self.queue_depth, queue_depth),
            (&self.workers_busy, running),
            (&self.workers, workers),
            (&self.queue_capacity, queue),
        ] {
            gauge.set(i64::try_from(v).unwrap_or(i64::MAX));
        }
        let mut s = String::new();
        // Writing to a String cannot fail, nor can these metrics' encoders: on an error the
        // text written so far is still the best answer a scraper can get.
        let _ = prometheus_text::encode(&mut s, &self.registry);
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exposition_keeps_the_names_labels_and_buckets() {
        let m = Metrics::default();
        m.observe("/v1/models", "GET", 200, 0.003);
        m.observe("/v1/models", "GET", 200, 0.5);
        m.observe("/v1/a\"b\\c", "POST", 422, 100.0);
        m.panics.inc();
        let text = m.render(1, 2, 3, 4);
        for line in [
            "# HELP gaitdecomp_requests_total HTTP requests answered, by route, method and status.",
            "# TYPE gaitdecomp_requests_total counter",
            "gaitdecomp_requests_total{route=\"/v1/models\",method=\"GET\",status=\"200\"} 2",
            "gaitdecomp_requests_total{route=\"/v1/a\\\"b\\\\c\",method=\"POST\",status=\"422\"} 1",
            "# TYPE gaitdecomp_request_duration_seconds histogram",
            "gaitdecomp_request_duration_seconds_bucket{route=\"/v1/models\",le=\"0.001\"} 0",
            "gaitdecomp_request_duration_seconds_bucket{route=\"/v1/models\",le=\"0.005\"} 1",
            "gaitdecomp_request_duration_seconds_bucket{route=\"/v1/models\",le=\"0.5\"} 2",
            "gaitdecomp_request_duration_seconds_bucket{route=\"/v1/models\",le=\"60\"} 2",
            "gaitdecomp_request_duration_seconds_bucket{route=\"/v1/models\",le=\"+Inf\"} 2",
            "gaitdecomp_request_duration_seconds_count{route=\"/v1/models\"} 2",
            "gaitdecomp_request_duration_seconds_bucket{route=\"/v1/a\\\"b\\\\c\",le=\"60\"} 0",
            "gaitdecomp_request_duration_seconds_bucket{route=\"/v1/a\\\"b\\\\c\",le=\"+Inf\"} 1",
            "# HELP gaitdecomp_queue_depth Analyses waiting for a worker.",
            "# TYPE gaitdecomp_queue_depth gauge",
            "gaitdecomp_queue_depth 1",
            "gaitdecomp_workers_busy 2",
            "gaitdecomp_workers 3",
            "gaitdecomp_queue_capacity 4",
            "# TYPE gaitdecomp_rejected_total counter",
            "gaitdecomp_rejected_total 0",
            "gaitdecomp_deadline_exceeded_total 0",
            "gaitdecomp_panics_total 1",
        ] {
            assert!(
                text.lines().any(|l| l == line),
                "missing {line:?} in\n{text}"
            );
        }
        assert!(!text.contains("# EOF"));
        assert_eq!(CONTENT_TYPE, "text/plain; version=0.0.4; charset=utf-8");
    }
}
