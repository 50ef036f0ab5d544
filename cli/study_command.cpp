// study: many runs over a grid or a sample of parameters. The study is the Python package's
// stickslip.studies (one implementation for the program and the module, docs/studies.md); this
// runs it with the interpreter the module was built for, handing over every argument.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <unistd.h>
#include <vector>

#include "commands.hpp"

namespace stickslip::cli {

namespace {

#ifdef STICKSLIP_PYTHON
// The package's parent directory: the install's when this program runs from an install (its
// prefix's STICKSLIP_PYTHON_INSTALL_DIR holds stickslip/studies.py), else the build tree's.
std::string package_parent() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path rel = fs::path(STICKSLIP_PYTHON_INSTALL_DIR).parent_path();
  if (!ec) {
    const fs::path installed = rel.is_absolute() ? rel : exe.parent_path().parent_path() / rel;
    if (exe.parent_path().filename() == fs::path(STICKSLIP_BINDIR).filename() && fs::is_regular_file(installed / "stickslip" / "studies.py", ec))
      return installed.string();
  }
  return STICKSLIP_PYTHON_BUILD_DIR;
}
#endif

class Study : public Command {
 public:
  explicit Study(CLI::App& sub) : sub_(sub) {
#ifdef STICKSLIP_PYTHON
    sub.set_help_flag();  // --help is the study's own (argparse's), handed over with the rest
#endif
    sub.allow_extras();
    sub.prefix_command();
  }

  int run() override {
#ifndef STICKSLIP_PYTHON
    (void)sub_;
    std::cerr << "stickslip: study: this program was built without the Python module (STICKSLIP_BUILD_PYTHON=OFF or no "
                 "pybind11); study runs in it\n";
    return 2;
#else
    const std::string parent = package_parent();
    const char* old = std::getenv("PYTHONPATH");
    ::setenv("PYTHONPATH", (old && *old ? parent + ":" + old : parent).c_str(), 1);
    // Not -m stickslip.studies: the package imports it, and runpy warns about running an imported
    // module. sys.path[0] is the working directory, which must not lend its own stickslip/.
    const std::string code =  // the program's one line, not a traceback, where the module is missing
        "import sys\n"
        "del sys.path[0]\n"
        "try:\n"
        "    from stickslip.studies import main\n"
        "except ImportError as e:\n"
        "    import os\n"
        "    where = os.environ['PYTHONPATH'].split(':')[0]\n"
        "    print(f'stickslip: study: the Python module is not in {where} ({e}); build the stickslip_python target or install it', file=sys.stderr)\n"
        "    sys.exit(2)\n"
        "sys.exit(main(sys.argv[1:]))\n";
    std::vector<std::string> words{STICKSLIP_PYTHON, "-c", code};
    for (const std::string& w : sub_.remaining()) words.push_back(w);
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    std::cout.flush();
    ::execv(STICKSLIP_PYTHON, argv.data());
    std::cerr << "stickslip: study: cannot run the Python interpreter " << STICKSLIP_PYTHON << ": " << std::strerror(errno) << '\n';
    return 2;
#endif
  }

 private:
  CLI::App& sub_;
};

}  // namespace

std::unique_ptr<Command> make_study(CLI::App& sub) { return std::make_unique<Study>(sub); }

}  // namespace stickslip::cli
