#!/usr/bin/env bash
# The README's test command: installs what the tests need on a fresh machine, then runs the
# formatting and lint checks, the no_std build of dasmat-core for the Cortex-M4F, and every test.
#
# Needs: a Rust toolchain from rustup. Installs: the thumbv7em-none-eabihf target and llvm-tools
# (rustup), qemu-system-arm (apt-get, when run as root). Tests that need a program that could not
# be installed skip with a printed reason; under CI (CI=true) they fail instead.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "toolchain: thumbv7em-none-eabihf target, clippy, rustfmt"
if command -v rustup >/dev/null 2>&1; then
    rustup target add thumbv7em-none-eabihf
    rustup component add clippy rustfmt llvm-tools
else
    echo "rustup not found: the thumbv7em-none-eabihf target must already be installed"
fi

step "qemu-system-arm (runs the firmware)"
if ! command -v qemu-system-arm >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq qemu-system-arm >/dev/null
    else
        echo "qemu-system-arm missing and cannot be installed here (needs root and apt-get):"
        echo "the firmware test will skip (or fail under CI)"
    fi
fi
command -v qemu-system-arm >/dev/null 2>&1 && qemu-system-arm --version | head -n 1

step "cargo fmt --check"
cargo fmt --all -- --check
(cd firmware-example && cargo fmt -- --check)

step "cargo clippy -D warnings (workspace and firmware)"
cargo clippy --workspace --all-targets -- -D warnings
(cd firmware-example && cargo clippy --release -- -D warnings)

step "dasmat-core builds for thumbv7em-none-eabihf (no_std, no allocator)"
cargo build -p dasmat-core --release --target thumbv7em-none-eabihf

step "firmware: release build and memory figures"
bash tools/firmware.sh

step "cargo test --workspace"
cargo test --workspace
