#!/usr/bin/env bash
# Installs what the real-browser test (tests/browser) needs besides the pip packages of
# environment.txt (playwright's Python package is pinned there): Debian's chromium, if
# /usr/bin/chromium is missing. Needs root (or passwordless sudo) and Debian's apt.
# Called by .ci/run before the tests; safe to run again.
set -euo pipefail

if [ -x /usr/bin/chromium ]; then
    echo "install_browser: $(/usr/bin/chromium --version 2>/dev/null || echo chromium) already installed"
    exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
    SUDO=""
elif command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
else
    echo "install_browser: /usr/bin/chromium is missing and this user cannot run apt-get (not root, no sudo)" >&2
    exit 1
fi

if ! command -v apt-get >/dev/null 2>&1; then
    echo "install_browser: /usr/bin/chromium is missing and apt-get is not available; install chromium by hand" >&2
    exit 1
fi

export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q chromium
/usr/bin/chromium --version
