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
