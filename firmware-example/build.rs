//! Puts the board's memory layout where the linker finds it: mps2-an386 by default,
//! netduinoplus2 with the feature `board-netduinoplus2`. Per-board files live in `boards/`;
//! there is deliberately no `memory.x` in the package root (it would win over this).
use std::path::PathBuf;

fn main() {
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let board = if std::env::var_os("CARGO_FEATURE_BOARD_NETDUINOPLUS2").is_some() {
        "boards/netduinoplus2/memory.x"
    } else {
        "boards/mps2-an386/memory.x"
    };
    std::fs::copy(board, out.join("memory.x")).expect("copy memory.x");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=boards");
    println!("cargo:rerun-if-changed=build.rs");
}
