# fcgrasp::pcl, the front end: file loading (no PCL), mesh normals and sampling, pictures, and the
# point-cloud pipeline (cloud_pipeline.cc runs the stages of src/stages.h; PCL only in those).
# Only the libraries the stages call: libpcl_segmentation, search and features would load
# libpcl_features, filters, octree and ml with them, 80-120 ms of symbol relocations at every start
# of the tool (src/ransac_fit.h). pcl::computePointNormal is a header template.
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree sample_consensus)

add_library(fcgrasp_pcl STATIC
  src/cloud_pipeline.cc
  src/clustering.cc
  src/completion.cc
  src/completion_primitive.cc
  src/completion_spine.cc
  src/completion_symmetry.cc
  src/downsampling.cc
  src/normal_estimation.cc
  src/normal_confidence.cc
  src/normal_orientation.cc
  src/outlier_removal.cc
  src/pixel_neighbours.cc
  src/plane_removal.cc
  src/ransac_fit.cc
  src/sensor_view.cc
  src/surface_smoothing.cc
  src/export.cc
  src/load_surface.cc
  src/mesh.cc
  src/mesh_readers.cc
  src/pcd_reader.cc
  src/ply_reader.cc
  src/xyz_reader.cc)
add_library(fcgrasp::pcl ALIAS fcgrasp_pcl)
set_target_properties(fcgrasp_pcl PROPERTIES EXPORT_NAME pcl POSITION_INDEPENDENT_CODE ON)
target_include_directories(fcgrasp_pcl
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(fcgrasp_pcl PUBLIC fcgrasp::core)
# PCL's headers stay out of the public ones; its libraries are linked privately.
target_include_directories(fcgrasp_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(fcgrasp_pcl PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(fcgrasp_pcl PRIVATE ${PCL_LIBRARIES})
fcgrasp_warnings(fcgrasp_pcl)

install(TARGETS fcgrasp_pcl EXPORT fcgraspTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
