cmake_minimum_required(VERSION 3.25)
project(gransph VERSION 0.1.0 LANGUAGES C CXX)

# Release with native tuning unless told otherwise; -DGRANSPH_NATIVE=OFF for portable binaries.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(GRANSPH_NATIVE "Compile with -march=native" ON)
option(GRANSPH_TESTS "Build the test suite" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_compile_options(-Wall -Wextra)
# The pair loops mark their lane blocks with `#pragma omp simd` (core/lanes.hpp); this
# honours the pragma without OpenMP threads or runtime. sqrt without errno, and arithmetic the
# compiler may evaluate in a lane whose result is then discarded (no floating-point traps:
# gransph never enables them), are what let the lane loops vectorise; neither changes a result.
# tests/check_vectorised.sh fails if a pair loop stops vectorising.
add_compile_options(-fopenmp-simd -fno-math-errno -fno-trapping-math)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
  if(GRANSPH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Threads REQUIRED)  # the output lock's heartbeat
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "gransph needs a parallel (MPI) build of HDF5, e.g. Debian's libhdf5-openmpi-dev")
endif()
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)

# The commit a binary names (its log, -version, checkpoints) is read at every build, not at
# configure time (cmake/git_describe.cmake).
set(GRANSPH_GIT_SOURCE ${CMAKE_BINARY_DIR}/generated/git_describe.cpp)
add_custom_target(gransph_git_describe ALL
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${GRANSPH_GIT_SOURCE}
                          -P ${CMAKE_SOURCE_DIR}/cmake/git_describe.cmake
                  BYPRODUCTS ${GRANSPH_GIT_SOURCE}
                  VERBATIM)

add_library(gransph_lib
  src/core/options.cpp
  src/core/settings.cpp
  src/physics/material_registry.cpp
  src/physics/wall_conditions.cpp
  src/physics/materials/drucker_prager.cpp
  src/physics/materials/elastic.cpp
  src/physics/materials/viscoplastic_drucker_prager.cpp
  src/physics/materials/mu_i.cpp
  src/core/log_events.cpp
  src/scene/chute.cpp
  src/scene/column.cpp
  src/scene/rings.cpp
  src/scene/silo.cpp
  src/scene/silo_fitted.cpp
  src/scene/wall_packing.cpp
  src/scene/wall_profile.cpp
  src/scene/silo_control.cpp
  src/scene/model.cpp
  src/scene/scene_size.cpp
  src/parallel/decomposition.cpp
  src/parallel/halo.cpp
  src/parallel/exact_sum.cpp
  src/io/output_dir.cpp
  src/io/time_series.cpp
  src/io/particle_output.cpp
  src/io/checkpoint.cpp
  src/io/checkpoint_h5.cpp
  src/io/snapshot.cpp
  src/io/relaxation_output.cpp
  src/time/simulation.cpp
  src/time/simulation_neighbours.cpp
  src/time/simulation_outflow.cpp
  src/time/simulation_checks.cpp
  src/time/simulation_diagnostics.cpp
  src/app/run.cpp
  src/time/relaxation.cpp
  ${GRANSPH_GIT_SOURCE}
)
add_dependencies(gransph_lib gransph_git_describe)
target_include_directories(gransph_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> ${METIS_INCLUDE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(gransph_lib PUBLIC GRANSPH_VERSION="${PROJECT_VERSION}")
target_link_libraries(gransph_lib PUBLIC MPI::MPI_CXX Threads::Threads PkgConfig::PETSC ${METIS_LIBRARY} ${HDF5_C_LIBRARIES})
set_target_properties(gransph_lib PROPERTIES OUTPUT_NAME gransph)

add_executable(gransph src/app/main.cpp src/app/command_line.cpp)
target_link_libraries(gransph PRIVATE gransph_lib)

# `cmake --install build --prefix DIR` installs the solver, the library and its headers, and a
# CMake package: find_package(gransph) then gives gransph::gransph_lib (doc/options.md).
install(TARGETS gransph gransph_lib EXPORT gransphTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/gransph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT gransphTargets NAMESPACE gransph:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gransph)
configure_package_config_file(cmake/gransphConfig.cmake.in ${CMAKE_BINARY_DIR}/gransphConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gransph)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/gransphConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/gransphConfig.cmake ${CMAKE_BINARY_DIR}/gransphConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gransph)
install(FILES README.md LICENSE CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(GRANSPH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
