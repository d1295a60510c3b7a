# Sourced by the test scripts: what a missing dependency does. Under CI (the environment
# variable CI set to anything but "", "0", "false" or "no"; GitHub Actions and GitLab set
# CI=true, and so does .ci/run) everything tools/deps.sh --test installs must be there: a missing one fails the test. Elsewhere the test says what is missing and
# leaves out the part that needs it.
fc_ci() {
  case "${CI:-}" in
  "" | 0 | false | False | FALSE | no) return 1 ;;
  *) return 0 ;;
  esac
}
# fc_missing WHAT: says WHAT is missing; returns 1 under CI (the caller fails), else 0.
fc_missing() {
  if fc_ci; then
    echo "FAIL: $1 is missing (required under CI=$CI)"
    return 1
  fi
  echo "$1 is missing: skipped (under CI this fails)"
  return 0
}
