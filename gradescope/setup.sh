#!/usr/bin/env bash
# Gradescope autograder setup (runs once, as root, when the autograder image is built).
# The autograder zip holds this file, run_autograder, and a release build of shadegrade
# (`cargo build --release`, then copy target/release/shadegrade next to this file).
set -euo pipefail
apt-get update
# lavapipe: the CPU Vulkan driver shadegrade renders with (Gradescope has no GPU).
apt-get install -y --no-install-recommends mesa-vulkan-drivers libvulkan1
chmod +x /autograder/source/shadegrade
