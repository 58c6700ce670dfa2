#!/bin/sh
# One binary's command-line contract (issue 10 item 24): --help prints the usage and exits 0;
# an unknown option exits 2; each further argument list given must exit 2 too (e.g. a number
# option with a non-numeric value).
#   tools/ci/check_cli.sh BINARY [BAD_ARGS ...]   (BAD_ARGS: one argument list per word, split
#                                                 at ':'; e.g. --views:abc)
set -u
binary=$1
shift
failures=0
expect() {
  wanted=$1
  shift
  "$binary" "$@" >/tmp/ius-check-cli.$$ 2>&1
  got=$?
  if [ "$got" -ne "$wanted" ]; then
    echo "FAIL: $binary $* exited $got, expected $wanted:"
    sed 's/^/  | /' /tmp/ius-check-cli.$$ | head -5
    failures=$((failures + 1))
  else
    echo "ok: $binary $* -> $got"
  fi
}
expect 0 --help
expect 2 --no-such-option
for bad in "$@"; do
  # shellcheck disable=SC2086
  IFS=: && set -- $bad && unset IFS
  expect 2 "$@"
done
rm -f /tmp/ius-check-cli.$$
[ "$failures" -eq 0 ]
