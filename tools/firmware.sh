#!/usr/bin/env bash
# Builds the example firmware (release, thumbv7em-none-eabihf) and prints what each program
# takes of the board's memory, from the linked ELF's sections (llvm-size from rustup's
# llvm-tools):
#   flash = .vector_table + .text + .rodata + .data (the initial values are stored in flash)
#   RAM   = .data + .bss + .uninit (static; the stack grows down from the top of RAM: its
#           high-water mark is measured at run time, see `dasmat bench --firmware`)
# Boards: mps2-an386 (the default; 4 MiB flash, 4 MiB RAM) and netduinoplus2 (feature
# board-netduinoplus2; 1 MiB flash, 128 KiB RAM).
set -euo pipefail
cd "$(dirname "$0")/../firmware-example"

cargo build --release --quiet
cargo build --release --quiet --features board-netduinoplus2 --target-dir target/netduinoplus2
size_tool="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin/llvm-size"
if [ ! -x "$size_tool" ]; then
    size_tool="$(command -v llvm-size || true)"
fi
if [ -z "$size_tool" ]; then
    echo "firmware built; no llvm-size for the memory figures (rustup component add llvm-tools)"
    exit 0
fi
printf '%-16s %-14s %10s %10s   (bytes)\n' firmware board flash RAM
for board in mps2-an386 netduinoplus2; do
  release=target/thumbv7em-none-eabihf/release
  [ "$board" = netduinoplus2 ] && release=target/netduinoplus2/thumbv7em-none-eabihf/release
  for bin in step_check step_check_f16 step_check_twin flight_computer; do
    "$size_tool" -A "$release/$bin" | awk -v bin="$bin" -v board="$board" '
        $1 == ".vector_table" || $1 == ".text" || $1 == ".rodata" { flash += $2 }
        $1 == ".data" { flash += $2; ram += $2 }
        $1 == ".bss" || $1 == ".uninit" { ram += $2 }
        END { printf "%-16s %-14s %10d %10d\n", bin, board, flash, ram }'
  done
done
