# Sourced by the tests/cli scripts that check everything and then report (not a test itself:
# only *.sh files are): a temporary directory removed on exit, fail (counts and goes on), and
# finish (the verdict and exit status).
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The Vulkan pipeline cache (docs/vulkan.md) goes to the test's own directory, never the user's;
# Mesa's own shader cache stays where it was, or every run would compile its shaders cold.
export MESA_SHADER_CACHE_DIR="${MESA_SHADER_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}}"
export XDG_CACHE_HOME="$tmp/cache"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
finish() {
  [ "$failures" -eq 0 ] && echo "$(basename "$0"): all checks passed"
  exit $((failures > 0))
}
