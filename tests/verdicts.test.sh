#!/bin/sh
# verdicts.test.sh: unit tests of the report's criteria and helpers (tests/verdicts_test.py:
# scripts/verdicts.py and scripts/rates.py on small synthetic tables).
set -u
cd "$(dirname "$0")/.." || exit 1
${PYTHON:-python3} -m unittest -q tests/verdicts_test.py 2>&1 || { echo "verdicts.test.sh: FAIL"; exit 1; }
echo "verdicts.test.sh: ok"
