#!/usr/bin/env bash
# Fetches the official XFeat checkpoint (verlab/accelerated_features, Apache-2.0) into
# weights/xfeat.pt and checks it is byte-for-byte the published file, by its git blob id.
# See weights/README.md. Exit codes: 0 ok, 1 verification or download failed, 2 usage error.
set -euo pipefail

readonly URL="https://github.com/verlab/accelerated_features/raw/main/weights/xfeat.pt"
# `git hash-object` of weights/xfeat.pt in that repository: identifies the exact published bytes.
readonly OFFICIAL_BLOB="9da942e9c7406b8add3746bf98d4b1840233cd92"

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
output="$script_dir/xfeat.pt"

usage() {
  cat <<USAGE
usage: $(basename "$0") [--output PATH] [--force]   download the official xfeat.pt (default PATH: weights/xfeat.pt)
       $(basename "$0") --from FILE [--output PATH]  install a local copy, after checking it is the official file
       $(basename "$0") --verify FILE                only tell whether FILE is the official xfeat.pt
       $(basename "$0") --help

The official file has git blob id $OFFICIAL_BLOB.
A file that is not the official one is refused (and any temporary copy deleted); the build itself
accepts any checkpoint with the right tensors (see weights/README.md).
USAGE
}

# git blob id = sha1("blob <size>\0" + content); computed by hand where git is missing.
blob_id() {
  if command -v git >/dev/null 2>&1; then
    git hash-object --no-filters -- "$1"
  else
    local size
    size=$(wc -c <"$1" | tr -d ' ')
    { printf 'blob %s\0' "$size"; cat -- "$1"; } | sha1sum | cut -d' ' -f1
  fi
}

# Prints the verdict about FILE (named LABEL, default FILE); returns 0 only for the official file.
verify() {
  local file=$1 label=${2:-$1} id
  if [[ ! -f $file ]]; then
    echo "error: $file: no such file" >&2
    return 1
  fi
  id=$(blob_id "$file")
  if [[ $id == "$OFFICIAL_BLOB" ]]; then
    echo "ok: $label is the official xfeat.pt (git blob $id)"
    return 0
  fi
  echo "not official: $label has git blob $id, the official xfeat.pt has $OFFICIAL_BLOB" >&2
  return 1
}

tmp=""
cleanup() { if [[ -n $tmp ]]; then rm -f -- "$tmp"; fi; }
trap cleanup EXIT

# Verifies the temporary file, then renames it over $output (same directory, so the rename is atomic).
install_tmp() {
  if ! verify "$tmp" "$1"; then
    echo "refusing to install: deleted the unverified copy" >&2
    return 1
  fi
  chmod 0644 -- "$tmp"  # mktemp creates it private
  mv -f -- "$tmp" "$output"
  tmp=""
  echo "installed $output"
}

make_tmp() {
  mkdir -p -- "$(dirname -- "$output")"
  tmp=$(mktemp "$output.part.XXXXXX")
}

mode=download from="" force=0
while [[ $# -gt 0 ]]; do
  case $1 in
    -h|--help) usage; exit 0 ;;
    --verify)
      [[ $# -ge 2 ]] || { usage >&2; exit 2; }
      mode=verify from=$2; shift 2 ;;
    --from)
      [[ $# -ge 2 ]] || { usage >&2; exit 2; }
      mode=from from=$2; shift 2 ;;
    -o|--output)
      [[ $# -ge 2 ]] || { usage >&2; exit 2; }
      output=$2; shift 2 ;;
    --force) force=1; shift ;;
    *) echo "unknown argument: $1" >&2; usage >&2; exit 2 ;;
  esac
done

case $mode in
  verify)
    verify "$from" ;;
  from)
    [[ -f $from ]] || { echo "error: $from: no such file" >&2; exit 1; }
    make_tmp
    cp -- "$from" "$tmp"
    install_tmp "$from (copied)" ;;
  download)
    if [[ -e $output && $force -eq 0 ]]; then
      if verify "$output" 2>/dev/null; then exit 0; fi
      echo "$output exists and is not the official file; move it away or pass --force" >&2
      exit 1
    fi
    make_tmp
    echo "downloading $URL"
    if command -v curl >/dev/null 2>&1; then
      curl -fL --retry 3 --connect-timeout 20 -o "$tmp" "$URL" || { echo "download failed" >&2; exit 1; }
    elif command -v wget >/dev/null 2>&1; then
      wget -q --tries=3 --timeout=20 -O "$tmp" "$URL" || { echo "download failed" >&2; exit 1; }
    else
      echo "error: neither curl nor wget is installed" >&2
      exit 1
    fi
    install_tmp "the download" ;;
esac
