# libFuzzer targets for every parser of outside bytes (configure with clang and -DGLASSFUSE_FUZZ=ON;
# scripts/fuzz does it). Each target's seeds are in corpus/<target>/; crashes become regression tests.
function(glassfuse_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;DEFINES" ${ARGN})
  add_executable(fuzz_${name} ${F_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_compile_definitions(fuzz_${name} PRIVATE ${F_DEFINES})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

glassfuse_fuzzer(dataset SOURCES fuzz_dataset.cpp LIBS glassfuse_io)
glassfuse_fuzzer(parameter_file SOURCES fuzz_yaml_files.cpp LIBS glassfuse_io)
glassfuse_fuzzer(scenario_file SOURCES fuzz_yaml_files.cpp LIBS glassfuse_io DEFINES FUZZ_SCENARIO)
glassfuse_fuzzer(map_file SOURCES fuzz_yaml_files.cpp LIBS glassfuse_io DEFINES FUZZ_MAP_FILE)
# The bag readers: an MCAP file whole (its chunks), and a rosbag2 database built by an SQL script.
glassfuse_fuzzer(mcap SOURCES fuzz_mcap.cpp LIBS glassfuse_ros)
pkg_check_modules(FUZZ_SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
glassfuse_fuzzer(rosbag2_sqlite SOURCES fuzz_rosbag2_sqlite.cpp LIBS glassfuse_ros PkgConfig::FUZZ_SQLITE3)
foreach(message depth_frame range fused_depth parameter_request)
  string(TOUPPER ${message} upper)
  glassfuse_fuzzer(${message} SOURCES fuzz_messages.cpp LIBS glassfuse_component DEFINES FUZZ_MESSAGE_${upper})
endforeach()

add_executable(make_fuzz_seeds make_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE glassfuse_component)
