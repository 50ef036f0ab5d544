// The subcommands. Each adds its options to its subcommand and runs when chosen; run() returns the exit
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

// Each command's options, added to its subcommand.
std::unique_ptr<Command> make_simulate(CLI::App& sub);
std::unique_ptr<Command> make_solve(CLI::App& sub);
std::unique_ptr<Command> make_continue(CLI::App& sub);
std::unique_ptr<Command> make_atlas(CLI::App& sub);
std::unique_ptr<Command> make_sweep(CLI::App& sub);
std::unique_ptr<Command> make_regions(CLI::App& sub);
std::unique_ptr<Command> make_sliding(CLI::App& sub);
std::unique_ptr<Command> make_lyapunov(CLI::App& sub);
std::unique_ptr<Command> make_basins(CLI::App& sub);
std::unique_ptr<Command> make_study(CLI::App& sub);

// The commands in the order --help lists them. Only the one named on the command line gets its
// options (building all seven is half of what a process spends before main's work begins).
struct CommandSpec {
  const char* name;
  const char* description;
  std::unique_ptr<Command> (*make)(CLI::App& sub);
};
inline constexpr CommandSpec kCommands[] = {
    {"simulate", "event-driven exact simulation; reports the steady-state structure", make_simulate},
    {"solve", "solve a structure's periodic orbit; admissibility and stability", make_solve},
    {"continue", "pseudo-arclength continuation of a structure until events end it", make_continue},
    {"atlas", "map a whole range: every branch, switched automatically at each event", make_atlas},
    {"sweep", "brute-force simulation at M log-spaced values (multithreaded)", make_sweep},
    {"regions", "event curves in two parameters and the labelled region map (Figs. 15, 16)", make_regions},
    {"sliding", "steady sliding of an unforced scene (A0 = 0): equilibrium, eigenvalues, Hopf points", make_sliding},
    {"lyapunov", "Lyapunov exponents of a one-mass scene: the spectrum from the exact Jacobians, QR each period", make_lyapunov},
    {"basins", "basins of attraction over two initial-state coordinates: each start labelled by its solved attractor (multithreaded)", make_basins},
    {"study", "many regions or atlas runs over a grid or a sample of parameters, on threads or a Dask cluster; resumable", make_study},
};

}  // namespace stickslip::cli
