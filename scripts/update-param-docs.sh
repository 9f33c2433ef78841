#!/usr/bin/env bash
# Regenerates the parameter tables in the docs from `ofnav params` (the tables are the structs'
# describe(), include/ofnav/common/parameters.hpp):
#   docs/controllers.md  <- ofnav params                    (from "### `ofmpc`" to the end)
#   docs/scenarios.md    <- ofnav params --tables scenario  (from "### Top-level keys" up to "## Building on another file")
#   docs/file_formats.md <- ofnav params --tables training  (from "### Top-level keys" up to "## Output files")
# CliTest.ParamsTablesInTheDocsAreTheCommandsOutput fails when they drift.
# Usage: scripts/update-param-docs.sh [path/to/ofnav]   (default build/ofnav)
set -euo pipefail
cd "$(dirname "$0")/.."
OFNAV=${1:-build/ofnav}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$OFNAV" params > "$tmp/controllers.md"
"$OFNAV" params --tables scenario > "$tmp/scenario.md"
"$OFNAV" params --tables training > "$tmp/training.md"
/usr/bin/python3 - "$tmp" <<'PY'
import sys
tmp = sys.argv[1]
def splice(doc, start, end, generated):
    text = open(doc).read()
    i = text.index(start)
    j = text.index(end, i) if end else len(text)
    new = text[:i] + open(generated).read() + ("\n" + text[j:] if end else "")
    open(doc + ".tmp", "w").write(new)
    import os
    os.replace(doc + ".tmp", doc)
splice("docs/controllers.md", "### `ofmpc`", None, f"{tmp}/controllers.md")
splice("docs/scenarios.md", "### Top-level keys", "## Building on another file", f"{tmp}/scenario.md")
splice("docs/file_formats.md", "### Top-level keys", "## Output files", f"{tmp}/training.md")
PY
echo "updated docs/controllers.md, docs/scenarios.md, docs/file_formats.md"
