# Lossless frame compression for the radio link (zstd, run-length); no DDS, no OpenCV.
find_package(PkgConfig REQUIRED)
# GLOBAL: test_codec checks the wire format with zstd itself.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd)
add_library(glassfuse_codec STATIC depth_codec.cpp mask_codec.cpp)
target_include_directories(glassfuse_codec PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(glassfuse_codec PRIVATE PkgConfig::ZSTD)
glassfuse_strict(glassfuse_codec)
target_compile_options(glassfuse_codec PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
