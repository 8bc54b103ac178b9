#!/usr/bin/env bash
# The README's game, followed literally: an empty folder beside a checkout
# named `airtens`, the README's shell commands run in it, its Cargo.toml,
# src/main.rs and tests/flies.rs written from its own code blocks (the first
# sh, toml and the two rust blocks of "Add the plugin to your game"). The
# game is built against the workspace's target directory; the build must
# print no warning from our crates, and the game's test runs the game's kite
# headless until it is flying.
#
# Usage: scripts/readme-game.sh [WORK_DIR]
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:-$(mktemp -d)}"
mkdir -p "$work"
rm -rf "$work/my_kite_game"
ln -sfn "$repo" "$work/airtens"

# The N-th code block (1-based) of the given language in the README's
# "Add the plugin to your game" section.
block() {
    awk -v lang="$1" -v want="$2" '
        /^## / { in_section = ($0 == "## Add the plugin to your game") }
        !in_section { next }
        /^```/ {
            if (inside) { inside = 0; next }
            split(substr($0, 4), info, ",")
            if (info[1] == lang) { n++; if (n == want) { inside = 1; next } }
        }
        inside { print }
    ' "$repo/README.md"
}

cd "$work"
block sh 1 > setup.sh
for part in "$(block toml 1)" "$(block rust 1)" "$(block rust 2)"; do
    if [ -z "$part" ]; then
        echo "readme-game: a code block is missing from the README's game section" >&2
        exit 1
    fi
done
echo "readme-game: running the README's commands in $work"
cat setup.sh
bash -euo pipefail setup.sh
cd my_kite_game
block toml 1 > Cargo.toml
block rust 1 > src/main.rs
mkdir -p tests
block rust 2 > tests/flies.rs

export CARGO_TARGET_DIR="$repo/target"
# The workspace's lock file, so the game builds the versions the workspace
# tested (a game without it resolves the newest, which is also fine).
cp "$repo/Cargo.lock" Cargo.lock
log="$work/build.log"
cargo build --tests --bins 2>&1 | tee "$log"
# Cargo shows the warnings of path dependencies (our crates) and of the
# game itself, and silences those of registry crates: there must be none.
if grep -q -E "^warning" "$log"; then
    echo "readme-game: the game's build printed warnings:" >&2
    grep -E -A6 "^warning" "$log" >&2
    exit 1
fi
cargo test 2>&1 | tee -a "$log"
echo "readme-game: the README's game builds without warnings and its kite flies"
