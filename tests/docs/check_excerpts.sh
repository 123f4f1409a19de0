#!/usr/bin/env bash
# check_excerpts.sh README ROOT: every fenced code block that follows a line
#   <!-- excerpt: examples/NAME -->
# in README must be an excerpt of ROOT/examples/NAME: its non-blank lines, trimmed of
# surrounding whitespace, appear in that order among the file's trimmed lines (other
# lines of the file may come between them). A block line that is only "...", "// ..."
# or "# ..." marks an elision and is not looked for. Fails naming the first line that
# does not match. A README without markers passes.
set -euo pipefail
readme=$1 root=$2
fail() { echo "check_excerpts: FAIL: $*" >&2; exit 1; }
# trim TEXT: TEXT without surrounding whitespace (and a CR of a CRLF file), in REPLY.
trim() { local s=${1%$'\r'}; s=${s#"${s%%[![:space:]]*}"}; REPLY=${s%"${s##*[![:space:]]}"}; }
[ -f "$readme" ] || fail "no file $readme"

checked=0 lineno=0 name="" marker_line=0 fence="" block_lines=() block_nums=()
check_block() {
  local file=$root/examples/$name
  [ -f "$file" ] || fail "$readme:$marker_line: excerpt of examples/$name, which does not exist"
  local -a src=()
  local l
  while IFS= read -r l || [ -n "$l" ]; do trim "$l"; src+=("$REPLY"); done <"$file"
  local j=0 i want
  for i in "${!block_lines[@]}"; do
    want=${block_lines[$i]}
    while [ "$j" -lt "${#src[@]}" ] && [ "${src[$j]}" != "$want" ]; do j=$((j + 1)); done
    [ "$j" -lt "${#src[@]}" ] ||
      fail "$readme:${block_nums[$i]}: this line of the excerpt of examples/$name is not in the file (in this order): $want"
    j=$((j + 1))
  done
  checked=$((checked + 1))
}

while IFS= read -r raw || [ -n "$raw" ]; do
  lineno=$((lineno + 1))
  trim "$raw"; line=$REPLY
  if [ -n "$fence" ]; then  # inside an excerpt's code block
    if [[ "$line" == "$fence"* && -z "${line//${fence:0:1}/}" ]]; then
      check_block
      name="" fence="" block_lines=() block_nums=()
    elif [ -n "$line" ] && [[ ! "$line" =~ ^(//[[:space:]]*|#[[:space:]]*)?\.\.\.$ ]]; then
      block_lines+=("$line") block_nums+=("$lineno")
    fi
  elif [ -n "$name" ]; then  # after a marker: blank lines, then the opening fence
    if [[ "$line" =~ ^(\`\`\`+|~~~+) ]]; then
      fence=${BASH_REMATCH[1]}
    elif [ -n "$line" ]; then
      fail "$readme:$marker_line: the excerpt marker for examples/$name is not followed by a code block"
    fi
  elif [[ "$line" =~ ^\<\!--[[:space:]]*excerpt:[[:space:]]*examples/([^[:space:]]+)[[:space:]]*--\>$ ]]; then
    name=${BASH_REMATCH[1]} marker_line=$lineno
  fi
done <"$readme"
[ -z "$name" ] || fail "$readme:$marker_line: the excerpt of examples/$name has no code block or no closing fence"
echo "check_excerpts: $checked excerpt(s) of examples/ match"
