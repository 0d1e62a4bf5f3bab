#!/usr/bin/env bash
# Fetches and unpacks the Event Camera Dataset sequences of the paper (Mueggler et al., IJRR 2017;
# CC BY-NC-SA 3.0: for non-commercial research, never commit them) into DATA_ROOT/<sequence>/ in
# the layout es reads (events.txt, imu.txt, groundtruth.txt, calib.txt, images/).
#   scripts/download-ecd.sh DATA_ROOT [SEQUENCE...]     (default: the ten sequences of sequences.yaml)
# Then: es-sweep paper DATA_ROOT    (or es-eval --paper DATA_ROOT)
set -euo pipefail
root=${1:?usage: scripts/download-ecd.sh DATA_ROOT [SEQUENCE...]}
shift
cd "$(dirname "$0")/.."
catalog=${ES_SEQUENCES_YAML:-sequences.yaml}
# name and url of each catalog sequence, from the "url:" lines under "sequences:".
mapfile -t urls < <(awk '/^sequences:/{s=1;next} /^[^ #]/{s=0} s && /^  [a-z0-9_]+:$/{n=$1; sub(":","",n)} s && /url:/{print n" "$2}' "${catalog}")
fetch() {
  if command -v curl >/dev/null; then curl -fL --retry 3 -o "$2" "$1"; else wget -O "$2" "$1"; fi
}
mkdir -p "${root}"
for line in "${urls[@]}"; do
  name=${line%% *}
  url=${line#* }
  if [[ $# -gt 0 && ! " $* " =~ " ${name} " ]]; then continue; fi
  if [[ -f "${root}/${name}/events.txt" && -f "${root}/${name}/groundtruth.txt" ]]; then
    echo "download-ecd: ${name} already there"
    continue
  fi
  echo "download-ecd: ${name} <- ${url}"
  tmp="${root}/.${name}.zip.part"
  fetch "${url}" "${tmp}"
  mkdir -p "${root}/${name}.tmp"
  unzip -q -o "${tmp}" -d "${root}/${name}.tmp"
  rm -f "${tmp}"
  rm -rf "${root:?}/${name}"
  mv "${root}/${name}.tmp" "${root}/${name}"  # whole or absent: an interrupted download is redone
done
echo "download-ecd: done; run: es-sweep paper ${root}"
