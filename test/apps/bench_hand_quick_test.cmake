# Runs `fcgrasp bench hand --quick` on ../shared/data (skipped, with a message, without it) and
# checks what it writes: the pooled figures of both variants, planned grasps tried on each
# object, and that every hand grasp it placed passed the checks made apart from the search
# (forward kinematics, joint limits, exact force closure, collisions with the mesh's vertices),
# and the same for one single view of each.
# SECONDS per object (test/CMakeLists.txt: 1, and 10 in the instrumented build, which runs the
# hand's code 25 to 37 times slower): how many grasps it places depends on them, so placements
# are not counted here; plan_hand_test (300 s limits) and hand_grasps_test (600 s) count them.
if(NOT IS_DIRECTORY ${DATA}/ycb)
  message(STATUS "SKIPPED: no shared data at ${DATA} (ycb/ missing)")
  return()
endif()
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${FCGRASP} bench hand --quick --verbose --seconds ${SECONDS} --data ${DATA}
                        --hand ${HAND} --json ${OUT}/hand.json --seed 7
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fcgrasp bench hand --quick: exit ${rc}\n${out}${err}")
endif()
message(STATUS "${out}")
# --verbose: under each object's row (2 objects, 2 variants) and each view, what the search did.
string(REGEX MATCHALL "\n    [^\n]*[0-9]+ palms" searches "${out}")
list(LENGTH searches searched)
if(searched LESS 4)
  message(FATAL_ERROR "bench hand --verbose gave ${searched} searches, expected at least 4")
endif()
# and for each view that gave contact grasps, the completion it took and its points' bounds.
if(NOT out MATCHES "points \\([0-9]+ not contacts\\); completion [a-z ]+, median bound: seen [0-9.]+ deg")
  message(FATAL_ERROR "bench hand --verbose names no view's completion and bounds:\n${out}")
endif()
# --only: the meshes whose names hold NAME; none is an error naming the folder.
execute_process(COMMAND ${FCGRASP} bench hand --only no_such_mesh --data ${DATA} --hand ${HAND}
                RESULT_VARIABLE only_rc OUTPUT_VARIABLE only_out ERROR_VARIABLE only_err)
if(NOT only_rc EQUAL 2 OR NOT only_err MATCHES "whose name holds 'no_such_mesh' \\(--only\\)")
  message(FATAL_ERROR "bench hand --only no_such_mesh: exit ${only_rc}\n${only_out}${only_err}")
endif()
file(READ ${OUT}/hand.json json)
foreach(path "pooled free objects" "pooled free placed" "pooled table objects"
        "pooled table failed_checks" "objects 0 tried" "checks_pass" "single_views views"
        "single_views with_contact_grasps" "single_views with_hand_grasp"
        "single_views true_mesh_collisions")
  separate_arguments(keys UNIX_COMMAND "${path}")
  string(JSON v GET "${json}" ${keys})
  if(v STREQUAL "")
    message(FATAL_ERROR "hand.json lacks ${path}")
  endif()
endforeach()
# --seed: the planner's seed, recorded with the figures.
string(JSON seed GET "${json}" seed)
if(NOT seed EQUAL 7)
  message(FATAL_ERROR "bench hand --seed 7 recorded seed ${seed}")
endif()
string(JSON objects GET "${json}" pooled free objects)
if(NOT objects EQUAL 2)
  message(FATAL_ERROR "bench hand --quick ran ${objects} objects, not 2")
endif()
string(JSON tried GET "${json}" objects 0 tried)
if(tried LESS 1)
  message(FATAL_ERROR "bench hand --quick tried no planned grasp on the first object")
endif()
string(JSON pass GET "${json}" checks_pass)
if(NOT pass)
  message(FATAL_ERROR "a hand grasp failed a check:\n${out}")
endif()
# Single views: one per object, every hand grasp placed on one passing the checks on its model.
string(JSON views GET "${json}" single_views views)
if(NOT views EQUAL 2)
  message(FATAL_ERROR "bench hand --quick rendered ${views} single views, not 2")
endif()
string(JSON view_failed GET "${json}" single_views failed_checks)
if(NOT view_failed EQUAL 0)
  message(FATAL_ERROR "${view_failed} hand grasps on single views failed a check:\n${out}")
endif()
