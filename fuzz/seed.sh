#!/bin/sh
# seed.sh SOURCE_DIR CORPUS_DIR: copy the example and bad models into a libFuzzer seed corpus.
set -eu
src=${1:?source dir}
out=${2:?corpus dir}
mkdir -p "$out"
for f in "$src"/models/*.xml "$src"/tests/reliability/bad_models/*.xml "$src"/tests/reliability/models/*.xml; do
  [ -f "$f" ] || continue
  # Skip anything large (the loader's size limit is not what we want to fuzz).
  [ "$(wc -c < "$f")" -le 65536 ] || continue
  cp "$f" "$out/$(basename "$(dirname "$f")")_$(basename "$f")"
done
echo "seed corpus: $(ls "$out" | wc -l) files in $out"
