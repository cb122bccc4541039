#![no_main]
//! Fuzz target `json_request`: see `fuzz/entry.rs` for what one input exercises.

#[path = "../entry.rs"]
mod entry;

libfuzzer_sys::fuzz_target!(|data: &[u8]| entry::json_request(data));
