# The renderer library. Sources are collected per folder; each third-party library
# is linked PRIVATE and included only in its own folder (see docs/design.md).
file(GLOB_RECURSE MLT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE MLT_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h)

add_library(mlt STATIC ${MLT_SOURCES} ${MLT_HEADERS})
target_include_directories(mlt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_source_files_properties(src/core/version.cpp
  PROPERTIES COMPILE_DEFINITIONS MLT_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(mlt
  PUBLIC Threads::Threads
  PRIVATE
    TBB::tbb
    embree
    OpenEXR::OpenEXR Imath::Imath
    OpenVDB::openvdb
    nlohmann_json::nlohmann_json
    tinyobjloader::tinyobjloader
    PNG::PNG)
# OpenVDB's own codecs: media/vdb_check.cpp asks blosc whether a block of a .vdb file
# is safe to decompress, and decompresses some blocks (blosc or zip) to see that
# OpenVDB will, before OpenVDB reads them; a build without them refuses such files.
if(TARGET Blosc::blosc)
  target_link_libraries(mlt PRIVATE Blosc::blosc)
  target_compile_definitions(mlt PRIVATE MLT_HAVE_BLOSC=1)
endif()
if(TARGET ZLIB::ZLIB)
  target_link_libraries(mlt PRIVATE ZLIB::ZLIB)
  target_compile_definitions(mlt PRIVATE MLT_HAVE_ZLIB=1)
endif()
if(MLT_WERROR)
  target_compile_options(mlt PRIVATE -Werror)
endif()
