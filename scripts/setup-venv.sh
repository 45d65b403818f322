#!/usr/bin/env bash
# Creates .venv with the pinned Python packages of python/requirements.txt, then installs the
# modules of python/ into it editable (pyproject.toml): every module and test imports them by name.
# Idempotent: does nothing when .venv already holds exactly these pins and this pyproject.toml.
set -euo pipefail
cd "$(dirname "$0")/.."
req=python/requirements.txt
stamp=.venv/.requirements.sha256
want=$(cat "$req" pyproject.toml | sha256sum | cut -d' ' -f1)
if [[ -x .venv/bin/python && -f $stamp && $(cat "$stamp") == "$want" ]]; then
    exit 0
fi
python3 -m venv .venv
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r "$req"
.venv/bin/python -m pip install --quiet --disable-pip-version-check -e .
echo "$want" >"$stamp"
