#!/usr/bin/env bash
# Build compare.cc against an ldemfem build directory (default ../../build),
# with the compile flags and link line CMake uses for the core tests.
# Usage: build.sh [BUILD_DIR]  ->  BUILD_DIR/examples/compare
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:-$here/../../build}" && pwd)
cmake --build "$build" --target bridging_wave_test -j2 > /dev/null
python3 - "$here" "$build" <<'PY'
import json, re, subprocess, sys
here, build = sys.argv[1], sys.argv[2]
entry = next(e for e in json.load(open(build + '/compile_commands.json'))
             if e['file'].endswith('tests/core/bridging_wave_test.cc'))
subprocess.run(['mkdir', '-p', build + '/examples'], check=True)
obj = build + '/examples/compare.o'
cmd = entry['command'].replace(entry['file'], here + '/compare.cc')
cmd = re.sub(r' -o \S+', ' -o ' + obj, cmd)
subprocess.run(cmd, shell=True, check=True, cwd=entry['directory'])
link = open(build + '/tests/CMakeFiles/bridging_wave_test.dir/link.txt').read().strip()
link = re.sub(r'\S*bridging_wave_test\.cc\.o', obj, link)
link = link.replace('-o bridging_wave_test', '-o ' + build + '/examples/compare')
link = re.sub(r'\S*gtest\S*', '', link)
subprocess.run(link, shell=True, check=True, cwd=build + '/tests')
print(build + '/examples/compare')
PY
