#!/usr/bin/env bash
# Build the CI image from this checkout and run the tests in it, with no network.
#   docker/ci.sh                                    (a machine with Docker Hub)
#   ../shared/tools/docker-engine                   (here: a local engine and base image)
#   DOCKER_BUILD_ARGS="$(../shared/tools/docker-engine ca-args)" docker/ci.sh
# DOCKER_BUILD_ARGS is passed to docker build as written (e.g. --build-arg BASE_IMAGE=...).
set -euo pipefail
cd "$(dirname "$0")/.."
DOCKER=${DOCKER:-docker}
eval "$DOCKER build --network host ${DOCKER_BUILD_ARGS:-} -f docker/Dockerfile.ci -t grasp-cell-ci ."
# --shm-size: every DDS participant maps a 32 MB shared-memory segment (config/fastdds.xml),
# and docker's default 64 MB /dev/shm holds one: the others log "Failed to create segment"
# and fall back to UDP. Two test workers' cells hold about 40 participants at once.
exec "$DOCKER" run --rm --network none --shm-size "${CELL_SHM_SIZE:-2g}" grasp-cell-ci
