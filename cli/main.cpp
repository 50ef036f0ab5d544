// The stickslip program: wires the library's layers to the command line (docs/guide.md).
// Exit status: 0 success; 1 no answer, or an output that could not be written (reason on stderr);
// 2 bad usage or input (one line); 130 interrupted by Ctrl-C (nothing written).
#include <CLI/CLI.hpp>
#include <iostream>
#include <string_view>
#include <vector>

#include "commands.hpp"
#include "output_file.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "stickslip/provenance.hpp"
#include "stickslip/error.hpp"

int main(int argc, char** argv) {
  using namespace stickslip::cli;
  // Named, so that "Usage:" says stickslip and not the path it was run by.
  CLI::App app{"stickslip: periodic stick-slip motions of a forced oscillator with dry friction (Luo & Gegg 2006)", "stickslip"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "stickslip " + std::string(stickslip::version()) + " (commit " +
                                        std::string(stickslip::git_commit()) + ")");
  set_command_line(argc, argv);
  // The command is the first word that names one (the program's own flags may come first:
  // `--help solve` is solve's help, with its options).
  const char* named = nullptr;
  for (int i = 1; i < argc && !named && std::string_view(argv[i]) != "--"; ++i)
    for (const CommandSpec& spec : kCommands)
      if (std::string_view(argv[i]) == spec.name) named = spec.name;
  std::unique_ptr<Command> command;
  std::string names;
  bool known = false;
  for (const CommandSpec& spec : kCommands) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.description);
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || (argc >= 2 && sub->check_name(argv[1]));
    if (named == spec.name) command = spec.make(*sub);
  }
  // A first word that is no command: name it and the commands (CLI11 would only say one is required).
  if (argc < 2 || (argv[1][0] != '-' && !known)) {
    std::cerr << "stickslip: " << (argc < 2 ? std::string("a command is required") : "unknown command \"" + std::string(argv[1]) + "\"")
              << "; the commands are " << names << " (stickslip --help)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    if (dynamic_cast<const CLI::ConversionError*>(&e)) msg += " (a number is required)";
    std::cerr << "stickslip: " << msg << '\n';
    return 2;
  }
  install_interrupt_handler();
  try {
    if (command) {
      const int rc = command->run();
      if (rc >= 0) {
        check_stdout();
        return rc;
      }
    }
  } catch (const stickslip::InputError& e) {
    std::cerr << "stickslip: " << e.what() << '\n';
    return 2;
  } catch (const OutputError& e) {
    std::cerr << "stickslip: " << e.what() << '\n';
    return 1;
  } catch (const Interrupted&) {
    std::cerr << "stickslip: interrupted; no output written\n";
    return kInterruptedStatus;
  } catch (const std::exception& e) {
    std::cerr << "stickslip: internal error: " << e.what() << '\n';
    return 1;
  }
  return 2;
}
