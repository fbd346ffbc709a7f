#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then, against that tree only: find_package +
# maggi_add_model in examples/downstream (configured, built, run: it checks the free sleigh
# against its closed form), the header regenerated when the scene changes and not otherwise,
# the installed CLI's --version, `simulate` from the installed tree, and the pkg-config file.
set -u
build=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
prefix=$tmp/prefix

cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1 || fail "install failed: $(cat "$tmp/install.log")"
cli=$prefix/bin/maggi-gen
[ -x "$cli" ] || fail "no bin/maggi-gen installed"
cfg=$(find "$prefix" -name maggi-genConfig.cmake) ; [ -n "$cfg" ] || fail "no maggi-genConfig.cmake installed"
[ -n "$(find "$prefix" -name maggi-genConfigVersion.cmake)" ] || fail "no version file installed"
version=$("$cli" --version) || fail "--version failed"
echo "installed: $version"
[[ $version =~ ^maggi-gen\ [0-9]+\.[0-9]+\.[0-9]+$ ]] || fail "--version prints '$version'"

# the downstream project, with copies of the model library's sled and its free scene (the same
# layout: the scene's model: is relative), so that the test can change the scene
mkdir -p "$tmp/m/scenes"
cp "$prefix/share/maggi-gen/models/sled.yaml" "$tmp/m/"
cp "$prefix/share/maggi-gen/models/scenes/sled_free.yaml" "$tmp/m/scenes/"
cmake -S "$src/examples/downstream" -B "$tmp/ds" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$prefix" -DSLEIGH_MODEL="$tmp/m/sled.yaml" -DSLEIGH_SCENE="$tmp/m/scenes/sled_free.yaml" \
      >"$tmp/configure.log" 2>&1 || fail "configuring examples/downstream failed: $(cat "$tmp/configure.log")"
grep -q "maggi-gen_DIR:PATH=$prefix" "$tmp/ds/CMakeCache.txt" || fail "find_package did not use the installed tree"
cmake --build "$tmp/ds" >"$tmp/build.log" 2>&1 || fail "building examples/downstream failed: $(cat "$tmp/build.log")"
grep -q "maggi-gen: generating" "$tmp/build.log" || fail "the header was not generated at build time"
header=$tmp/ds/maggi-gen/sleigh_model/free_sled.hpp
grep -q "^namespace free_sled {" "$header" || fail "the generated header lacks namespace free_sled"
"$tmp/ds/free_sleigh" >"$tmp/run.log" 2>&1 || fail "free_sleigh failed: $(cat "$tmp/run.log")"
cat "$tmp/run.log"
grep -qx OK "$tmp/run.log" || fail "free_sleigh did not report OK"

# nothing changed: nothing is regenerated; the scene changed: the header is, and the program rebuilt
cmake --build "$tmp/ds" >"$tmp/rebuild.log" 2>&1 || fail "no-op rebuild failed"
grep -q "maggi-gen: generating" "$tmp/rebuild.log" && fail "the header was regenerated with nothing changed"
sed -i 's/^effects: \[\]/effects: [push]/' "$tmp/m/scenes/sled_free.yaml"
cmake --build "$tmp/ds" >"$tmp/rebuild.log" 2>&1 || fail "rebuild after the scene changed failed: $(cat "$tmp/rebuild.log")"
grep -q "maggi-gen: generating" "$tmp/rebuild.log" || fail "the header was not regenerated after the scene changed"
grep -q "effects enabled: push" "$header" || fail "the regenerated header does not follow the scene"
grep -q "Linking CXX executable free_sleigh" "$tmp/rebuild.log" || fail "free_sleigh was not rebuilt"

# simulate from the installed tree (it compiles the emitted header with c++ at run time)
MAGGI_CACHE_DIR=$tmp/cache "$cli" simulate "$prefix/share/maggi-gen/models/scenes/sled_free.yaml" -o "$tmp/free.csv" \
    >"$tmp/sim.log" 2>&1 || fail "simulate from the installed tree failed: $(cat "$tmp/sim.log")"
grep -q "^t,x,y,phi,v,w" "$tmp/free.csv" || fail "simulate wrote no CSV"

# pkg-config locates the executable and the models (relocatable: from the .pc file's folder)
if command -v pkg-config >/dev/null; then
  pc=$(dirname "$(find "$prefix" -name maggi-gen.pc)")
  exe=$(PKG_CONFIG_PATH=$pc pkg-config --variable=maggi_gen maggi-gen) || fail "pkg-config cannot read maggi-gen.pc"
  [ "$(realpath "$exe")" = "$(realpath "$cli")" ] || fail "pkg-config's maggi_gen is $exe, not $cli"
  [ -f "$(PKG_CONFIG_PATH=$pc pkg-config --variable=modelsdir maggi-gen)/sled.yaml" ] || fail "pkg-config's modelsdir has no sled.yaml"
  [ "$(PKG_CONFIG_PATH=$pc pkg-config --modversion maggi-gen)" = "${version#maggi-gen }" ] || fail "pkg-config version differs"
fi
echo "install + downstream: all checks passed"
