// facet: command-line front end of the facet rasterizer (docs/design.md section 6).
//   facet render   - rasterize a scene (fast or reference renderer), time it, write a PNG
//   facet raytrace - the analytic ray-traced ground truth of a scene
//   facet compare  - error metrics between two images (docs/design.md section 5)
//   facet sweep    - run time against error over modes x divs x sizes, llvmpipe beside
#include <iostream>
#include <new>
#include <vector>

#include "cli.hpp"

namespace facet::cli {

int exit_code_for(const Status& status) {
  switch (status.code) {
    case StatusCode::ok: return kExitOk;
    case StatusCode::invalid_argument:
    case StatusCode::invalid_scene:
    case StatusCode::parse_error: return kExitUsage;
    default: return kExitFailure;
  }
}

int report(const Status& status) {
  std::cerr << "facet: " << status.message << '\n';
  return exit_code_for(status);
}

}  // namespace facet::cli

int main(int argc, char** argv) {
  using namespace facet::cli;
  CLI::App app{"facet: a CPU rasterizer for the lit triangle scenes of 'Computer Graphics "
               "from Scratch', chapter 13 (Shading)."};
  app.name("facet");
  app.require_subcommand(1, 1);
  app.footer("Run 'facet <command> --help' for a command's options.");

  const std::vector<Command> commands = {add_render_command(app), add_raytrace_command(app),
                                         add_compare_command(app), add_sweep_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help: usage on stdout, status 0
    std::cerr << "facet: " << e.what() << "\n(run 'facet --help' or 'facet <command> --help')\n";
    return kExitUsage;
  }
  for (const Command& command : commands) {
    if (!command.app->parsed()) continue;
    // The library reports its own allocation failures as statuses; this catches the
    // program's own (framebuffers, images, JSON output).
    try {
      return command.run();
    } catch (const std::bad_alloc&) {
      std::cerr << "facet: out of memory in '" << command.app->get_name() << "'\n";
      return kExitFailure;
    }
  }
  return kExitUsage;  // unreachable: require_subcommand(1, 1) guarantees one was parsed
}
