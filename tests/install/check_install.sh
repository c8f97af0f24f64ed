#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, builds tests/install/consumer against it with
# find_package(g2t COMPONENTS io refine), checks that the runtime-only consumer links no factory, io or
# refine dependency (Ipopt, TBB, yaml-cpp, SuiteSparse), that only the public headers are installed, and runs
# the consumers on the tests' synthetic library: a scenario with an offset 0.1 m ROS map (written here) must give the status, cost
# and primitive count that the build tree's lattice-plan prints for it, and two threads sharing one
# context must both find the same plan; the refine consumer, from an off-lattice start to an off-grid
# goal, must print the refinement status and costs of lattice-plan's refinement line.
#   check_install.sh BUILD_DIR SOURCE_DIR WRITE_LIBRARY LATTICE_PLAN
set -euo pipefail
build_dir="$1"; src_dir="$2"; write_library="$3"; lattice_plan="$4"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "check_install: $*" >&2; exit 1; }
cmake --install "$build_dir" --prefix "$work/prefix" > /dev/null
cmake -S "$src_dir/tests/install/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" > /dev/null
cmake --build "$work/build" > /dev/null
if ldd "$work/build/consumer" | grep -Ei 'ipopt|tbb|yaml|mumps|libldl|libamd\.|suitesparse'; then fail "the runtime pulled in a factory, io or refine dependency"; fi
grep -Eiq 'ipopt|tbb|yaml' "$work/prefix/lib/cmake/g2t/g2tTargets.cmake" && fail "exported runtime targets mention factory or io dependencies"
# The installed runtime headers are the public API only.
installed="$(cd "$work/prefix/include/g2t/runtime" && ls | sort | xargs)"
expected="lattice_state.hpp library_loader.hpp library_validation.hpp occupancy_grid.hpp path.hpp plan_status.hpp planner.hpp planner_options.hpp vehicle_state.hpp"
[ "$installed" = "$expected" ] || fail "installed runtime headers: $installed (expected: $expected)"

# A scenario on a 36 m x 20 m map of 0.1 m cells, origin off the lattice, with a wall the rig must pass.
"$write_library" "$work/lib.h5"
awk 'BEGIN { w = 360; h = 200; print "P2"; print w, h; print 255;
  for (r = 0; r < h; ++r) { line = "";
    for (c = 0; c < w; ++c) { y = (h - 1 - r + 0.5) * 0.1; x = (c + 0.5) * 0.1;
      wall = (x > 14.5 && x < 15.5 && (y < 7 || y > 13)); line = line (wall ? "0" : "254") (c + 1 < w ? " " : ""); }
    print line } }' > "$work/map.pgm"
printf 'image: map.pgm\nresolution: 0.1\norigin: [0.03, -0.04, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n' > "$work/map.yaml"
printf 'name: wall_gap\nmap: map.yaml\nstart: {x: 4.0, y: 10.0, heading: 0, steering: 0}\ngoal: {x: 22.0, y: 10.0, heading: 0, steering: 0}\n' \
  > "$work/wall_gap.scenario.yaml"
reference="$("$lattice_plan" --no-refine --library "$work/lib.h5" "$work/wall_gap.scenario.yaml")" || fail "lattice-plan failed: $reference"
reference="$(head -n 1 <<<"$reference")"  # the summary line (a refinement line follows it)
got="$("$work/build/consumer_io" "$work/lib.h5" "$work/wall_gap.scenario.yaml")" || fail "consumer_io failed: $got"
want="$(sed -E 's/.*status ([a-z_]+), cost ([0-9.]+),.* primitives ([0-9]+),.*/status \1 cost \2 primitives \3/' <<<"$reference")"
[ "$got" = "$want" ] || fail "consumer_io printed '$got', lattice-plan '$want'"
case "$got" in "status found "*) ;; *) fail "no plan found: $got" ;; esac

threads="$("$work/build/consumer" "$work/lib.h5" 4 10 22 10)" || fail "consumer failed: $threads"
[ "$(wc -l <<<"$threads")" = 2 ] && [ "$(sort -u <<<"$threads" | wc -l)" = 1 ] || fail "threads differ: $threads"
case "$threads" in "status found cost "*) ;; *) fail "consumer found no plan: $threads" ;; esac

# The refine component: an off-lattice start and an off-grid goal, refined as lattice-plan refines them.
printf 'name: wall_gap_off\nmap: map.yaml\nstart: {x: 4.13, y: 9.88, heading: 0.05, steering: 0}\ngoal: {x: 22.07, y: 10.06, heading: -0.03, steering: 0}\n' \
  > "$work/wall_gap_off.scenario.yaml"
refined_ref="$("$lattice_plan" --refine-max-time 1e9 --library "$work/lib.h5" "$work/wall_gap_off.scenario.yaml")" || fail "lattice-plan failed: $refined_ref"
refined_ref="$(grep -m1 '^  refinement' <<<"$refined_ref")" || fail "lattice-plan printed no refinement line"
refined="$("$work/build/consumer_refine" "$work/lib.h5" "$work/wall_gap_off.scenario.yaml")" || fail "consumer_refine failed: $refined"
want_refined="$(sed -E 's/^  refinement ([a-z]+):.* cost ([0-9.]+) -> ([0-9.]+),.*/refinement \1 cost \2 -> \3/' <<<"$refined_ref")"
got_refined="$(sed -E 's/^status found (refinement [a-z]+ cost [0-9.]+ -> [0-9.]+) .*/\1/' <<<"$refined")"
[ "$got_refined" = "$want_refined" ] || fail "consumer_refine printed '$refined', lattice-plan '$refined_ref'"
case "$got_refined" in "refinement refined "*) ;; *) fail "the refine consumer did not refine: $refined" ;; esac
echo "consumers built against the installed package: $got; two threads: $(head -1 <<<"$threads"); refine: $got_refined"
