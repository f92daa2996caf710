#!/usr/bin/env bash
# The README's test command: installs what the tests need on a fresh machine, then runs the
# formatting and lint checks, the no_std build of dasmat-core for the Cortex-M4F, and every test.
#
# Needs: a Rust toolchain from rustup and Python 3 with venv. apt-get waits up to 5 min for
# another program holding the package manager's lock. Installs: the thumbv7em-none-eabihf
# target and llvm-tools (rustup); qemu-system-arm, socat and slurm-wlm (apt-get, when run as root); a Python
# virtual environment target/interop-venv with pymavlink, pyserial, flightgear-python, numpy and
# scipy (pip), the real protocol clients of the interop tests; the npm packages of host-cli/view
# (the libraries dasmat view embeds) and tests/js (playwright-core), and chromium (apt-get, as
# root) for the view's tests. Tests that need a program that could not be
# installed skip with a printed reason; under CI (CI=true) they fail instead.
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

step "qemu-system-arm (runs the firmware), socat (pseudo-terminal pairs)"
missing=""
command -v qemu-system-arm >/dev/null 2>&1 || missing="$missing qemu-system-arm"
command -v socat >/dev/null 2>&1 || missing="$missing socat"
if [ -n "$missing" ]; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        apt-get -o DPkg::Lock::Timeout=300 update -qq
        # shellcheck disable=SC2086
        DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=300 install -y -qq $missing >/dev/null
    else
        echo "missing and cannot be installed here (needs root and apt-get):$missing"
        echo "the tests that need them will skip (or fail under CI)"
    fi
fi
command -v qemu-system-arm >/dev/null 2>&1 && qemu-system-arm --version | head -n 1
command -v socat >/dev/null 2>&1 && socat -V | sed -n 2p

step "Slurm (slurm-wlm: a single-node cluster for the job-array test of tests/tests/cluster.rs)"
if ! command -v sbatch >/dev/null 2>&1 || ! command -v slurmd >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        apt-get -o DPkg::Lock::Timeout=300 update -qq
        DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=300 install -y -qq slurm-wlm >/dev/null \
            || echo "apt-get could not install slurm-wlm: the Slurm test will skip (or fail under CI)"
    else
        echo "slurm-wlm missing and cannot be installed here (needs root and apt-get): the Slurm test will skip (or fail under CI)"
    fi
fi
command -v slurmd >/dev/null 2>&1 && slurmd -V

step "Python clients: target/interop-venv (pymavlink, pyserial, flightgear-python, scipy, numpy)"
venv=target/interop-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import pymavlink, serial, flightgear_python, scipy, numpy" 2>/dev/null; then
    if command -v python3 >/dev/null 2>&1 && python3 -m venv "$venv"; then
        "$venv/bin/pip" install -q pymavlink==2.4.50 pyserial==3.5 flightgear-python==2.1.0 numpy==2.4.6 scipy==1.17.1 \
            || echo "pip could not install the clients: the interop tests will skip (or fail under CI)"
    else
        echo "python3 with venv not found: the interop tests will skip (or fail under CI)"
    fi
fi

step "dasmat view: JavaScript libraries (npm ci in host-cli/view), the test driver (tests/js), Chromium"
if command -v npm >/dev/null 2>&1; then
    (cd host-cli/view && npm ci --no-audit --no-fund --silent) \
        || echo "npm ci failed in host-cli/view: dasmat view will say how to install its libraries"
    (cd tests/js && npm ci --no-audit --no-fund --silent) \
        || echo "npm ci failed in tests/js: the view tests will skip (or fail under CI)"
else
    echo "npm not found: dasmat view is built without its libraries; the view tests will skip (or fail under CI)"
fi
if ! command -v chromium >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        apt-get -o DPkg::Lock::Timeout=300 update -qq
        DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=300 install -y -qq chromium >/dev/null
    else
        echo "chromium missing and cannot be installed here (needs root and apt-get): the view tests will skip (or fail under CI)"
    fi
fi
command -v chromium >/dev/null 2>&1 && chromium --version 2>/dev/null | head -n 1

step "cargo fmt --check"
cargo fmt --all -- --check
(cd firmware-example && cargo fmt -- --check)

step "cargo clippy -D warnings (workspace and firmware)"
cargo clippy --workspace --all-targets -- -D warnings
(cd firmware-example && cargo clippy --release -- -D warnings \
    && cargo clippy --release --features board-netduinoplus2 --target-dir target/netduinoplus2 -- -D warnings)

step "cargo doc without warnings (broken links, unclosed tags)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

step "dasmat-core builds for thumbv7em-none-eabihf (no_std, no allocator)"
cargo build -p dasmat-core --release --target thumbv7em-none-eabihf

step "firmware: release build and memory figures"
bash tools/firmware.sh

step "cargo test --workspace"
cargo test --workspace
