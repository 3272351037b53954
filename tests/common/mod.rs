//! Helpers shared by the integration tests: locating `../shared/data` and the skip rule.
//!
//! Tests that need the shared data call [`shared`]; when the folder is missing they skip with a
//! printed reason, unless `MESHPATCH_REQUIRE_DATA=1`, in which case missing data fails the test.

#![allow(dead_code)]

use std::path::PathBuf;

/// Path of `../shared/data/<rel>` relative to the crate root, or `None` (after printing why)
/// when it does not exist and `MESHPATCH_REQUIRE_DATA` is not `1`.
///
/// Panics (failing the test) when the data is missing and `MESHPATCH_REQUIRE_DATA=1`.
pub fn shared(rel: &str) -> Option<PathBuf> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data")
        .join(rel);
    if path.exists() {
        return Some(path);
    }
    if std::env::var("MESHPATCH_REQUIRE_DATA").as_deref() == Ok("1") {
        panic!(
            "shared data {} is missing and MESHPATCH_REQUIRE_DATA=1",
            path.display()
        );
    }
    eprintln!("skipping: shared data {} is missing", path.display());
    None
}
