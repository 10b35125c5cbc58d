# The renderer library. Sources are collected per folder; each third-party library
# is linked PRIVATE and included only in its own folder (see docs/design.md).
file(GLOB_RECURSE MLT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE MLT_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h)

add_library(mlt STATIC ${MLT_SOURCES} ${MLT_HEADERS})
target_include_directories(mlt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(mlt PUBLIC MLT_VERSION_STRING="${PROJECT_VERSION}")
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
if(MLT_WERROR)
  target_compile_options(mlt PRIVATE -Werror)
endif()
