#!/bin/bash
# Imports the foreign inputs of tests/nets/ with the product's netconvert options, generates the netgenerate test
# nets, and checks that each has a route a test drive can use (check_nets.py; tests/nets/README.md).
#
#   tests/nets/build_nets.sh [OUT_DIR]        # default build/nets; the nets, netconvert's messages, the routes
#
# Exits non-zero when an import fails or a net has no qualifying route.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
OUT="${1:-build/nets}"
mkdir -p "$OUT"
# without SUMO_HOME netconvert cannot load its built-in OSM/OpenDRIVE type maps and quits
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
PY=/usr/bin/python3

OSM_OPTIONS=(--geometry.remove --ramps.guess --junctions.join
             --tls.guess-signals --tls.discard-simple --tls.join --roundabouts.guess --remove-edges.isolated
             --keep-edges.by-vclass passenger --no-turnarounds true)
XODR_OPTIONS=(--offset.disable-normalization true --no-turnarounds true --junctions.corner-detail 5
              --opendrive.import-all-lanes false)
GEN_OPTIONS=(--tls.guess true --no-turnarounds true --offset.disable-normalization true)

run() {  # name, command...: the command's messages go to OUT/name.log and are shown
  local name=$1
  shift
  echo "== $name: $*"
  "$@" > "$OUT/$name.log" 2>&1 || { cat "$OUT/$name.log"; return 1; }
  grep -v '^Success.$' "$OUT/$name.log" || true
}

run small_town netconvert --osm-files "$HERE/small_town.osm" --output-file "$OUT/small_town.net.xml" "${OSM_OPTIONS[@]}"
run motorway netconvert --osm-files "$HERE/motorway.osm" --output-file "$OUT/motorway.net.xml" "${OSM_OPTIONS[@]}"
run small_roads netconvert --opendrive-files "$HERE/small_roads.xodr" --output-file "$OUT/small_roads.net.xml" \
  "${XODR_OPTIONS[@]}"
run grid netgenerate --grid --grid.number 5 --grid.length 200 --default.lanenumber 2 "${GEN_OPTIONS[@]}" \
  -o "$OUT/grid.net.xml"
run spider netgenerate --spider --spider.arm-number 6 --spider.circle-number 4 --spider.space-radius 150 \
  --spider.omit-center --default.lanenumber 1 "${GEN_OPTIONS[@]}" -o "$OUT/spider.net.xml"
for seed in 1 2; do
  run random_$seed netgenerate --rand --rand.iterations 200 --seed $seed --default.lanenumber 1 "${GEN_OPTIONS[@]}" \
    -o "$OUT/random_$seed.net.xml"
done

status=0
check() {  # net, check_nets.py options...
  local net=$1
  shift
  $PY "$HERE/check_nets.py" "$OUT/$net.net.xml" --keep "$OUT/$net.route" "$@" || status=1
}
check small_town --min-length 1200
check motorway --min-length 2000 --min-turns 0 --from-type highway.secondary --via-edge 1003 --to-type highway.motorway
check small_roads
for net in grid spider random_1 random_2; do
  check $net
done
exit $status
