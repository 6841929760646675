find_package(ZLIB REQUIRED)
# xxHash (Debian libxxhash-dev), used header-only (XXH_INLINE_ALL): the map file's checksum.
find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
ctamp_module(NAME kinmap
  SOURCES map_pair.cc covering_arc.cc kinematic_maps.cc binary_io.cc cell_chunks.cc map_file.cc build_maps.cc
          check_maps.cc robot_maps.cc map_shards.cc memoized_bounds.cc
  DEPS ctamp_common ctamp_geometry ctamp_robot Eigen3::Eigen fmt::fmt ZLIB::ZLIB Threads::Threads)
target_include_directories(ctamp_kinmap PRIVATE ${XXHASH_INCLUDE_DIR})
ctamp_test(covering_arc_test DEPS ctamp_kinmap)
ctamp_test(kinematic_maps_test DEPS ctamp_kinmap)
ctamp_test(linearize_test DEPS ctamp_kinmap)
ctamp_test(map_file_test DEPS ctamp_kinmap)
ctamp_test(map_shards_test DEPS ctamp_kinmap)
ctamp_test(memoized_bounds_test DEPS ctamp_kinmap)
ctamp_test(robot_maps_test DEPS ctamp_kinmap)
ctamp_benchmark(kinmap_benchmark DEPS ctamp_kinmap)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_kinmap.py DESTINATION ${CMAKE_INSTALL_DATADIR}/ctamp/scripts)
