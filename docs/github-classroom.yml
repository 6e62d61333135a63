# A sample workflow for GitHub Classroom or any GitHub Actions course: copy it into the
# student's template repository as .github/workflows/shadegrade.yml. On every push it grades
# the student's program with `shadegrade check --format github`: each failed check and each
# compile diagnostic becomes an annotation at the student's file and line, the run's page shows
# the score and a table of the checks (the job summary), and the job fails unless every check
# passed (exit code 1; 2 when the tool could not run). `--junit` also keeps a JUnit file.
#
# Change SHADEGRADE_GIT to where the course keeps shadegrade, and SUBMISSION to the file (or
# folder) students hand in.
name: shadegrade

on:
  push:
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

env:
  SHADEGRADE_GIT: https://github.com/YOUR-COURSE/shadegrade
  SUBMISSION: hw22.c

jobs:
  check:
    runs-on: ubuntu-24.04
    timeout-minutes: 15
    steps:
      - uses: actions/checkout@v4

      # lavapipe draws for wgpu without a GPU (the CPU backend needs nothing, but programs it
      # cannot run fall back to the GPU backend under `--backend auto`).
      - name: Install lavapipe
        run: sudo apt-get update && sudo apt-get install -y --no-install-recommends mesa-vulkan-drivers libvulkan1

      # The cache keeps one build per SHADEGRADE_GIT: delete it (Actions, Caches) for a new version.
      - name: Cache the shadegrade build
        uses: actions/cache@v4
        with:
          path: ~/.cargo/bin/shadegrade
          key: shadegrade-${{ runner.os }}-${{ env.SHADEGRADE_GIT }}

      - name: Install shadegrade
        run: command -v shadegrade || cargo install --locked --git "$SHADEGRADE_GIT" shadegrade

      - name: Grade
        run: shadegrade check "$SUBMISSION" --format github --junit shadegrade-junit.xml --deadline 600

      - name: Keep the JUnit file
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: shadegrade-junit
          path: shadegrade-junit.xml
          if-no-files-found: ignore
