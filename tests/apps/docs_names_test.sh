#!/usr/bin/env bash
# Issue 26, item 21: the docs name no function or type that the code does not have. Every
# `module::name` (or `module::Type::member`) written in backticks in README.md and docs/*.md must be
# a word of the module's headers (include/rftaxis/MODULE/) when MODULE is one, else of the sources
# (include/, src/, apps/, python/). Found stale before: `experiment::make_options` (ARCHITECTURE.md;
# it is episode_options) and `seek::large_scale_ascent_end` (continuous.md; large_scale_ascent).
# Usage: docs_names_test.sh SOURCE_DIR
set -u
src=$1
cd "$src" || exit 2
failures=0 checked=0
while read -r id; do
  ns=${id%%::*} last=${id##*::}
  dirs=(include src apps python)
  [[ -d include/rftaxis/$ns ]] && dirs=("include/rftaxis/$ns")
  checked=$((checked + 1))
  if ! grep -rqw -- "$last" "${dirs[@]}"; then
    echo "FAIL $id: no '$last' in ${dirs[*]} ($(grep -l -- "$id" README.md docs/*.md | tr '\n' ' '))"
    failures=$((failures + 1))
  fi
done < <(grep -oh '`[a-z_]*::[A-Za-z_:]*[A-Za-z_]' README.md docs/*.md | tr -d '`' | sort -u)
echo "docs names: $checked checked, $failures not in the code"
((checked > 0 && failures == 0))
