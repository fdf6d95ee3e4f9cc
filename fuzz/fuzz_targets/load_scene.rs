//! Fuzzes the Mitsuba XML loader: any bytes, as a scene file, must give a scene or a `SceneError`,
//! never a panic. The first line may carry `-D` definitions (`name=value;name=value`), so the
//! `$name` substitution is fuzzed too. Relative file names resolve in a directory that holds only
//! `assets/m.serialized` (two small meshes) and `assets/flat.spd`, so `<path value="assets"/>`,
//! `serialized` meshes (every `shape_index`) and file spectra are reached; the seeds in `fuzz/seeds/`
//! use them.
//!
//!     cargo +nightly fuzz run load_scene fuzz/corpus/load_scene -- -max_total_time=600

#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The fuzz directory with its two asset files, written once per process.
fn assets() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("snell-scene-fuzz-{}", std::process::id()));
        let _ = std::fs::create_dir_all(d.join("assets"));
        let tri = |s: f32| {
            (
                vec![glam::Vec3::ZERO, glam::Vec3::new(s, 0.0, 0.0), glam::Vec3::new(0.0, s, 0.0)],
                None,
                None,
                vec![[0u32, 1, 2]],
            )
        };
        let _ = std::fs::write(
            d.join("assets/m.serialized"),
            snell_scene::write_serialized(&[tri(1.0), tri(2.0)]),
        );
        let _ = std::fs::write(d.join("assets/flat.spd"), "360 0.5\n830 0.5\n");
        d
    })
}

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
    let dir = assets();
    if let Err(e) = snell_scene::load_str(xml, "fuzz.xml", dir, &defines) {
        // Every error names a place in a file.
        assert!(e.location().line >= 1, "{e}");
    }
});
