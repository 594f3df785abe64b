#!/usr/bin/env bash
# The web pages' code (the report and sweep.html), linted as web code: ESLint (src/report/.eslintrc.json:
# eslint:recommended plus strict mode, no shadowing, no globals) on its scripts, HTML Tidy
# on the pages. Both come from Debian (eslint, tidy; installed by scripts/setup.sh).
set -euo pipefail
dir=${1:?usage: report_lint.sh SRC_REPORT_DIR}
cd "$dir"
for tool in eslint tidy; do
  command -v "$tool" > /dev/null || { echo "report_lint: $tool not found (scripts/setup.sh installs it)"; exit 1; }
done
# Debian's eslint keeps its modules in /usr/share/nodejs, which a Node.js from elsewhere
# does not search; its default formatter needs a module Debian does not ship with it.
NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH} eslint --no-eslintrc -c .eslintrc.json -f unix --max-warnings 0 ./*.js
for page in ./*.html; do tidy -q -e "$page"; done
echo "report_lint: $(ls ./*.js | wc -l) scripts and $(ls ./*.html | wc -l) pages clean"
