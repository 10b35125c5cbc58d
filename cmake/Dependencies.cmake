# Finds every third-party library from the Debian 12 packages (scripts/demo.sh and
# scripts/test.sh install them; README.md, "Two commands").
# Order matters: the CONFIG look-ups for TBB, Imath and OpenEXR come before OpenVDB,
# whose own find modules would otherwise take over.
find_package(Threads REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(Imath CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(PNG REQUIRED)

# OpenVDB ships only a find module, under the multiarch library folder.
foreach(dir ${CMAKE_LIBRARY_ARCHITECTURE} "")
  if(EXISTS "/usr/lib/${dir}/cmake/OpenVDB/FindOpenVDB.cmake")
    list(APPEND CMAKE_MODULE_PATH "/usr/lib/${dir}/cmake/OpenVDB")
    break()
  endif()
endforeach()
find_package(OpenVDB REQUIRED)

if(MLT_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(MLT_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()
