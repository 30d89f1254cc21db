# The cell's CI in its container, for the project's users (issue 45): the image
# docker/Dockerfile.ci builds from this checkout (debian:bookworm-slim from Docker Hub,
# the pinned wheels from PyPI), then every test in it with no network (docker/ci.sh).
# Its last figure on the development machine: docs/results/docker_ci.
name: docker-ci
on:
  push:
    branches: [main]
  pull_request:
jobs:
  docker-ci:
    runs-on: ubuntu-24.04
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      - name: Build the CI image and run every test in it
        run: docker/ci.sh
