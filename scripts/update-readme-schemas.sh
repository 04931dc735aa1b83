#!/usr/bin/env bash
# Rewrites every key table of the plugin READMEs from the components'
# declared schemas: the lines between `<!-- schema: KIND NAME -->` and
# `<!-- /schema -->` become `zoo config schema NAME --kind KIND --markdown`.
# tests/plugins/readme_schema_test.cpp fails when a README and its schema
# disagree; run this after changing a schema. ZOO names the zoo binary.
set -euo pipefail
cd "$(dirname "$0")/.."
zoo=${ZOO:-build/bin/zoo}
for readme in plugins/*/README.md; do
  tmp=$(mktemp)
  awk -v zoo="$zoo" '
    /^<!-- schema: [a-z ]+ [A-Za-z0-9_-]+ -->$/ {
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
  if ! cmp -s "$tmp" "$readme"; then mv "$tmp" "$readme" && echo "updated $readme"; else rm "$tmp"; fi
done
