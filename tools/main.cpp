// `fovea`: run, validate, inspect and test dataflow graphs.
#include <spdlog/spdlog.h>

#include <iostream>

#include "engine/memory.hpp"
#include "tools/cli.hpp"

int main(int argc, char** argv) {
  using namespace fovea::cli;
  fovea::keep_freed_memory();  // no page faults per frame once the graph runs (engine/memory.hpp)
  CLI::App app{"Fovea: a dataflow engine for robot vision and sensorimotor control.\n"
               "Graphs are JSON files (docs/graph-format.md); `fovea ops` lists the node types."};
  app.set_version_flag("--version", std::string("fovea ") + FOVEA_VERSION);
  GlobalOptions g;
  app.add_option("--plugin", g.plugins, "load a shared library of out-of-tree operators (repeatable)")
      ->type_name("PATH");
  app.add_option("--log-level", g.log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.require_subcommand(1);
  app.footer("Exit codes: 0 ok, 1 runtime failure, 2 usage or validation error.");
  add_run(app, g);
  add_validate(app, g);
  add_ops(app, g);
  add_schema(app, g);
  add_dot(app, g);
  add_test(app, g);
  add_serve(app, g);
  add_ctl(app, g);
  add_sim(app, g);
  add_eval_recognition(app, g);
  add_eval_track(app, g);
  add_plan(app, g);
  add_agenda(app, g);
  app.parse_complete_callback([&] { spdlog::set_level(spdlog::level::from_str(g.log_level)); });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  } catch (const ExitWith& e) {
    return e.code;
  } catch (const std::exception& e) {
    std::cerr << "fovea: " << e.what() << "\n";
    return kRuntimeFailure;
  }
  return kOk;
}
