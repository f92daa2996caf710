//! Puts the board's memory layout where the linker finds it. Per-board files live in
//! `boards/`; there is deliberately no `memory.x` in the package root (it would win over this).
use std::path::PathBuf;

fn main() {
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let board = "boards/mps2-an386/memory.x";
    std::fs::copy(board, out.join("memory.x")).expect("copy memory.x");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed={board}");
    println!("cargo:rerun-if-changed=build.rs");
}
