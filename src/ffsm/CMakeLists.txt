# Debian's libmujoco-dev 2.2.2 exports /usr/include/libqhull_r/ as an include
# directory of mujoco::mujoco although MuJoCo's public headers never include qhull
# (that directory comes only with libqhull-dev). Drop include directories that do
# not exist so that linking mujoco::mujoco works without the unneeded package.
get_target_property(proofline_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(proofline_mujoco_existing_includes)
foreach(dir IN LISTS proofline_mujoco_includes)
  if(EXISTS ${dir})
    list(APPEND proofline_mujoco_existing_includes ${dir})
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${proofline_mujoco_existing_includes}")

add_library(proofline_ffsm
  conditioning.cc
  dynamics.cc
  free_flyer.cc
  kinematics.cc
  mjcf_loader.cc
  ur_dh.cc
  ik.cc scaling.cc studies.cc ur_ik.cc  # issue 3 (studies engineer)
)
target_include_directories(proofline_ffsm PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_ffsm PUBLIC Eigen3::Eigen mujoco::mujoco proofline_common
                                            proofline_models)
# The ffsm program's `sweep --plot` needs proofline_plot; until src/cli links it, it comes from here.
target_link_libraries(proofline_ffsm PUBLIC proofline_plot)
