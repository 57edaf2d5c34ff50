# The DDS types, generated from the IDL by fastddsgen at build time (never edited by hand).
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_files ${gen_dir}/neuroloco.cxx ${gen_dir}/neurolocoPubSubTypes.cxx
              ${gen_dir}/neuroloco.h ${gen_dir}/neurolocoPubSubTypes.h)
add_custom_command(
  OUTPUT ${gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/neuroloco.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/neuroloco.idl
  COMMENT "fastddsgen: generating the DDS types from idl/neuroloco.idl"
  VERBATIM)
add_library(neuroloco_idl ${gen_dir}/neuroloco.cxx ${gen_dir}/neurolocoPubSubTypes.cxx)
# Generated code is not ours: its headers come in as system headers and it is built without our warnings.
target_include_directories(neuroloco_idl SYSTEM PUBLIC ${gen_dir})
target_link_libraries(neuroloco_idl PUBLIC fastrtps fastcdr)
set_target_properties(neuroloco_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
