//! Fuzzes the Mitsuba XML loader: any bytes, as a scene file, must give a scene or a `SceneError`,
//! never a panic. The first line may carry `-D` definitions (`name=value;name=value`), so the
//! `$name` substitution is fuzzed too. Relative file names resolve in an empty directory.
//!
//!     cargo +nightly fuzz run load_scene fuzz/corpus/load_scene -- -max_total_time=600

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (defines, xml) = match text.split_once('\n') {
        Some((first, rest)) if first.starts_with("-D ") => {
            let d = first[3..]
                .split(';')
                .filter_map(|kv| snell_scene::parse_define(kv).ok())
                .collect::<Vec<_>>();
            (d, rest)
        }
        _ => (Vec::new(), text),
    };
    let dir = std::env::temp_dir().join("snell-scene-fuzz-empty");
    let _ = std::fs::create_dir_all(&dir);
    let _ = snell_scene::load_str(xml, "fuzz.xml", &dir, &defines);
});
