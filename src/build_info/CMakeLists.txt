# proofline_build_info: provenance facts of the build. The commit the programs were
# built from (with "-dirty" when tracked files had uncommitted changes):
# project_commit.cmake regenerates project_commit.cc on every build, touching it only
# when the commit changes. A library of its own, so a new commit relinks only what
# records provenance.
set(project_commit_source ${CMAKE_CURRENT_BINARY_DIR}/project_commit.cc)
add_custom_target(proofline_project_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${project_commit_source}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/project_commit.cmake
  BYPRODUCTS ${project_commit_source}
  COMMENT "Stamping the project commit"
  VERBATIM)
add_library(proofline_build_info STATIC build_info.cc ${project_commit_source})
target_include_directories(proofline_build_info PUBLIC ${PROJECT_SOURCE_DIR})
add_dependencies(proofline_build_info proofline_project_commit)
