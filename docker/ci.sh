#!/usr/bin/env bash
# Build the CI image from this checkout and run the tests in it.
set -euo pipefail
cd "$(dirname "$0")/.."
docker build -f docker/Dockerfile.ci -t grasp-cell-ci .
docker run --rm --network none grasp-cell-ci
