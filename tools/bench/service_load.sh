#!/usr/bin/env bash
# End-to-end benchmark of the HTTP service on loopback (bounded: fixed request counts):
# p50/p99 latency and analyses/s for a 100-frame interval on the built-in model and, when
# ../shared is present, on gait2354; as JSON and as the HTML report (Accept: text/html). Release build.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo test --release --test service -- --ignored --nocapture bench:: 2>&1 | grep -E "analyses/s|HTML/JSON|skipped|test result"
