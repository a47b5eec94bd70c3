// `fovea serve`: placeholder until its issue lands (replaced by the real command).
#include <iostream>

#include "tools/cli.hpp"

namespace fovea::cli {

void add_serve(CLI::App& app, GlobalOptions& g) {
  (void)g;
  auto* cmd = app.add_subcommand("serve", "run a graph with a control socket (not built yet)");
  cmd->allow_extras();
  cmd->callback([] {
    std::cerr << "fovea serve: not built yet\n";
    throw ExitWith{kUsage};
  });
}

}  // namespace fovea::cli
