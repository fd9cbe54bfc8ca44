#!/usr/bin/env bash
# Runs every ```sh block of a Markdown file (README.md), in order, in one fresh folder, with the
# build's bin/ first on PATH: the commands the README prints must run as printed. A block fails
# the test when any of its commands exits non-zero (bash -e -o pipefail). Usage:
#   run_examples.sh FILE.md BIN_DIR
set -euo pipefail
md=$1
bin=$(cd "$2" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/vantage-readme.XXXXXX")
trap 'rm -rf "$work"' EXIT
blocks=0
block=""
in_block=0
line_no=0
start=0
run_block() {
  blocks=$((blocks + 1))
  echo "--- ${md}:${start}: block ${blocks}"
  printf '%s\n' "$block"
  if ! (cd "$work" && PATH="$bin:$PATH" bash -e -o pipefail -c "$block"); then
    echo "FAILED: the sh block at ${md}:${start}" >&2
    exit 1
  fi
}
while IFS= read -r line || [[ -n $line ]]; do
  line_no=$((line_no + 1))
  if [[ $in_block == 0 && $line == '```sh' ]]; then
    in_block=1
    block=""
    start=$line_no
  elif [[ $in_block == 1 && $line == '```' ]]; then
    in_block=0
    run_block
  elif [[ $in_block == 1 ]]; then
    block+="$line"$'\n'
  fi
done < "$md"
if [[ $in_block == 1 ]]; then
  echo "FAILED: the sh block at ${md}:${start} is not closed" >&2
  exit 1
fi
if [[ $blocks == 0 ]]; then
  echo "FAILED: ${md} has no sh block" >&2
  exit 1
fi
echo "all ${blocks} sh blocks of ${md} ran"
