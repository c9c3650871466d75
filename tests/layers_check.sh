#!/bin/bash
# layers_check: the folders of src/ depend only downward, in the order
#   model < scene < io < media < render < figure < run < sweep < cli
# (CONVENTIONS.md): a file may include its own folder's headers, the public
# ones (taxis/) and those of a folder below its own, never one above. So
# the model reads no scene key table, render option or file, and a new
# include that points up fails here, naming the file and the line.
set -u
root=${1:?usage: layers_check.sh REPO}
order=(model scene io media render figure run sweep cli)
rank() {
    local i
    for i in "${!order[@]}"; do [ "${order[$i]}" = "$1" ] && { echo "$i"; return; }; done
    echo -1
}
bad=0
for d in "$root"/src/*/; do
    folder=$(basename "$d")
    mine=$(rank "$folder")
    if [ "$mine" -lt 0 ]; then
        echo "src/$folder: a folder not in the layer order (tests/layers_check.sh, CONVENTIONS.md)"
        bad=1
        continue
    fi
    while IFS=: read -r file line text; do
        dep=$(sed -E 's/^#include "([a-z_]+)\/.*/\1/' <<<"$text")
        [ "$dep" = taxis ] && continue
        theirs=$(rank "$dep")
        if [ "$theirs" -lt 0 ] || [ "$theirs" -gt "$mine" ]; then
            echo "${file#"$root"/}:$line: $folder includes $dep, a layer above it: $text"
            bad=1
        fi
    done < <(grep -Hn '^#include "[a-z_]*/' "$d"*.[ch] 2>/dev/null)
done
[ "$bad" = 0 ] && echo "layers: every include of src/ points down (${order[*]})"
exit "$bad"
