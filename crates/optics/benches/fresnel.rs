//! Placeholder, replaced by the Fresnel benchmarks.
fn main() {}
