#include "agents/common/agent_main.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "src/common/error.h"

namespace proofline::agents {
namespace {

std::string first_line(const std::string& text) {
  const std::size_t end = text.find('\n');
  return end == std::string::npos ? text : text.substr(0, end);
}

}  // namespace

int run_agent(int argc, char** argv, const AgentInfo& info, const std::string& description,
              const Measure& measure) {
  CLI::App app(description, info.name);
  app.set_version_flag("--version", info.version);
  std::string job_path;
  app.add_option("--job", job_path, "The job document written by Proofline (protocol v1)")
      ->required()
      ->type_name("FILE");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << info.name << ": " << first_line(e.what()) << " (try --help)\n";
    return kExitBadInput;
  }

  const auto start = std::chrono::steady_clock::now();
  try {
    const Job job = Job::read(job_path);
    const Measurement measurement = measure(job);
    const std::string text = result_document(info, measurement).dump();
    std::cout << text << '\n' << std::flush;
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "%s: measured %s in %.1f ms\n", info.name.c_str(), job_path.c_str(), ms);
    return 0;
  } catch (const Error& e) {
    std::cerr << info.name << ": " << first_line(e.what()) << '\n';
    return e.exit_status();
  } catch (const std::invalid_argument& e) {
    std::cerr << info.name << ": " << job_path << ": " << first_line(e.what()) << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << info.name << ": internal error: " << first_line(e.what()) << '\n';
    return 1;
  }
}

}  // namespace proofline::agents
