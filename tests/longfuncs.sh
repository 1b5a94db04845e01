#!/bin/sh
# longfuncs.sh - files of src/ over 800 lines and functions over 150.
awk '
FNR == 1 { if (prev != "" && lines > 800) print prev ": " lines " lines"; prev = FILENAME }
{ lines = FNR }
/^[a-zA-Z_].*\(/ && !/;[ \t]*$/ { cand = $0; cl = FNR }
/^\{/ { start = FNR; name = cand }
/^\}/ && start { if (FNR - start > 150) print FILENAME ":" start ": " FNR - start " lines: " name; start = 0 }
END { if (lines > 800) print prev ": " lines " lines" }' "$@"
