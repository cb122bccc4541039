#![no_main]
//! Fuzz target `external_loads`: see `fuzz/entry.rs` for what one input exercises.

#[path = "../entry.rs"]
mod entry;

libfuzzer_sys::fuzz_target!(|data: &[u8]| entry::external_loads(data));
