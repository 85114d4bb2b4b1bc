#!/usr/bin/env bash
# setup.sh -- one-time machine set-up for the project: installs the pinned Debian
# packages that are missing and creates the project's Python virtual environment (the code
# generator's and the LCM recorder's pins).
# Called by make through stamp files, so a second run does nothing.
set -euo pipefail
cd "$(dirname "$0")/.."

what=${1:-all}

debian_packages() {
    local missing=()
    while read -r line; do
        line=${line%%#*}
        [ -n "${line// }" ] || continue
        local name=${line%%=*}
        if ! dpkg-query -W -f='${Status}' "$name" 2>/dev/null | grep -q "install ok installed"; then
            missing+=("$line")
        fi
    done < mk/debian-packages.txt
    if [ ${#missing[@]} -eq 0 ]; then
        return 0
    fi
    echo "setup: installing Debian packages: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    if ! DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"; then
        # The pinned version may have been superseded by a Debian point release.
        echo "setup: WARNING: pinned versions unavailable, installing current ones" >&2
        DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]%%=*}"
    fi
}

python_venv() {
    local py=${PYTHON:-python3}
    if [ ! -x .venv/bin/python ]; then
        echo "setup: creating .venv for the code generator"
        "$py" -m venv .venv
    fi
    .venv/bin/python -m pip install -q --disable-pip-version-check -r codegen/requirements.txt \
        -r services/lcm/requirements.txt
}

case "$what" in
    debian) debian_packages ;;
    venv) python_venv ;;
    all) debian_packages; python_venv ;;
    *) echo "usage: mk/setup.sh [debian|venv|all]" >&2; exit 1 ;;
esac
