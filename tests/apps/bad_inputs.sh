#!/usr/bin/env bash
# The bad inputs and faults of docs/reliability.md's table, run against the quick data set.
# Each row of bad_inputs.cases is `Id|exit status|text its message must hold|older tests
# that keep it too|command`; the command runs in a fresh folder where the fixture's files (below) are linked, with `evgrid` on
# PATH. A row that edits a fixture file copies it first (cp -rL), so rows stay independent.
#
#   bad_inputs.sh fixture DIR      builds the fixture in DIR/fixture (ctest: BadInputs.Fixture)
#   bad_inputs.sh check DIR ID     runs row ID, fails unless its status and text are as listed
#   bad_inputs.sh table DIR        runs every row and prints the docs table (markdown)
#
# EVG_BIN names the evgrid binary (default: build/release/bin/evgrid).
# Fixture: q/ (quick data set of scenes/hallway.scene, seed 1, no pictures), hallway.scene
# and assets/ (copies), m.evg (map of q), model.json (its sensor model), r.evr (stereo ranges
# of q's first view), c.json (a calibration file of q's reported rig), u8.evg (q's truth
# occupancy grid, uint8 cells).
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cases="$here/bad_inputs.cases"
evgrid="$(realpath "${EVG_BIN:-$root/build/release/bin/evgrid}")"

mode="${1:?usage: bad_inputs.sh fixture|check|table DIR [ID]}"
dir="${2:?usage: bad_inputs.sh fixture|check|table DIR [ID]}"
mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"
fixture="$dir/fixture"

build_fixture() {
  rm -rf "$fixture" && mkdir -p "$fixture" && cd "$fixture" || exit 1
  cp "$root/scenes/hallway.scene" . && cp -r "$root/scenes/assets" . || exit 1
  set -e
  "$evgrid" simulate hallway.scene --quick --no-pictures --seed 1 --out q >/dev/null
  "$evgrid" map q --out m.evg --save-model model.json >/dev/null
  "$evgrid" stereo q --views 0 --out r.evr >/dev/null
  cp q/truth/occupancy.evg u8.evg
  # A calibration file holding the data set's own reported rig (what `calibrate` writes,
  # without its minutes of matching).
  python3 - <<'EOF'
import json
rig = json.load(open("q/dataset.json"))["rig"]
json.dump({"format": "evgrid-calibration", "schema_version": 1, "dataset": "q",
           "method": "reported", "views": 0, "observations": 0, "rms_per_round_px": [],
           "rig": rig}, open("c.json", "w"), indent=1)
EOF
  set +e
}

# Runs one row in DIR/cases/ID; sets status and first (the first line of its output).
run_row() {
  local id="$1" command="$2" work="$dir/cases/$1"
  rm -rf "$work" && mkdir -p "$work" || exit 1
  for f in "$fixture"/*; do ln -s "$f" "$work/$(basename "$f")"; done
  local bindir
  bindir="$(mktemp -d)"
  ln -s "$evgrid" "$bindir/evgrid"
  (cd "$work" && PATH="$bindir:$PATH" bash -c "$command") >"$work.out" 2>&1
  status=$?
  rm -rf "$bindir"
  # The message: evgrid's error line, else the first line (progress lines come before it).
  first="$(grep -m1 'error' "$work.out" || grep -v '^\s*$' "$work.out" | head -1)"
  [ "${#first}" -le 200 ] || first="${first:0:200} (cut here)"
}

row_of() {  # ID -> the case line's fields in exit_want, text_want, command
  local line
  line="$(grep -E "^$1\|" "$cases")" || {
    echo "no row $1 in $cases" >&2
    exit 1
  }
  IFS='|' read -r _ exit_want text_want _ command <<<"$line"
}

case "$mode" in
  fixture) build_fixture ;;
  check)
    id="${3:?check needs a row id}"
    row_of "$id"
    run_row "$id" "$command"
    ok=1
    [ "$status" = "$exit_want" ] || ok=0
    grep -qF -- "$text_want" <<<"$first" || ok=0
    if [ "$ok" = 0 ]; then
      echo "row $id: \`$command\` exited $status (want $exit_want); output:"
      cat "$dir/cases/$id.out"
      echo "(want its message to hold: $text_want)"
      exit 1
    fi
    echo "row $id: exit $status: $first"
    ;;
  table)
    echo "| # | case | command | exit | first line of the message | test |"
    echo "|---|---|---|---|---|---|"
    n=0
    while IFS='|' read -r id exit_want text_want also command; do
      case "$id" in '' | '#'*) continue ;; esac
      n=$((n + 1))
      run_row "$id" "$command"
      mark=""
      [ "$status" = "$exit_want" ] || mark=" (want $exit_want)"
      first="${first//$dir\/cases\/$id\//}"  # paths as the command gave them
      first="${first//$fixture\//}"
      printf '| %d | %s | `%s` | %s%s | %s | BadInputs.%s%s |\n' "$n" "$id" "${command//|/\\|}" \
        "$status" "$mark" "${first//|/\\|}" "$id" "${also:+, $also}"
    done <"$cases"
    ;;
  *)
    echo "unknown mode $mode" >&2
    exit 2
    ;;
esac
