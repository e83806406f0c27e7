// The `facet` program's shared pieces: how a subcommand is wired into main, and how a
// Status becomes a message on stderr and an exit status (docs/design.md section 6).
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "facet/status.hpp"

namespace facet::cli {

// Exit statuses: 0 success; 2 usage errors and scene parse/validation errors (the
// caller must change the command); 1 everything else (I/O, unsupported, internal).
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

int exit_code_for(const Status& status);

// Prints "facet: <message>" to stderr and returns exit_code_for(status).
int report(const Status& status);

// A subcommand registers its options on its own CLI::App and returns the function that
// runs it once parsing succeeded; the function returns the exit status.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_render_command(CLI::App& parent);
Command add_raytrace_command(CLI::App& parent);
Command add_compare_command(CLI::App& parent);
Command add_sweep_command(CLI::App& parent);

}  // namespace facet::cli
