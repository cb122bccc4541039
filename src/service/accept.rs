//! Content negotiation of the answer (RFC 9110 §12.5.1 `Accept`): which of the media types a
//! route answers the client prefers. Only the POST routes negotiate (they run an analysis whose
//! answer the client must be able to read); the GET routes (health, readiness, metrics, models,
//! the spec) answer their one type whatever Accept says (RFC 9110 allows it), so that no probe
//! or scraper fails on a header.

use axum::http::{header, HeaderMap};

use crate::service::error::ApiError;

/// The answer's media type: one of `offers` (the route's types, its default first), the one the
/// client's Accept gives the highest quality. No Accept (or an empty one) is the default; equal
/// qualities go to the earlier offer (so `*/*` is the default). An Accept that gives every offer
/// quality 0 (or matches none) is 406 `not-acceptable`, naming what can be served. Each offer
/// takes the quality of the most specific range that matches it (`text/html` over `text/*` over
/// `*/*`, §12.5.1); ranges that cannot be read (no `/`, a bad `q`) match nothing.
pub fn negotiate(
    headers: &HeaderMap,
    offers: &'static [&'static str],
) -> Result<&'static str, ApiError> {
    let values: Vec<String> = headers
        .get_all(header::ACCEPT)
        .iter()
        .map(|v| String::from_utf8_lossy(v.as_bytes()).into_owned())
        .collect();
    let joined = values.join(", ");
    if joined.trim().is_empty() {
        return Ok(offers[0]);
    }
    let ranges: Vec<(String, String, f64)> = joined.split(',').filter_map(range).collect();
    let mut best: Option<(&'static str, f64)> = None;
    for &offer in offers {
        let (ot, os) = offer.split_once('/').unwrap_or((offer, ""));
        let q = ranges
            .iter()
            .filter_map(|(t, s, q)| {
                let specificity = match (t.as_str(), s.as_str()) {
                    ("*", "*") => 1,
                    (t, "*") if t == ot => 2,
                    (t, s) if t == ot && s == os => 3,
                    _ => return None,
                };
                Some((specificity, *q))
            })
            .max_by_key(|(specificity, _)| *specificity)
            .map(|(_, q)| q)
            .unwrap_or(0.0);
        if q > 0.0 && best.is_none_or(|(_, b)| q > b) {
            best = Some((offer, q));
        }
    }
    best.map(|(o, _)| o).ok_or(ApiError::NotAcceptable {
        got: joined,
        available: offers,
    })
}

/// One media range: (type, subtype, q), lower case; None when it cannot be read.
fn range(text: &str) -> Option<(String, String, f64)> {
    let mut it = text.split(';');
    let media = it.next()?.trim().to_ascii_lowercase();
    let (t, s) = media.split_once('/')?;
    if t.is_empty() || s.is_empty() || (t == "*" && s != "*") {
        return None;
    }
    let mut q = 1.0;
    for param in it {
        if let Some((k, v)) = param.split_once('=') {
            if k.trim().eq_ignore_ascii_case("q") {
                // RFC 9110 §12.4.2: 0 to 1, at most three decimals
                let v: f64 = v.trim().parse().ok()?;
                if !(0.0..=1.0).contains(&v) {
                    return None;
                }
                q = v;
            }
        }
    }
    Some((t.trim().to_string(), s.trim().to_string(), q))
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::HeaderValue;

    const OFFERS: &[&str] = &["application/json", "text/html"];

    fn pick(accept: &[&str]) -> Result<&'static str, String> {
        let mut h = HeaderMap::new();
        for a in accept {
            h.append(header::ACCEPT, HeaderValue::from_str(a).unwrap());
        }
        negotiate(&h, OFFERS).map_err(|e| e.kind())
    }

    #[test]
    fn defaults_ranges_and_qualities() {
        assert_eq!(pick(&[]), Ok("application/json"));
        assert_eq!(pick(&[""]), Ok("application/json"));
        assert_eq!(pick(&["*/*"]), Ok("application/json"));
        assert_eq!(pick(&["application/json"]), Ok("application/json"));
        assert_eq!(pick(&["text/html"]), Ok("text/html"));
        assert_eq!(pick(&["TEXT/HTML"]), Ok("text/html"));
        assert_eq!(pick(&["text/*"]), Ok("text/html"));
        assert_eq!(pick(&["application/*"]), Ok("application/json"));
        // what a browser sends
        assert_eq!(
            pick(&["text/html,application/xhtml+xml,application/xml;q=0.9,*/*;q=0.8"]),
            Ok("text/html")
        );
        assert_eq!(
            pick(&["text/html;q=0.5, application/json"]),
            Ok("application/json")
        );
        assert_eq!(
            pick(&["text/html, application/json;q=0.4"]),
            Ok("text/html")
        );
        assert_eq!(pick(&["text/html;q=0, */*"]), Ok("application/json"));
        assert_eq!(pick(&["application/json;q=0, */*"]), Ok("text/html"));
        // two Accept headers are one list
        assert_eq!(pick(&["image/png", "text/html"]), Ok("text/html"));
        // the most specific range decides
        assert_eq!(
            pick(&["text/*;q=0.9, text/html;q=0.1, application/json;q=0.5"]),
            Ok("application/json")
        );
    }

    #[test]
    fn nothing_acceptable_is_406() {
        for a in [
            "image/png",
            "application/problem+json",
            "text/html;q=0, application/json;q=0",
            "*/*;q=0",
            "nonsense",
            "text/html;q=2",
            "text/html;q=abc",
        ] {
            assert_eq!(pick(&[a]), Err("not-acceptable".into()), "{a}");
        }
    }
}
