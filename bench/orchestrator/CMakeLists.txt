if(NOT TARGET proofline_orchestrator)
  return()
endif()
# The cheapest possible agent: prints the docs/design.md §4 toy result document and exits,
# so what the benchmark measures beyond a bare spawn is the orchestrator's own cost.
add_executable(bench_trivial_agent trivial_agent.cc)
proofline_bench(orchestrator_overhead_bench SOURCES overhead_bench.cc LIBS proofline_orchestrator)
add_dependencies(orchestrator_overhead_bench bench_trivial_agent)
