# Sourced by the build scripts: ccache (when installed) keys objects on paths relative to this
# checkout, so a fresh clone in another folder on the same machine (CI's) reuses what an earlier
# build compiled. Without ccache nothing changes; a fresh machine builds from scratch.
CCACHE_BASEDIR="$(pwd)"
CCACHE_NOHASHDIR=true  # -g1 debug info then names the first checkout's folder: harmless for CI
export CCACHE_BASEDIR CCACHE_NOHASHDIR
