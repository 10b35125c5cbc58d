add_executable(mlt-render render/main.cpp render/interrupt.cpp render/outputs.cpp
  render/progress.cpp)
target_link_libraries(mlt-render PRIVATE mlt CLI11::CLI11)

add_executable(mlt-merge merge/main.cpp)
target_link_libraries(mlt-merge PRIVATE mlt CLI11::CLI11)

add_executable(mlt-imgtool imgtool/main.cpp)
target_link_libraries(mlt-imgtool PRIVATE mlt CLI11::CLI11)

# OpenVDB tools: thin front ends over libmlt/media (OpenVDB itself stays there).
foreach(tool vdbgen vdbinfo)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/main.cpp)
    add_executable(mlt-${tool} ${tool}/main.cpp)
    target_link_libraries(mlt-${tool} PRIVATE mlt CLI11::CLI11)
  endif()
endforeach()

foreach(app mlt-render mlt-merge mlt-imgtool mlt-vdbgen mlt-vdbinfo)
  if(TARGET ${app})
    target_compile_options(${app} PRIVATE ${MLT_FRONT_END_OPT})
    if(MLT_WERROR)
      target_compile_options(${app} PRIVATE -Werror)
    endif()
  endif()
endforeach()
