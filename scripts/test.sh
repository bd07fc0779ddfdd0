#!/usr/bin/env bash
# The whole test suite, from a fresh clone: installs what it needs (the no_std target, rustfmt and
# clippy, qemu-system-arm and chromium, a Python venv with maturin, pytest, numpy, mcap, mypy and scipy), then
# runs formatting, lints, the Rust tests, the no_std build, the firmware example on QEMU, and the
# Python tests on the wheel (with Debian's Chromium for the HTML report). CI runs exactly this.
set -euo pipefail
cd "$(dirname "$0")/.."

# Each step prints the seconds since the start, so a slow step shows in CI's log.
step() { printf '\n==> [%4ds] %s\n' "$SECONDS" "$*"; }
trap 'printf "\n==> [%4ds] done\n" "$SECONDS"' EXIT

step "toolchain: rustfmt, clippy, thumbv7em-none-eabihf"
rustup component add rustfmt clippy >/dev/null
rustup target add thumbv7em-none-eabihf >/dev/null

# Two slow installs that build nothing run in the background from the start, while the Rust
# steps compile, each waited for before its first use: Debian's packages (QEMU for the
# firmware, Chromium for the headless-browser check of `susp report`,
# tests/python/test_report_browser.py; the index is updated only when one is missing, and the
# Chromium install takes ~75 s on a fresh machine), and the Python venv (.venv) with maturin and
# the wheel's dependencies and test extra, read from its pyproject.toml (one list, there).
BG_LOGS=$(mktemp -d)
trap 'printf "\n==> [%4ds] done\n" "$SECONDS"; rm -rf "$BG_LOGS"' EXIT
debian_packages() {
    local missing=()
    command -v qemu-system-arm >/dev/null || missing+=(qemu-system-arm)
    command -v chromium >/dev/null || missing+=(chromium)
    if [ ${#missing[@]} -gt 0 ]; then
        local sudo
        sudo=$([ "$(id -u)" = 0 ] || echo sudo)
        $sudo apt-get update -qq && $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
    fi
}
VENV="${SUSP_VENV:-.venv}"
python_venv() {
    [ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
    "$VENV/bin/python" -m pip install --quiet --upgrade pip
    "$VENV/bin/python" - >"$BG_LOGS/requirements.txt" <<'PY'
import tomllib
project = tomllib.load(open("crates/susp-py/pyproject.toml", "rb"))["project"]
print("\n".join(["maturin>=1.9.4", *project["dependencies"], *project["optional-dependencies"]["test"]]))
PY
    "$VENV/bin/python" -m pip install --quiet -r "$BG_LOGS/requirements.txt"
}
debian_packages >"$BG_LOGS/debian.log" 2>&1 &
DEBIAN_PID=$!
python_venv >"$BG_LOGS/python.log" 2>&1 &
PYTHON_PID=$!
# Waits for background job $1 (its pid in $2); on failure shows its log and stops the suite.
wait_for() {
    if ! wait "$2"; then
        cat "$BG_LOGS/$1.log" >&2
        echo "error: the background install '$1' failed (log above)" >&2
        exit 1
    fi
}

step "cargo fmt --check"
cargo fmt --all -- --check
cargo fmt --manifest-path examples/firmware/Cargo.toml -- --check

step "cargo clippy -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

# susp-py has no Rust tests (pytest covers it): building its test harness would only cost time.
# The dev profile compiles susp-core and the dependencies optimised (Cargo.toml), so these tests
# check the numerics as a release build computes them, and the multi-corner MPC runs in seconds.
step "cargo test --workspace --exclude susp-py"
cargo test --workspace --exclude susp-py

step "no_std build of susp-core for thumbv7em-none-eabihf"
cargo build -p susp-core --no-default-features --target thumbv7em-none-eabihf

step "Debian packages: qemu-system-arm, chromium (installed in the background since the start)"
wait_for debian "$DEBIAN_PID"

step "firmware example on QEMU's Cortex-M4F board mps2-an386 (its output is compared with the host by pytest)"
# Its own workspace (and .cargo/config.toml: target and QEMU runner), built into ours.
FIRMWARE_TARGET="${CARGO_TARGET_DIR:-$PWD/target}"
export SUSP_FIRMWARE_OUT="$FIRMWARE_TARGET/firmware-qemu.txt"
(cd examples/firmware && CARGO_TARGET_DIR="$FIRMWARE_TARGET" cargo build --release &&
    CARGO_TARGET_DIR="$FIRMWARE_TARGET" timeout 120 cargo run --release >"$SUSP_FIRMWARE_OUT")

step "Python venv (.venv) with the susp wheel and the test tools (dependencies installed in the background)"
wait_for python "$PYTHON_PID"
# The abi3 wheel, installed from its file with the test extras. Built in the dev profile, whose
# numerics are optimised as in release (Cargo.toml): it reuses the dependencies `cargo test` just
# compiled (a release wheel would compile them all again, about a minute) and runs the same
# susp-core code as the release wheel; only the thin binding layer is unoptimised.
WHEELS="${CARGO_TARGET_DIR:-$PWD/target}/test-wheels"
rm -rf "$WHEELS"
"$VENV/bin/maturin" build --profile dev -m crates/susp-py/Cargo.toml --out "$WHEELS"
"$VENV/bin/python" -m pip uninstall --quiet --yes susp 2>/dev/null || true
"$VENV/bin/python" -m pip install --quiet "$(echo "$WHEELS"/susp-*.whl)[test]"

step "pytest"
# The CLI (and beside it the example of a law written outside the crate) is the one `cargo test`
# built above: from the same tree as the wheel, so their numbers are compared bit for bit, and with
# the numerics optimised as in release (the dev profile, Cargo.toml); a second, release build of
# the CLI would cost two minutes and test the same code.
SUSP_BIN="${CARGO_TARGET_DIR:-$PWD/target}/debug/susp" "$VENV/bin/python" -m pytest tests/python -q -n auto
