#!/usr/bin/env bash
# Set up (once) and render the default scene: scripts/render.sh [wgpu-ocean render options]
# e.g. scripts/render.sh --out ocean.png --set sky.time_of_day=18
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
exec "$VENV/bin/wgpu-ocean" render "$@"
