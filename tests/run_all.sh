#!/usr/bin/env bash
# The README's test command: installs what the suite needs and runs it; extra arguments go to
# pytest (`-m slow` for the nightly profile, a file or `-k EXPR` for a part).
#   Debian packages, with apt when missing: chromium (the browser tests) and python3-venv (to
#   make a virtual environment); through sudo unless run as root.
#   Python packages: into the active virtual environment if there is one ($VIRTUAL_ENV), else
#   into .venv in the repository, made with the system's python3 (Debian's own refuses a bare
#   `pip install`, PEP 668). The package is installed editable with its test extras.
set -euo pipefail
cd "$(dirname "$0")/.."

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
missing=()
command -v chromium >/dev/null 2>&1 || missing+=(chromium)
if [ -z "${VIRTUAL_ENV:-}" ] && [ ! -x .venv/bin/python ] && ! python3 -c "import ensurepip" 2>/dev/null; then
    missing+=(python3-venv)
fi
if [ ${#missing[@]} -gt 0 ]; then
    echo "run_all.sh: installing with apt: ${missing[*]}"
    $SUDO apt-get update -qq
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi

if [ -n "${VIRTUAL_ENV:-}" ]; then
    PY="$VIRTUAL_ENV/bin/python"
else
    [ -x .venv/bin/python ] || python3 -m venv .venv
    PY=.venv/bin/python
fi
echo "run_all.sh: installing the package and its test extras into $("$PY" -c 'import sys; print(sys.prefix)')"
"$PY" -m pip install -q --disable-pip-version-check -e '.[test]'

# Two workers (pytest-xdist), the tests grouped as tests/conftest.py says: the files that judge
# time run one after another in one worker; `-n 0` among the arguments runs in one process.
status=0
"$PY" -m pytest -q -n 2 --dist loadgroup "$@" || status=$?
if [ "$status" -eq 5 ]; then
    echo "run_all.sh: pytest collected no tests (exit 5): nothing was tested" >&2
fi
exit "$status"
