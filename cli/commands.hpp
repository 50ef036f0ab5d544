// The subcommands. Each registers itself on the app and runs when chosen; run() returns the exit
// status (0 success, 1 no answer, 2 bad input) and throws InputError for bad input.
#pragma once

#include <memory>

namespace CLI {
class App;
}

namespace stickslip::cli {

class Command {
 public:
  virtual ~Command() = default;
  virtual int run() = 0;
};

std::unique_ptr<Command> add_simulate(CLI::App& app);
std::unique_ptr<Command> add_solve(CLI::App& app);
std::unique_ptr<Command> add_continue(CLI::App& app);
std::unique_ptr<Command> add_atlas(CLI::App& app);
std::unique_ptr<Command> add_sweep(CLI::App& app);
std::unique_ptr<Command> add_regions(CLI::App& app);
std::unique_ptr<Command> add_sliding(CLI::App& app);

}  // namespace stickslip::cli
