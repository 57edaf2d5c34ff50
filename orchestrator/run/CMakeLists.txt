# The in-process run: the plant, four leg circuits and the reflex in one process, stepped by the tick loop.
add_library(neuroloco_run src/inprocess.cpp)
target_include_directories(neuroloco_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(neuroloco_run PUBLIC neuroloco_tick neuroloco_leg neuroloco_reflex PRIVATE neuroloco_warnings)
