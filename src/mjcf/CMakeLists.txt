# The one guarded MJCF compile (compile.h), shared by src/ffsm and the agents' MuJoCo path.
add_library(proofline_mjcf STATIC compile.cc)
target_include_directories(proofline_mjcf PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_mjcf PUBLIC mujoco::mujoco proofline_common)
