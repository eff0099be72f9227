# The agent executables (agents/README.md). Each is its own program; they land in
# BUILD/bin beside `proofline`, where the agent locator finds built agents.
#
# Four small libraries. What keeps the two computing paths apart is stated exactly,
# because it is not "nothing shared":
#   proofline_agent_support  job document, result document, the shared main (both paths);
#   proofline_agent_mujoco   the MuJoCo path. It never links proofline_ffsm, so no number
#                            of rebuild-mujoco, resolved-rate-mujoco or ffsm-study's engine
#                            mujoco can come from src/ffsm;
#   proofline_agent_ffsm     the src/ffsm path. It is NOT MuJoCo-free: src/ffsm itself reads
#                            the job's MJCF through MuJoCo's compiler (src/ffsm/mjcf_loader.cc,
#                            so both paths start from MuJoCo's compiled model), and this
#                            library links proofline_agent_mujoco for two things that report
#                            no number: the α = 1 check's reference (the job's file compiled
#                            and evaluated by MuJoCo, ffsm_path::fidelity_check) and the body
#                            names of params.scaled_links (ffsm_path::scale_options). Every
#                            Jacobian, mass matrix, IK solution and integration step it reports
#                            is src/ffsm's. Its computing_path sources list mjcf_loader.cc and
#                            the src/ffsm files; the check's MuJoCo files are not listed;
#   proofline_agent_resolved_rate  the closed-loop study's controller and aggregation, shared
#                            by resolved-rate-mujoco and resolved-rate-ffsm (each lists it).

add_library(proofline_agent_support STATIC
  common/agent_main.cc
  common/computing_path.cc
  common/configurations.cc
  common/job.cc
  common/leg_measurement.cc
  common/result.cc
)
proofline_argv_code(SOURCES common/agent_main.cc)
target_include_directories(proofline_agent_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(proofline_agent_support PUBLIC proofline_common CLI11::CLI11
                                                     nlohmann_json::nlohmann_json)

add_library(proofline_agent_mujoco STATIC
  common/com_study_mujoco.cc
  common/mujoco_arm.cc
  common/mujoco_arm_description.cc
  common/mujoco_com_held.cc
  common/mujoco_fidelity.cc
  common/mujoco_free_floating.cc
  common/mujoco_ik.cc
  common/mujoco_legs.cc
  common/mujoco_mjcf_writer.cc
  common/mujoco_scaled_model.cc
)
target_link_libraries(proofline_agent_mujoco PUBLIC proofline_agent_support mujoco::mujoco
                                                    Eigen3::Eigen proofline_mjcf)

add_executable(rebuild-mujoco rebuild_mujoco.cc)
target_link_libraries(rebuild-mujoco PRIVATE proofline_agent_mujoco)

add_library(proofline_agent_ffsm STATIC
  common/com_study_ffsm.cc
  common/ffsm_differences.cc
  common/ffsm_path.cc
)
# The α = 1 check's reference and the scaled_links names (above); no measurement.
target_link_libraries(proofline_agent_ffsm PUBLIC proofline_agent_support proofline_ffsm
                                                  proofline_agent_mujoco)

add_executable(rebuild-linear rebuild_linear.cc)
target_link_libraries(rebuild-linear PRIVATE proofline_agent_ffsm)
add_executable(rebuild-cubic rebuild_cubic.cc)
target_link_libraries(rebuild-cubic PRIVATE proofline_agent_ffsm)

foreach(agent skeptic-mass-scaling skeptic-standoff skeptic-mechanism)
  string(REPLACE "-" "_" agent_source ${agent})
  add_executable(${agent} ${agent_source}.cc)
  target_link_libraries(${agent} PRIVATE proofline_agent_ffsm)
endforeach()
# skeptic-mechanism's engine "mujoco" (the com-cancellation v2 amendment) uses the MuJoCo path.
target_link_libraries(skeptic-mechanism PRIVATE proofline_agent_mujoco)

# ffsm-study links both paths; each engine's file uses only its own.
add_executable(ffsm-study ffsm_study/main.cc ffsm_study/study_ffsm.cc ffsm_study/study_mujoco.cc
                          ffsm_study/study_params.cc ffsm_study/grid.cc
                          ffsm_study/journal_studies.cc)
target_link_libraries(ffsm-study PRIVATE proofline_agent_ffsm proofline_agent_mujoco)

# The closed-loop resolved-rate study (agents/resolved_rate/closed_loop.h): the
# controller and the aggregation shared, each engine's dynamics its own.
add_library(proofline_agent_resolved_rate STATIC resolved_rate/closed_loop.cc)
target_link_libraries(proofline_agent_resolved_rate PUBLIC proofline_agent_support Eigen3::Eigen)
add_executable(resolved-rate-mujoco resolved_rate/mujoco_main.cc)
target_link_libraries(resolved-rate-mujoco PRIVATE proofline_agent_resolved_rate
                                                   proofline_agent_mujoco)
add_executable(resolved-rate-ffsm resolved_rate/ffsm_main.cc)
target_link_libraries(resolved-rate-ffsm PRIVATE proofline_agent_resolved_rate
                                                 proofline_agent_ffsm)
