#!/usr/bin/env bash
# Fetches the MakeHuman / MPFB2 files the converter reads (CC0; listed with their
# sha256 in inputs.sha256) from naver/anny's copy of the MPFB2 data, at the commit
# the committed model was made from, and checks every checksum.
#   tools/makehuman/fetch_assets.sh DEST [ANNY_GIT_DIR]
# ANNY_GIT_DIR: an existing clone or bare mirror of https://github.com/naver/anny
# (otherwise a blob-less clone is made in DEST/.anny). Files are taken one by one
# with `git show`, so unrelated files missing from a snapshot do not matter.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
dest="${1:?usage: fetch_assets.sh DEST [ANNY_GIT_DIR]}"
commit=e31b3af414fb272ba59e1b9856aea73e3f3e11ae
prefix=src/anny/data/mpfb2
mkdir -p "$dest"
git_dir="${2:-}"
if [ -z "$git_dir" ]; then
  git_dir="$dest/.anny"
  [ -d "$git_dir" ] || git clone --bare --filter=blob:none https://github.com/naver/anny "$git_dir"
fi
while read -r sum rel; do
  mkdir -p "$dest/$(dirname "$rel")"
  git --git-dir="$git_dir" show "$commit:$prefix/$rel" >"$dest/$rel.tmp"
  mv "$dest/$rel.tmp" "$dest/$rel"
done <"$here/inputs.sha256"
(cd "$dest" && sha256sum --quiet -c "$here/inputs.sha256")
echo "fetch_assets: $(wc -l <"$here/inputs.sha256") files in $dest, checksums match"
