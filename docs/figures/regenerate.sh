#!/usr/bin/env bash
# Regenerates the README's stability-map figure and its numbers from this build:
#   bash docs/figures/regenerate.sh
# then update the README's tension-wind paragraph to the numbers the test
# `readme_tension_wind_numbers_are_this_builds` (crates/model/tests/readme_numbers.rs) prints.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=$(mktemp -d)
cargo run --release --quiet -- sweep examples/sweeps/tension_wind.toml --out "$out/tw" --quiet
cp "$out/tw/lambda1.png" docs/figures/sweep_tension_wind.png
cp "$out/tw/results.json" docs/figures/sweep_tension_wind.json
echo "wrote docs/figures/sweep_tension_wind.png and .json"
# The envelopes of docs/cli/envelope.md.
cargo run --release --quiet -- envelope examples/envelopes/circle.toml --out "$out/circle" --quiet > "$out/circle.txt"
cp "$out/circle/envelope.png" docs/figures/envelope_circle.png
cargo run --release --quiet -- envelope examples/envelopes/tension_wind.toml --out "$out/etw" --quiet > "$out/etw.txt"
cp "$out/etw/envelope.png" docs/figures/envelope_tension_wind.png
cp "$out/etw/results.json" docs/figures/envelope_tension_wind.json
cat "$out/circle.txt" "$out/etw.txt"
echo "wrote docs/figures/envelope_circle.png, envelope_tension_wind.png and .json"
# The atlas' three-parameter slice (docs/atlas.md), about a minute on two cores.
cargo run --release --quiet -- envelope examples/envelopes/atlas_slice.toml --out "$out/atlas" --quiet
cp "$out/atlas/envelope.png" docs/figures/envelope_atlas_slice.png
cp "$out/atlas/results.json" docs/figures/envelope_atlas_slice.json
echo "wrote docs/figures/envelope_atlas_slice.png and .json"
