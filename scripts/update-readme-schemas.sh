#!/usr/bin/env bash
# Rewrites every key table of the plugin READMEs and of docs/config-keys.md
# from the declared schemas: the lines between `<!-- schema: KIND NAME -->`
# and `<!-- /schema -->` become `zoo config schema NAME --kind KIND
# --markdown` (KIND "table" for [train], [eval], [dataset], ...). Run it after
# changing a schema; with --check it changes nothing and fails when a file
# is out of date (ctest docs.schemas; tests/plugins/readme_schema_test.cpp
# also checks the plugin READMEs). ZOO names the zoo binary.
set -euo pipefail
cd "$(dirname "$0")/.."
zoo=${ZOO:-build/bin/zoo}
check=0
[ "${1:-}" = "--check" ] && check=1
stale=0
for readme in plugins/*/README.md docs/config-keys.md; do
  tmp=$(mktemp)
  awk -v zoo="$zoo" '
    /^<!-- schema: [a-z ]+ [A-Za-z0-9_.-]+ -->$/ {
      print; kind = $3; name = $(NF - 1)
      for (i = 4; i < NF - 1; i++) kind = kind " " $i
      cmd = zoo " config schema " name " --kind \"" kind "\" --markdown --quiet"
      while ((cmd | getline line) > 0) print line
      if (close(cmd) != 0) { print "failed: " cmd > "/dev/stderr"; exit 1 }
      skipping = 1; next
    }
    /^<!-- \/schema -->$/ { skipping = 0 }
    !skipping { print }
  ' "$readme" > "$tmp"
  if cmp -s "$tmp" "$readme"; then
    rm "$tmp"
  elif [ $check = 1 ]; then
    rm "$tmp" && echo "out of date: $readme (run scripts/update-readme-schemas.sh)" && stale=1
  else
    mv "$tmp" "$readme" && echo "updated $readme"
  fi
done
exit $stale
