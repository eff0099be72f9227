proofline_bench(ffsm_conditioning_bench SOURCES conditioning_bench.cc fixed6_baseline.cc
                fixed6_sigma_min.cc
                LIBS proofline_ffsm)
