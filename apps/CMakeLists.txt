add_executable(mlt-render render/main.cpp render/progress.cpp)
target_link_libraries(mlt-render PRIVATE mlt CLI11::CLI11)

add_executable(mlt-imgtool imgtool/main.cpp)
target_link_libraries(mlt-imgtool PRIVATE mlt CLI11::CLI11)
