#!/usr/bin/env bash
# Set up (once) and run the test suite on the best adapter (lavapipe without a GPU): scripts/test.sh [pytest options]
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
# The viewer tests open real windows under a virtual X server, which they start themselves.
if ! command -v Xvfb >/dev/null; then
    need_system_packages "Xvfb not found (the viewer tests need it)" xvfb
fi
cd "$ROOT"
exec "$VENV/bin/python" -m pytest -q "$@"
