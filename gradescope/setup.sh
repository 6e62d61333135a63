#!/usr/bin/env bash
# Gradescope autograder setup: runs once, as root, when the autograder image is built on
# Gradescope's Ubuntu 22.04 image. `shadegrade gradescope package` writes the zip this comes
# in: this file, run_autograder, rubric.toml (and the models it names) and the shadegrade
# binary, which needs glibc 2.35 or older (README: As a Gradescope autograder).
set -euo pipefail
SOURCE="${AUTOGRADER_ROOT:-/autograder}/source"
# lavapipe, the CPU Vulkan driver the GPU backend renders with (Gradescope has no GPU); the
# CPU backend (--backend cpu) needs nothing. Installed only when missing.
missing=()
for package in mesa-vulkan-drivers libvulkan1; do
    if [ "$(dpkg-query -W -f='${db:Status-Status}' "$package" 2>/dev/null)" != installed ]; then
        missing+=("$package")
    fi
done
if [ "${#missing[@]}" -gt 0 ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update
    apt-get install -y --no-install-recommends "${missing[@]}"
fi
chmod +x "$SOURCE/shadegrade" "$SOURCE/run_autograder"
# Fails the image build, not every student's run, when the binary cannot start here.
"$SOURCE/shadegrade" --version
