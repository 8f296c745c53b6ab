add_library(fcgrasp_core STATIC
  src/builtin_objects.cc
  src/candidate_kernel.cc
  src/classic_closure_test.cc
  src/closure_test.cc
  src/cone_closure_test.cc
  src/exact_checker.cc
  src/filtered_checker.cc
  src/force_half_space.cc
  src/friction_cone.cc
  src/grasp_robustness.cc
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
# CGAL (header-only; exact_checker.cc) and qhull (classic_closure_test.cc) stay private. Their
# libraries are exported as plain link names, so a consumer needs no CGAL or Qhull CMake package.
# Highway is linked by its plain name too (libhwy.so, from Debian's libhwy1).
target_link_libraries(fcgrasp_core PRIVATE $<BUILD_INTERFACE:CGAL::CGAL> qhull_r gmpxx gmp mpfr
  $<BUILD_INTERFACE:hwy::hwy> $<INSTALL_INTERFACE:hwy>)
fcgrasp_warnings(fcgrasp_core)

install(TARGETS fcgrasp_core EXPORT fcgraspTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
