#!/usr/bin/env bash
# How central-v8.sql was made: session 1 of v8.db (the paper's table 1, imported and fitted)
# pushed by rig at schema v8 (commit b1bb6b6) to a new, empty PostgreSQL database, and that
# database dumped as plain INSERTs (no COPY: the test runs it through libpq, not psql).
#
#   tests/data/schema-v8/make-central.sh PATH/TO/v8/rig postgresql://.../EMPTY_DB
set -euo pipefail
rig="$1" url="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$here/v8.db" "$work/v8.db"
"$rig" --db "$work/v8.db" push 1 --to "$url" >/dev/null
pg_dump --inserts --no-owner --no-privileges --no-comments "$url" |
  grep -v -e '^--' -e '^$' -e '^\\' >"$here/central-v8.sql"
