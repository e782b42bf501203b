# cyclone-secure-check: test-only. A ground station on Cyclone DDS with its DDS-Security plugins,
# subscribing the compressed stream of a secured node (test_security_cyclone, docs/security.md).
enable_language(C)
idlc_generate(TARGET cyclone_glassfuse_types
  FILES "${PROJECT_SOURCE_DIR}/idl/Header.idl" "${PROJECT_SOURCE_DIR}/idl/FusedDepth.idl"
        "${PROJECT_SOURCE_DIR}/idl/CompressedFusedDepth.idl"
  INCLUDES "${PROJECT_SOURCE_DIR}/idl"
  FEATURES case-sensitive
  DEFAULT_EXTENSIBILITY final)  # fastddsgen 2.3's plain CDR
add_library(cyclone_glassfuse_types_c STATIC)
target_link_libraries(cyclone_glassfuse_types_c PRIVATE cyclone_glassfuse_types PUBLIC CycloneDDS::ddsc)
target_include_directories(cyclone_glassfuse_types_c PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")
add_executable(cyclone-secure-check main.cpp)
target_link_libraries(cyclone-secure-check PRIVATE cyclone_glassfuse_types_c CLI11::CLI11)
target_include_directories(cyclone-secure-check PRIVATE "${PROJECT_SOURCE_DIR}/tools/cyclone-ros2-check")
glassfuse_strict(cyclone-secure-check)
# Debian installs the security plugins beside libddsc, outside the loader's path.
get_target_property(_ddsc_location CycloneDDS::ddsc LOCATION)
get_filename_component(_ddsc_dir "${_ddsc_location}" DIRECTORY)
set(CYCLONE_SECURITY_PLUGIN_DIR "${_ddsc_dir}/libddsc0debian")
if(NOT EXISTS "${CYCLONE_SECURITY_PLUGIN_DIR}/libdds_security_auth.so")
  set(CYCLONE_SECURITY_PLUGIN_DIR "${_ddsc_dir}")
endif()
target_compile_definitions(cyclone-secure-check PRIVATE
  CYCLONE_CHECK_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/tools/cyclone-ros2-check/cyclonedds-localhost.xml"
  CYCLONE_SECURITY_PLUGIN_DIR="${CYCLONE_SECURITY_PLUGIN_DIR}")
