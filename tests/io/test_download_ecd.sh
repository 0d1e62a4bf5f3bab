#!/usr/bin/env bash
# scripts/download-ecd.sh offline, against a local file:// "server": arguments, the size and
# checksum checks, resuming a partial download, and both forms. Exit 0 when every check holds.
set -uo pipefail
script="$1/scripts/download-ecd.sh"
work=$(mktemp -d)
trap 'rm -rf "${work}"' EXIT
src="${work}/src"
mkdir -p "${src}"
head -c 300000 /dev/urandom > "${src}/poster_6dof.zip"
head -c 5000 /dev/urandom > "${src}/boxes_6dof.bag"
fails=0
check() {  # check WHAT EXPECTED_RC COMMAND...
  local what=$1 want=$2
  shift 2
  "$@" > "${work}/out" 2>&1
  local rc=$?
  if [[ ${rc} -ne ${want} ]]; then
    echo "FAIL ${what}: exit ${rc}, expected ${want}"; cat "${work}/out"; fails=$((fails + 1))
  else
    echo "ok   ${what}"
  fi
}
same() {  # same WHAT FILE_A FILE_B
  if cmp -s "$2" "$3"; then echo "ok   $1"; else echo "FAIL $1: $2 and $3 differ"; fails=$((fails + 1)); fi
}
dl="${work}/data"
base="file://${src}"
check "no arguments" 2 "${script}"
check "unknown option" 2 "${script}" --nope "${dl}"
check "bad form" 2 "${script}" --form tar "${dl}"
check "unknown sequence" 2 "${script}" --url-base "${base}" "${dl}" no_such_sequence
check "--unpack with a bag" 2 "${script}" --form bag --unpack "${dl}" poster_6dof
check "zip" 0 "${script}" --url-base "${base}" "${dl}" poster_6dof
same "zip bytes" "${src}/poster_6dof.zip" "${dl}/poster_6dof.zip"
check "bag" 0 "${script}" --form bag --url-base "${base}" "${dl}" boxes_6dof
same "bag bytes" "${src}/boxes_6dof.bag" "${dl}/boxes_6dof.bag"
rm "${dl}/poster_6dof.zip"
head -c 123456 "${src}/poster_6dof.zip" > "${dl}/.poster_6dof.zip.part"
check "resume" 0 "${script}" --url-base "${base}" "${dl}" poster_6dof
same "resumed bytes" "${src}/poster_6dof.zip" "${dl}/poster_6dof.zip"
echo "$(sha256sum "${src}/poster_6dof.zip" | cut -d' ' -f1)  poster_6dof.zip" > "${work}/good"
echo "$(printf '0%.0s' {1..64})  poster_6dof.zip" > "${work}/bad"
check "checksum of a file in place" 0 "${script}" --url-base "${base}" --checksums "${work}/good" "${dl}" poster_6dof
check "wrong checksum of a file in place" 1 "${script}" --url-base "${base}" --checksums "${work}/bad" "${dl}" poster_6dof
rm "${dl}/poster_6dof.zip"
check "wrong checksum of a download" 1 "${script}" --url-base "${base}" --checksums "${work}/bad" "${dl}" poster_6dof
if [[ -e "${dl}/poster_6dof.zip" || -e "${dl}/.poster_6dof.zip.part" ]]; then
  echo "FAIL a download with a wrong checksum was kept"; fails=$((fails + 1))
fi
cp "${work}/good" "${dl}/SHA256SUMS"
check "SHA256SUMS in the data root" 0 "${script}" --url-base "${base}" "${dl}" poster_6dof
head -c 1000 "${src}/poster_6dof.zip" > "${dl}/poster_6dof.zip"
check "a short file in place" 1 "${script}" --url-base "${base}" "${dl}" poster_6dof
check "missing on the server" 1 "${script}" --url-base "${base}" "${dl}" shapes_6dof
exit $((fails > 0))
