#!/usr/bin/env bash
# Rewrites the settings tables of docs/algorithms.md from the algorithms' own declarations
# (`build/gibench algorithms --markdown`): each table between its marker comments is replaced,
# so the page can never disagree with the code (test_algorithm_docs checks that it does not).
# Run after changing a setting, from a built tree: scripts/update-algorithm-docs.sh
set -euo pipefail
cd "$(dirname "$0")/.."
binary=${1:-build/gibench}
tables=$("$binary" algorithms --markdown)
TABLES="$tables" python3 - docs/algorithms.md <<'PY'
import os, re, sys
page_file = sys.argv[1]
page = open(page_file, encoding="utf-8").read()
block = re.compile(r"<!-- settings of (\S+),.*?<!-- end of settings of \1 -->\n", re.S)
# The shell strips the last newline of the command output.
tables = {m.group(1): m.group(0) for m in block.finditer(os.environ["TABLES"] + "\n")}
seen = set()
def replace(match):
    name = match.group(1)
    if name not in tables:
        sys.exit(f"docs/algorithms.md has a settings table for '{name}', which is not registered")
    seen.add(name)
    return tables[name]
page = block.sub(replace, page)
missing = sorted(set(tables) - seen)
if missing:
    sys.exit("docs/algorithms.md has no settings table for " + ", ".join(missing) +
             ": add the marker lines where it belongs (see the other algorithms)")
open(page_file + ".partial", "w", encoding="utf-8").write(page)
os.replace(page_file + ".partial", page_file)
PY
echo "docs/algorithms.md: settings tables rewritten from $binary"
