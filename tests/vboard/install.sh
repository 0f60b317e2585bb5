#!/bin/bash
# Installs the host packages of the virtual board (tests/vboard/packages.txt), as root.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exec bash "$here/../../scripts/install-deps.sh" "$here/packages.txt"
