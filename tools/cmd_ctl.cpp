// `fovea ctl`: placeholder until its issue lands (replaced by the real command).
#include <iostream>

#include "tools/cli.hpp"

namespace fovea::cli {

void add_ctl(CLI::App& app, GlobalOptions& g) {
  (void)g;
  auto* cmd = app.add_subcommand("ctl", "send requests to a running `fovea serve` (not built yet)");
  cmd->allow_extras();
  cmd->callback([] {
    std::cerr << "fovea ctl: not built yet\n";
    throw ExitWith{kUsage};
  });
}

}  // namespace fovea::cli
