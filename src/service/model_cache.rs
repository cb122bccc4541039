//! Parsed inline models, by their exact text: a lab's pipeline sends the same subject-scaled
//! `.osim` with every trial, and parsing it (XML, functions, paths) is a large part of a
//! request. The API stays stateless: the same bytes give the same model, whether it was parsed
//! now or for an earlier request; an entry is found by comparing the whole text (no hash whose
//! collision could hand a request another subject's model). Only models that parsed are kept,
//! the most recently used first, at most [`CAPACITY`].

use std::sync::{Arc, Mutex};

use crate::model::{parse_osim, Model, ModelError};

/// Models kept (each a few MB at most; the texts are kept to compare).
pub const CAPACITY: usize = 8;

struct Entry {
    text: Arc<str>,
    model: Arc<Model>,
}

static CACHE: Mutex<Vec<Entry>> = Mutex::new(Vec::new());

/// The model of `text`: parsed once, then shared.
pub fn parsed(text: &str) -> Result<Arc<Model>, ModelError> {
    if let Ok(mut cache) = CACHE.lock() {
        if let Some(i) = cache.iter().position(|e| *e.text == *text) {
            let e = cache.remove(i);
            let model = e.model.clone();
            cache.insert(0, e);
            return Ok(model);
        }
    }
    let model = Arc::new(parse_osim(text)?);
    if let Ok(mut cache) = CACHE.lock() {
        if !cache.iter().any(|e| *e.text == *text) {
            cache.insert(
                0,
                Entry {
                    text: Arc::from(text),
                    model: model.clone(),
                },
            );
            cache.truncate(CAPACITY);
        }
    }
    Ok(model)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixture::DEFAULT_MODEL;

    #[test]
    fn the_same_text_is_parsed_once_and_another_text_is_another_model() {
        let a = parsed(DEFAULT_MODEL).unwrap();
        let b = parsed(DEFAULT_MODEL).unwrap();
        assert!(
            Arc::ptr_eq(&a, &b),
            "the same bytes give the same parsed model"
        );
        assert_eq!(*a, parse_osim(DEFAULT_MODEL).unwrap());
        // one byte more (a trailing newline) is another text: parsed, not matched
        let other = format!("{DEFAULT_MODEL}\n");
        let c = parsed(&other).unwrap();
        assert!(!Arc::ptr_eq(&a, &c));
        // a text that does not parse is an error every time, and is not kept
        assert!(parsed("<OpenSimDocument>").is_err());
        assert!(parsed("<OpenSimDocument>").is_err());
        let cache = CACHE.lock().unwrap();
        assert!(cache.len() <= CAPACITY);
        assert!(cache
            .iter()
            .all(|e| !e.text.starts_with("<OpenSimDocument>")));
    }
}
