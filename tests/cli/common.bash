# Sourced by the fail-fast tests/cli scripts (not a test itself: only *.sh files are): a
# temporary directory removed on exit, fail, and expect_exit.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The Vulkan pipeline cache (docs/vulkan.md) goes to the test's own directory, never the user's;
# Mesa's own shader cache stays where it was, or every run would compile its shaders cold.
export MESA_SHADER_CACHE_DIR="${MESA_SHADER_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}}"
export XDG_CACHE_HOME="$tmp/cache"
fail() { echo "FAIL: $*" >&2; exit 1; }

# Runs the command, expecting exit code $1 and stderr containing $2.
expect_exit() {
  local want=$1 pattern=$2; shift 2
  local rc=0
  "$@" 2>"$tmp/err" >/dev/null || rc=$?
  [ "$rc" -eq "$want" ] || fail "$* exited $rc, expected $want: $(cat "$tmp/err")"
  grep -q -- "$pattern" "$tmp/err" || fail "$*: stderr lacks '$pattern': $(cat "$tmp/err")"
}
