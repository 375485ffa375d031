# The OpenXR test runtime (README.md): a module that Debian's OpenXR loader loads when
# XR_RUNTIME_JSON names the manifest written here, ${CMAKE_CURRENT_BINARY_DIR}/tsg_test_runtime.json.
# It needs the OpenXR headers (libopenxr-dev; the loader itself is the app's), libepoxy to call
# OpenGL in the app's context, and the X11 headers that epoxy/glx.h includes.
find_package(OpenXR REQUIRED)
if(NOT TARGET PkgConfig::epoxy)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(epoxy REQUIRED IMPORTED_TARGET epoxy)
endif()

add_library(tsg_xr_test_runtime MODULE runtime.cpp script.cpp gl_images.cpp)
target_compile_features(tsg_xr_test_runtime PRIVATE cxx_std_20)
# XR_NO_PROTOTYPES: the runtime never calls the loader's xr* functions by name.
target_compile_definitions(tsg_xr_test_runtime PRIVATE XR_NO_PROTOTYPES)
target_link_libraries(tsg_xr_test_runtime PRIVATE OpenXR::headers PkgConfig::epoxy)
# Only xrNegotiateLoaderRuntimeInterface is exported. -z nodelete keeps the module, and with it
# the script's counts, when the loader unloads it after the last instance.
set_target_properties(tsg_xr_test_runtime PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                     VISIBILITY_INLINES_HIDDEN ON)
target_link_options(tsg_xr_test_runtime PRIVATE
                    "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map"
                    "LINKER:-z,nodelete")
set_property(TARGET tsg_xr_test_runtime APPEND PROPERTY LINK_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)

file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/tsg_test_runtime.json
     CONTENT "{\"file_format_version\": \"1.0.0\", \"runtime\": {\"name\": \"tsg test runtime\", \
\"library_path\": \"$<TARGET_FILE:tsg_xr_test_runtime>\"}}\n")
