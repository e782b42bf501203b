# DDS-Security keystores (SROS2 layout) on Debian's OpenSSL: keys, certificates, S/MIME-signed
# governance and permissions, the roles' policies, and resolving --keystore / ROS_SECURITY_*.
find_package(OpenSSL REQUIRED)
add_library(glassfuse_security STATIC pki.cpp policies.cpp keystore.cpp security_config.cpp)
target_include_directories(glassfuse_security PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(glassfuse_security PUBLIC glassfuse_dds PRIVATE OpenSSL::Crypto)
glassfuse_strict(glassfuse_security)
