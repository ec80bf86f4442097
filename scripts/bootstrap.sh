#!/usr/bin/env bash
# Make sure a Python 3.11 with venv support exists, then build .venv with pinned packages.
# Debian packages are installed with apt-get only when something is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

apt_install() {
    if [ "$(id -u)" -ne 0 ]; then
        echo "bootstrap: need Debian packages $* (run as root or install them)" >&2
        exit 1
    fi
    DEBIAN_FRONTEND=noninteractive apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@"
}

PY=${PYTHON:-}
if [ -z "$PY" ]; then
    for candidate in python3.11 python3; do
        if command -v "$candidate" >/dev/null 2>&1 \
            && "$candidate" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))'; then
            PY=$candidate
            break
        fi
    done
fi
if [ -z "$PY" ]; then
    apt_install python3 python3-venv python3-dev
    PY=python3
fi
# The VDA 5050 robot-bus tests run a real MQTT broker (Debian's mosquitto) on a free port.
if ! command -v mosquitto >/dev/null 2>&1 && [ ! -x /usr/sbin/mosquitto ]; then
    if [ "$(id -u)" -eq 0 ]; then
        apt_install mosquitto
    else
        echo "bootstrap: the VDA 5050 tests need Debian's mosquitto (apt-get install mosquitto)" >&2
    fi
fi
if [ ! -x .venv/bin/python ]; then
    "$PY" -m venv .venv 2>/dev/null || { apt_install python3-venv; rm -rf .venv; "$PY" -m venv .venv; }
fi
.venv/bin/python -m pip install -q --disable-pip-version-check -c requirements.lock -e '.[dev,bim,llm]'
# The twin's tests start a throw-away PostgreSQL server: they need Debian's server binaries.
if ! ls /usr/lib/postgresql/*/bin/initdb >/dev/null 2>&1 && ! command -v initdb >/dev/null 2>&1; then
    if [ "$(id -u)" -eq 0 ]; then
        apt_install postgresql
    else
        echo "bootstrap: the twin's PostgreSQL tests need Debian's postgresql (apt-get install postgresql)" >&2
    fi
fi
# The UI's browser tests and `sitetwin bench ui` drive Debian's Chromium through Playwright
# (executable_path; Playwright's own browser download is never used).
if [ ! -x /usr/lib/chromium/chromium ] && ! command -v chromium >/dev/null 2>&1; then
    if [ "$(id -u)" -eq 0 ]; then
        apt_install chromium
    else
        echo "bootstrap: the UI's browser tests need Debian's chromium (apt-get install chromium)" >&2
    fi
fi
