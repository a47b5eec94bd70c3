// `fovea sim`: placeholder until its issue lands (replaced by the real command).
#include <iostream>

#include "tools/cli.hpp"

namespace fovea::cli {

void add_sim(CLI::App& app, GlobalOptions& g) {
  (void)g;
  auto* cmd = app.add_subcommand("sim", "run a scenario in the simulated world (not built yet)");
  cmd->allow_extras();
  cmd->callback([] {
    std::cerr << "fovea sim: not built yet\n";
    throw ExitWith{kUsage};
  });
}

}  // namespace fovea::cli
