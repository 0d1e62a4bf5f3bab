#!/usr/bin/env bash
# Fetches the Event Camera Dataset sequences of the paper (Mueggler et al., IJRR 2017; CC BY-NC-SA
# 3.0: for non-commercial research, never commit them) into DATA_ROOT, in either of the forms the
# ECD publishes: DATA_ROOT/<sequence>.zip (the text layout; es reads it in place) or
# DATA_ROOT/<sequence>.bag (ROS 1). Every es tool takes either, or the unpacked directory.
#
#   scripts/download-ecd.sh [options] DATA_ROOT [SEQUENCE...]   (default: every sequence of sequences.yaml)
#     --form zip|bag     which form (default zip)
#     --unpack           zip only: unpack into DATA_ROOT/<sequence>/ and remove the zip
#     --checksums FILE   "SHA256  NAME" lines (sha256sum's format); a listed file must match
#                        (default: DATA_ROOT/SHA256SUMS when it exists)
#     --url-base URL     fetch NAME.zip / NAME.bag from URL/ instead of the catalog's host
#                        (a mirror, or file:///dir for a local copy)
#
# A download goes to DATA_ROOT/.NAME.part and is resumed there when interrupted (curl -C -, wget
# -c). It becomes DATA_ROOT/NAME only once its size matches the server's Content-Length and, when
# a checksum is listed, its SHA-256 matches. A file already in place is checked the same way and
# kept. Exit 0 when everything asked for is in place, 1 when a download or a check failed, 2 for
# bad arguments or an unknown sequence.
# Then: es-eval --paper DATA_ROOT   (or es-sweep with data_root: DATA_ROOT)
set -euo pipefail

usage() {
  sed -n '7,13p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

form=zip
unpack=0
checksums=""
url_base=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --form) [[ $# -ge 2 ]] || usage; form=$2; shift 2 ;;
    --unpack) unpack=1; shift ;;
    --checksums) [[ $# -ge 2 ]] || usage; checksums=$2; shift 2 ;;
    --url-base) [[ $# -ge 2 ]] || usage; url_base=${2%/}; shift 2 ;;
    -h|--help) usage ;;
    --) shift; break ;;
    -*) echo "download-ecd: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
[[ $# -ge 1 ]] || usage
root=$1
shift
case "${form}" in zip|bag) ;; *) echo "download-ecd: --form expects zip or bag, got '${form}'" >&2; exit 2 ;; esac
if [[ ${unpack} -eq 1 && "${form}" != zip ]]; then echo "download-ecd: --unpack applies to --form zip only" >&2; exit 2; fi
if [[ -n "${checksums}" && ! -f "${checksums}" ]]; then echo "download-ecd: no checksum file ${checksums}" >&2; exit 2; fi

repo="$(cd "$(dirname "$0")/.." && pwd)"
catalog=${ES_SEQUENCES_YAML:-${repo}/sequences.yaml}
# name and url of each catalog sequence, from the "url:" lines under "sequences:".
mapfile -t urls < <(awk '/^sequences:/{s=1;next} /^[^ #]/{s=0} s && /^  [a-z0-9_]+:$/{n=$1; sub(":","",n)} s && /url:/{print n" "$2}' "${catalog}")
known=" "
for line in "${urls[@]}"; do known+="${line%% *} "; done
for name in "$@"; do
  if [[ "${known}" != *" ${name} "* ]]; then
    echo "download-ecd: unknown sequence '${name}' (sequences.yaml has:${known% })" >&2
    exit 2
  fi
done

mkdir -p "${root}"
if [[ -z "${checksums}" && -f "${root}/SHA256SUMS" ]]; then checksums="${root}/SHA256SUMS"; fi

# The size the server announces for URL (the last Content-Length after redirects), or empty.
remote_size() {
  if command -v curl >/dev/null; then
    curl -sfIL "$1" 2>/dev/null | tr -d '\r' | awk 'tolower($1)=="content-length:"{n=$2} END{print n}'
  else
    wget --spider -S "$1" 2>&1 | tr -d '\r' | awk 'tolower($1)=="content-length:"{n=$2} END{print n}'
  fi
}

