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
# The σ_min kernels' loops, and the kinematics and map loops that feed them, run at a
# speed that depends on where the linker places them (the same objects ran 1.84 and
# 2.30 µs an evaluation in two binaries, and 1.53 and 1.79 µs after a merge that
# changed only other libraries while kinematics.cc was not aligned); aligned loops
# and functions take that out of the measurement (bench/ffsm).
set_source_files_properties(sigma_min.cc conditioning.cc kinematics.cc sigma_map.cc PROPERTIES
                            COMPILE_OPTIONS "-falign-functions=64;-falign-loops=32")
