# Sourced by the scripts that write dated reports (scripts/report.sh, scripts/acceptance.sh), from
# the repository root, before they parse their arguments: --help from the script's header comment,
# errors that exit 2, and what a report's header needs from the start of the run (the machine's
# load then, and the command line as typed).
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
die() { echo "$(basename "$0"): $*" >&2; exit 2; }
loadavg=$(cat /proc/loadavg)
invocation="scripts/$(basename "$0")${*:+ $*}"
