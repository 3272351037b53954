//! The `meshpatch` command-line tool.
fn main() {}
