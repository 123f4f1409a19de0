# expect_bad.sh: sourced by the viz tests of scripts. Needs $script (the script under
# test) and fail() from the sourcing test.
# expect_bad MESSAGE ARGS...: "$script" ARGS exits 2 with MESSAGE on stderr.
expect_bad() {
  local msg=$1; shift
  local err rc=0
  err=$("$script" "$@" 2>&1 >/dev/null) || rc=$?
  [ "$rc" -eq 2 ] || fail "'$*' exited $rc, not 2 ($err)"
  grep -qF -- "$msg" <<<"$err" || fail "'$*' said '$err', not '$msg'"
}
