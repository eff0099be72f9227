# proofline_models: the shipped default MJCF, embedded in the binaries so that every
# program works without the source tree. The XML text is copied into a generated .cc
# at configure time; editing the XML re-runs the configure step.
set(proofline_default_model_file ${PROJECT_SOURCE_DIR}/models/free_flyer_ur3_x118.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${proofline_default_model_file})
file(READ ${proofline_default_model_file} PROOFLINE_DEFAULT_MODEL_XML)
get_filename_component(PROOFLINE_DEFAULT_MODEL_NAME ${proofline_default_model_file} NAME)
string(FIND "${PROOFLINE_DEFAULT_MODEL_XML}" ")proofline_mjcf\"" proofline_delimiter_clash)
if(NOT proofline_delimiter_clash EQUAL -1)
  message(FATAL_ERROR "${proofline_default_model_file} contains the raw-string delimiter")
endif()
configure_file(default_model.cc.in ${CMAKE_CURRENT_BINARY_DIR}/default_model.cc @ONLY)

add_library(proofline_models ${CMAKE_CURRENT_BINARY_DIR}/default_model.cc)
target_include_directories(proofline_models PUBLIC ${PROJECT_SOURCE_DIR})