# Fetches URL into FILE, resuming what FILE already holds.
fetch() {
  if command -v curl >/dev/null; then
    curl -fL --retry 3 -C - -o "$2" "$1"
  else
    wget -c -O "$2" "$1"
  fi
}

# The listed SHA-256 of NAME, or empty.
listed_sha256() {
  [[ -n "${checksums}" ]] || return 0
  awk -v n="$1" '{f=$2; sub(/^\*/, "", f)} f==n {print tolower($1); exit}' "${checksums}"
}

# Checks FILE (named NAME) against SIZE (may be empty) and the listed checksum; prints why not.
verify() {
  local file=$1 name=$2 size=$3 actual want
  actual=$(stat -c %s "${file}")
  if [[ -n "${size}" && "${actual}" != "${size}" ]]; then
    echo "size ${actual} bytes, expected ${size}"
    return 1
  fi
  want=$(listed_sha256 "${name}")
  if [[ -n "${want}" ]]; then
    actual=$(sha256sum "${file}" | awk '{print $1}')
    if [[ "${actual}" != "${want}" ]]; then
      echo "sha256 ${actual}, expected ${want}"
      return 1
    fi
  fi
  return 0
}

failed=0
for line in "${urls[@]}"; do
  name=${line%% *}
  url=${line#* }
  if [[ $# -gt 0 && " $* " != *" ${name} "* ]]; then continue; fi
  file="${name}.${form}"
  if [[ -n "${url_base}" ]]; then
    url="${url_base}/${file}"
  else
    url="${url%.zip}.${form}"   # the ECD serves NAME.zip and NAME.bag side by side
  fi
  if [[ ${unpack} -eq 1 && -f "${root}/${name}/events.txt" && -f "${root}/${name}/groundtruth.txt" ]]; then
    echo "download-ecd: ${name}/ already unpacked"
    continue
  fi
  size=$(remote_size "${url}" || true)
  if [[ -f "${root}/${file}" ]]; then
    if why=$(verify "${root}/${file}" "${file}" "${size}"); then
      echo "download-ecd: ${file} already there"
    else
      echo "download-ecd: ${root}/${file}: ${why}; remove it to fetch it again" >&2
      failed=1
      continue
    fi
  else
    part="${root}/.${file}.part"
    if [[ -f "${part}" && -n "${size}" && $(stat -c %s "${part}") -gt ${size} ]]; then
      rm -f "${part}"  # longer than the file: not a prefix of it
    fi
    echo "download-ecd: ${file} <- ${url}${size:+ (${size} bytes)}"
    if [[ -f "${part}" && -n "${size}" && $(stat -c %s "${part}") -eq ${size} ]]; then
      :  # fetched whole before, not yet checked: a resume would ask for bytes past the end
    elif ! fetch "${url}" "${part}"; then
      echo "download-ecd: ${file}: download failed; run again to resume" >&2
      failed=1
      continue
    fi
    if ! why=$(verify "${part}" "${file}" "${size}"); then
      echo "download-ecd: ${file}: ${why}; the partial file ${part} is removed" >&2
      rm -f "${part}"
      failed=1
      continue
    fi
    mv "${part}" "${root}/${file}"  # whole or absent
  fi
  if [[ ${unpack} -eq 1 ]]; then
    rm -rf "${root:?}/${name}.tmp"
    mkdir -p "${root}/${name}.tmp"
    unzip -q -o "${root}/${file}" -d "${root}/${name}.tmp"
    rm -rf "${root:?}/${name}"
    mv "${root}/${name}.tmp" "${root}/${name}"
    rm -f "${root}/${file}"
  fi
done
if [[ ${failed} -ne 0 ]]; then
  echo "download-ecd: some sequences are missing or failed their checks" >&2
  exit 1
fi
echo "download-ecd: done; run: es-eval --paper ${root}"
