add_library(fcgrasp_core STATIC
  src/builtin_objects.cc
  src/closure_test.cc
  src/friction_cone.cc
  src/lp_closure_test.cc
  src/object_model.cc
  src/synthesis.cc
  src/wrench.cc
  src/wrench_basis.cc)
add_library(fcgrasp::core ALIAS fcgrasp_core)
set_target_properties(fcgrasp_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
target_include_directories(fcgrasp_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
target_compile_features(fcgrasp_core PUBLIC cxx_std_17)
target_link_libraries(fcgrasp_core PUBLIC Eigen3::Eigen)
fcgrasp_warnings(fcgrasp_core)

install(TARGETS fcgrasp_core EXPORT fcgraspTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
