# The Python module `fcgrasp` (pybind11): the package folder fcgrasp/ (__init__.py, the stubs,
# py.typed) with the compiled _fcgrasp beside it, in ${PROJECT_BINARY_DIR}/python for the tests
# (PYTHONPATH=build/python) and in FCGRASP_PYTHON_INSTALL_DIR under the install prefix.
# pybind11's headers stay in these few translation units.
# NO_EXTRAS: no link-time optimisation (it doubled the link and warned on every build).
pybind11_add_module(_fcgrasp MODULE NO_EXTRAS
  src/arrays.cc
  src/check_bindings.cc
  src/front_end_bindings.cc
  src/hand_bindings.cc
  src/module.cc
  src/plan_bindings.cc)
target_include_directories(_fcgrasp PRIVATE src)
target_link_libraries(_fcgrasp PRIVATE fcgrasp::core fcgrasp::pcl)
# fcgrasp.Hand where this build has the hand library (hand/CMakeLists.txt).
if(TARGET fcgrasp::hand)
  target_link_libraries(_fcgrasp PRIVATE fcgrasp::hand)
  target_compile_definitions(_fcgrasp PRIVATE FCGRASP_WITH_HAND)
endif()
target_compile_definitions(_fcgrasp PRIVATE FCGRASP_VERSION="${PROJECT_VERSION}")
fcgrasp_warnings(_fcgrasp)
set(FCGRASP_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/fcgrasp)
set_target_properties(_fcgrasp PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FCGRASP_PYTHON_PACKAGE_DIR})

set(FCGRASP_PYTHON_FILES fcgrasp/__init__.py fcgrasp/__init__.pyi fcgrasp/py.typed)
foreach(file ${FCGRASP_PYTHON_FILES})
  configure_file(${file} ${PROJECT_BINARY_DIR}/python/${file} COPYONLY)
endforeach()

# Relative to the install prefix: lib/python3.11/site-packages, which is the user site of
# `--prefix ~/.local` (on sys.path of every python3.11 without a pip step) and the site of a
# virtual environment's prefix. Debian's own /usr/local uses lib/python3/dist-packages: set
# FCGRASP_PYTHON_INSTALL_DIR for that.
set(FCGRASP_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
  CACHE STRING "Where `cmake --install` puts the fcgrasp package, relative to the prefix")
install(TARGETS _fcgrasp LIBRARY DESTINATION ${FCGRASP_PYTHON_INSTALL_DIR}/fcgrasp)
list(TRANSFORM FCGRASP_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
install(FILES ${FCGRASP_PYTHON_FILES} DESTINATION ${FCGRASP_PYTHON_INSTALL_DIR}/fcgrasp)
