//! Geodesic benchmark.
fn main() {}
