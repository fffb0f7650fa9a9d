#!/usr/bin/env bash
# Installs evo (the trajectory evaluator, from PyPI) into its own virtual environment, so that
# docs/trajectories.md's evo_ape / evo_traj commands run: `make evo`, then
#   build/evo-venv/bin/evo_ape tum truth.tum estimate.tum
# EVO_VENV overrides the location. Idempotent. Needs python3-venv (scripts/install_deps.sh).
set -euo pipefail
VENV=${EVO_VENV:-build/evo-venv}
if [ -x "${VENV}/bin/evo_ape" ]; then
  echo "install_evo: evo present in ${VENV}"
  exit 0
fi
/usr/bin/python3 -m venv "${VENV}"
"${VENV}/bin/pip" install --quiet evo
echo "install_evo: $("${VENV}/bin/evo_ape" --version 2>/dev/null || echo evo) in ${VENV}"
