# Sourced by build.sh and test.sh: configures a build tree the same way for both.
# kickscope_configure DIR [CMAKE_ARGS...] uses Ninja where it is installed (a tree first configured with another
# generator keeps it) and ccache as the compiler launcher where it is installed (KICKSCOPE_CCACHE=0 turns it off).
# The ccache settings make a second clean clone hit the cache of the first: paths under the checkout are hashed
# relative to it (base_dir), so a clone in another folder compiles to the same objects.

kickscope_configure() {
  local dir="$1"
  shift
  local args=(-S . -B "$dir" -DCMAKE_BUILD_TYPE="${KICKSCOPE_BUILD_TYPE:-RelWithDebInfo}")
  if [ ! -f "$dir/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then
    args+=(-G Ninja)
  fi
  if [ "${KICKSCOPE_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
    # hash_dir off: the debug information's build folder is not part of the key, so an object made in another
    # clone is reused (a debugger then looks for its sources relative to that clone's build folder).
    local launcher="env;CCACHE_BASEDIR=$PWD;CCACHE_NOHASHDIR=1;ccache"
    args+=("-DCMAKE_C_COMPILER_LAUNCHER=$launcher" "-DCMAKE_CXX_COMPILER_LAUNCHER=$launcher")
  else
    args+=(-UCMAKE_C_COMPILER_LAUNCHER -UCMAKE_CXX_COMPILER_LAUNCHER)
  fi
  cmake "${args[@]}" "$@" >/dev/null
}
