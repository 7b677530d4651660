//! The reference data in `shared/data` beside the clone (Winter's gait coordinates, the C3D
//! sample files), read in place and never copied into the repository: their SOURCE.md files
//! say so. A plain clone has no `shared/` beside it; a test that needs the data then says on
//! the terminal what it skipped, and passes. CI lays `shared/` beside its clone, so there
//! every such test runs in full.
//!
//! Included into each test crate that needs it with
//! `#[path = "../../../tests/support/shared_data.rs"] mod shared_data;`.

use std::io::Write;
use std::path::PathBuf;

/// The path of `rel` inside `shared/data`, or None (after saying so) when it is not there.
pub fn shared_data(rel: &str) -> Option<PathBuf> {
    // Every crate sits at crates/NAME, so the workspace's neighbour is three levels up.
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(rel);
    if path.exists() {
        return Some(path);
    }
    let test = std::thread::current()
        .name()
        .unwrap_or("a test")
        .to_string();
    // Straight to the terminal: the test harness captures `eprintln!`, not the stream itself.
    let _ = writeln!(
        std::io::stderr(),
        "skipped {test}: shared/data/{rel} is not beside this clone (CI has it)"
    );
    None
}
