#!/usr/bin/env bash
# `cmake --install BUILD --prefix P` into a temporary prefix, then es-info, es-sim, es-vio and
# es-sweep run from P with the source tree and the build tree covered by empty directories (a
# private mount namespace: `unshare --mount` as root, else a user namespace), so that any path into
# them a tool still carried would fail. Also: no installed binary contains either path (strings),
# the prefix still works after it is moved, and a wrong $ES_DATA_DIR is an error naming it.
#   tests/install/test_install.sh BUILD_DIR SOURCE_DIR
# Exit 77 (a skip) on a machine that allows no mount namespace, after the checks that need none.
set -euo pipefail
build=$(cd "$1" && pwd -P)
source=$(cd "$2" && pwd -P)
base=${TMPDIR:-/tmp}
case "$(cd "${base}" && pwd -P)/" in "${source}/"* | "${build}/"*) base=/tmp ;; esac
work=$(mktemp -d "${base}/es-install-test.XXXXXX")
trap 'rm -rf "${work}"' EXIT
prefix=${work}/prefix

cmake --install "${build}" --prefix "${prefix}" >"${work}/install.log"
for entry in bin/es-info bin/es-sim bin/es-vio bin/es-sweep share/es/sequences.yaml share/es/configs/sim \
             share/es/python/plot_trajectory.py share/es/python/plot_heatmaps.py; do
  [[ -e ${prefix}/${entry} ]] || { echo "FAIL: the install has no ${entry}"; cat "${work}/install.log"; exit 1; }
done
[[ ! -e ${prefix}/share/es/shared ]] || { echo "FAIL: the install carries share/es/shared"; exit 1; }
found=$(for exe in "${prefix}"/bin/*; do strings -a "${exe}" | grep -F -e "${source}" -e "${build}" | sed "s|^|${exe##*/}: |"; done || true)
[[ -z ${found} ]] || { echo "FAIL: installed binaries name the source or build tree:"; echo "${found}" | head; exit 1; }
echo "install: $(ls "${prefix}/bin" | wc -l) executables in ${prefix}/bin, none names ${source} or ${build}"

# What runs with the trees out of reach; a file of its own, since this one lies in the source tree.
cat >"${work}/from_prefix.sh" <<'INNER'
set -euo pipefail
prefix=$1 work=$2 source=$3
[[ ! -e ${source}/sequences.yaml ]] || { echo "FAIL: the source tree is still reachable"; exit 1; }
unset ES_DATA_DIR ES_SEQUENCES_YAML ES_SHARED_DIR ES_BIN_DIR
export PATH=${prefix}/bin:/usr/bin:/bin ES_CACHE_DIR=${work}/cache HOME=${work}
cd "${work}"
run() { echo "+ $*"; "$@" >"${work}/step.log" 2>&1 || { echo "FAIL (exit $?): $*"; cat "${work}/step.log"; exit 1; }; }

run es-sim --config "${prefix}/share/es/configs/sim/poster_6dof_analytic.yaml" --duration 4 --out twins/poster_6dof
run es-info twins/poster_6dof
grep -q "events" "${work}/step.log" || { echo "FAIL: es-info printed no events"; cat "${work}/step.log"; exit 1; }
run es-vio twins/poster_6dof --duration 4 --out vio.txt
[[ -s vio.txt ]] || { echo "FAIL: es-vio wrote no trajectory"; exit 1; }
echo "  es-vio: $(wc -l <vio.txt) poses"
run es-sweep "${prefix}/share/es/configs/sweeps/small.yaml" --out sweep --runner fake -j 2
rows=$(($(wc -l <sweep/results.csv) - 1))
[[ ${rows} -eq 12 ]] || { echo "FAIL: results.csv has ${rows} runs, expected 12"; exit 1; }
heatmaps=$(find sweep -name '*.png' | wc -l)
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  [[ ${heatmaps} -gt 0 ]] || { echo "FAIL: no heatmap drawn by the installed python/plot_heatmaps.py"; cat "${work}/step.log"; exit 1; }
fi
echo "  es-sweep: ${rows} runs, ${heatmaps} figures"

# The prefix moved elsewhere still finds its data; a wrong ES_DATA_DIR is an error naming it.
mv "${prefix}" "${work}/moved"
run "${work}/moved/bin/es-info" twins/poster_6dof
set +e
ES_DATA_DIR=${work}/nowhere "${work}/moved/bin/es-info" twins/poster_6dof >"${work}/step.log" 2>&1
status=$?
set -e
if [[ ${status} -ne 2 ]] || ! grep -q "${work}/nowhere" "${work}/step.log"; then
  echo "FAIL: ES_DATA_DIR naming nothing gave exit ${status}:"; cat "${work}/step.log"; exit 1
fi
echo "from the prefix, with the source tree out of reach: es-sim, es-info, es-vio, es-sweep passed"
INNER

# Empty directories mounted over both trees (the build tree may lie inside the source tree).
cover="mount --bind '${work}/empty' '${source}'"
case "${build}/" in "${source}/"*) ;; *) cover+=" && mount --bind '${work}/empty' '${build}'" ;; esac
mkdir -p "${work}/empty"
inner="${cover} && exec bash '${work}/from_prefix.sh' '${prefix}' '${work}' '${source}'"
if unshare --mount --propagation private true 2>/dev/null; then
  echo "the source and build trees covered in a private mount namespace (unshare --mount)"
  unshare --mount --propagation private bash -c "${inner}"
elif unshare --user --map-root-user --mount true 2>/dev/null; then
  echo "the source and build trees covered in a user and mount namespace (unshare --user --mount)"
  unshare --user --map-root-user --mount bash -c "${inner}"
else
  echo "no mount namespace here (unshare --mount and --user both refused): running from the prefix with the"
  echo "source tree in place, which proves less"
  bash "${work}/from_prefix.sh" "${prefix}" "${work}" /nonexistent
  exit 77
fi
