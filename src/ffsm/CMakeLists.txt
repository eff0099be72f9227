add_library(proofline_ffsm
  conditioning.cc
  sigma_min.cc
  sigma_map.cc
  dynamics.cc
  free_flyer.cc
  kinematics.cc
  mjcf_loader.cc
  ur_dh.cc
  ik.cc
  scaling.cc
  studies.cc
  ur_ik.cc
)
target_include_directories(proofline_ffsm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_ffsm PUBLIC Eigen3::Eigen mujoco::mujoco proofline_common proofline_mjcf
                                            proofline_models Threads::Threads)
