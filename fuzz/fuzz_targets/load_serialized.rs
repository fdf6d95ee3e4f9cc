//! Fuzzes the `.serialized` mesh reader: any bytes, as a file, with any `shape_index` (the first byte),
//! must give a mesh or an error message, never a panic or an unbounded allocation.
//!
//!     cargo +nightly fuzz run load_serialized -- -max_total_time=600

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&index, bytes)) = data.split_first() else {
        return;
    };
    let _ = snell_scene::parse_serialized(bytes, u32::from(index % 4));
});
