# Shared set-up of the CLI tests (sourced): a fresh work directory $1 to run in, $here for the
# test sources, $py for Debian's python, fail and fingerprint helpers.
set -euo pipefail
work="$1"
here="$(cd "$(dirname "${BASH_SOURCE[1]}")" && pwd)"
rm -rf "$work"
mkdir -p "$work"
cd "$work"
py=/usr/bin/python3
fail() { echo "FAIL: $*" >&2; exit 1; }
# Names, sizes, mtimes and content of every file in a directory: "nothing changed" checks.
# .shearjam.lock is left out: it names the last process that locked the directory, not a result.
fingerprint() { (cd "$1" && find . -type f ! -name .shearjam.lock -printf '%p %s %T@\n' | sort && cat ./* | md5sum); }
