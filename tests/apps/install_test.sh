#!/usr/bin/env bash
# cmake --install <build> --component program --prefix P puts bin/airsusp, and only it,
# under P; the installed program runs the thesis' tests from any folder.
set -euo pipefail
build=$1 prefix=$2 version=$3
rm -rf "$prefix"
cmake --install "$build" --component program --prefix "$prefix" >/dev/null
installed=$(cd "$prefix" && find . -type f | sort)
[[ $installed == "./bin/airsusp" ]] || { echo "installed: $installed"; exit 1; }
[[ $("$prefix/bin/airsusp" --version) == "airsusp $version" ]]
cd "$(mktemp -d)"
"$prefix/bin/airsusp" reproduce --out res --no-figures | tail -n 1 |
  grep -qx "airsusp: every run ended as expected (12 of 12); report: res/index.html"
echo "installed and ran: $prefix/bin/airsusp"
