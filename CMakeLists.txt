cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED
  HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

project(flotsam VERSION 0.1.0 LANGUAGES CXX)

file(GLOB_RECURSE FLOTSAM_LIBRARY_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/core/*.cc
  ${CMAKE_SOURCE_DIR}/source/dem/*.cc
  ${CMAKE_SOURCE_DIR}/source/linear_algebra/*.cc
  ${CMAKE_SOURCE_DIR}/source/continuum/*.cc
  ${CMAKE_SOURCE_DIR}/source/coupling/*.cc
  ${CMAKE_SOURCE_DIR}/source/io/*.cc
  ${CMAKE_SOURCE_DIR}/source/diagnostics/*.cc
  ${CMAKE_SOURCE_DIR}/source/simulation/*.cc
  ${CMAKE_SOURCE_DIR}/source/app/application.cc
  ${CMAKE_SOURCE_DIR}/source/app/separation_of_run.cc)

# The version and commit for the run banner, refreshed at every build.
set(FLOTSAM_VERSION_SOURCE ${CMAKE_BINARY_DIR}/generated/version.cc)
add_custom_target(flotsam-version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${FLOTSAM_VERSION_SOURCE} -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/scripts/version-info.cmake
  BYPRODUCTS ${FLOTSAM_VERSION_SOURCE})

add_library(flotsam-core SHARED ${FLOTSAM_LIBRARY_SOURCES} ${FLOTSAM_VERSION_SOURCE})
add_dependencies(flotsam-core flotsam-version)
target_include_directories(flotsam-core PUBLIC ${CMAKE_SOURCE_DIR}/include)
deal_ii_setup_target(flotsam-core)
# The Debug build exists for deal.II's assertions, which stay on; at -O0 the
# continuum tests spend their time in uninlined accessors (30 times the
# Release time), so the library is optimised in Debug too.
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  get_target_property(_options flotsam-core COMPILE_OPTIONS)
  string(REPLACE "-O0" "-O2" _options "${_options}")
  set_target_properties(flotsam-core PROPERTIES COMPILE_OPTIONS "${_options}")
endif()

add_executable(flotsam ${CMAKE_SOURCE_DIR}/source/app/main.cc)
target_link_libraries(flotsam flotsam-core)
deal_ii_setup_target(flotsam)

enable_testing()
add_subdirectory(tests)
