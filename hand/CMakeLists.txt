# fcgrasp::hand: a hand from its URDF (urdfdom) as one KDL chain per fingertip, placed on contacts,
# its collisions by FCL. Depends on core; core and pcl_frontend never include it.
find_package(urdfdom REQUIRED CONFIG)
find_package(orocos_kdl REQUIRED CONFIG)
find_package(fcl 0.7 REQUIRED CONFIG)
add_library(fcgrasp_hand STATIC src/finger_reach.cc src/hand_collision.cc src/hand_model.cc
  src/hand_placement.cc src/hand_grasps.cc src/pre_grasp.cc src/palm_first.cc
  src/reachability.cc src/placement_figures.cc src/obstacle_grid.cc)
add_library(fcgrasp::hand ALIAS fcgrasp_hand)
set_target_properties(fcgrasp_hand PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(fcgrasp_hand PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${urdfdom_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(fcgrasp_hand PUBLIC fcgrasp::core PRIVATE ${urdfdom_LIBRARIES} ${orocos_kdl_LIBRARIES} fcl)
fcgrasp_warnings(fcgrasp_hand)
