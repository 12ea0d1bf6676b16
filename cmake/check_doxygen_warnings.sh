#!/usr/bin/env bash
# The CTest test docs_warning_free: runs doxygen on the docs target's Doxyfile
# and fails on every warning that cmake/doxygen-known-warnings.txt does not
# list. That list holds the warnings of headers not yet documented, one per
# line as "path: message" (no line number, so an edit elsewhere in the file
# does not invalidate it); it only shrinks: a listed warning that no longer
# appears is printed, to be deleted. An empty list means warning-free.
#   check_doxygen_warnings.sh DOXYGEN DOXYFILE SOURCE_DIR WORK_DIR
set -euo pipefail
export LC_ALL=C
doxygen=$1 doxyfile=$2 source=$3 work=$4
known=$source/cmake/doxygen-known-warnings.txt
mkdir -p "$work"
# The docs target's configuration, with the output and the warnings moved here.
{ cat "$doxyfile"
  printf 'OUTPUT_DIRECTORY = %s\nWARN_LOGFILE = %s\nWARN_AS_ERROR = NO\n' "$work" "$work/warnings.log"
} > "$work/Doxyfile"
rm -f "$work/warnings.log"
"$doxygen" "$work/Doxyfile" > "$work/doxygen.out"
# One line per warning: path relative to the source tree, line number dropped,
# continuation lines (the undocumented parameters) joined.
awk -v src="$source/" '
  function flush() { if (w != "") print w; w = "" }
  /^[^ ].*:[0-9]+: (warning|error): / {
    flush(); line = $0
    if (index(line, src) == 1) line = substr(line, length(src) + 1)
    sub(/:[0-9]+: (warning|error): /, ": ", line); w = line; next }
  /^ / { t = $0; sub(/^ +/, "", t); w = w " " t; next }
  NF { flush(); w = $0 }
  END { flush() }' "$work/warnings.log" | sort -u > "$work/warnings.txt"
{ grep -v -e '^#' -e '^$' "$known" || true; } | sort -u > "$work/known.txt"
comm -23 "$work/warnings.txt" "$work/known.txt" > "$work/new.txt"
comm -13 "$work/warnings.txt" "$work/known.txt" > "$work/fixed.txt"
if [ -s "$work/fixed.txt" ]; then
  echo "docs: $(wc -l < "$work/fixed.txt") listed warnings no longer appear; delete them from cmake/doxygen-known-warnings.txt:"
  sed 's/^/  /' "$work/fixed.txt"
fi
remaining=$(comm -12 "$work/warnings.txt" "$work/known.txt" | wc -l)
files=$(comm -12 "$work/warnings.txt" "$work/known.txt" | cut -d: -f1 | sort -u | wc -l)
if [ -s "$work/new.txt" ]; then
  echo "docs: $(wc -l < "$work/new.txt") Doxygen warnings (document these, do not list them):"
  sed 's/^/  /' "$work/new.txt"
  exit 1
fi
echo "docs: no new Doxygen warning; $remaining known warnings in $files headers remain (cmake/doxygen-known-warnings.txt)"
