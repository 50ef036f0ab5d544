// stickslip continue: the branch of a structure in one parameter, ended by events.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "branch_output.hpp"
#include "commands.hpp"
#include "no_contact_output.hpp"
#include "numbers.hpp"
#include "output.hpp"
#include "output_file.hpp"
#include "progress.hpp"
#include "scene.hpp"
#include "self_excited_output.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/error.hpp"

namespace stickslip::cli {

namespace {

nlohmann::json run_options(const ContinuationOptions& o, const SolveOptions& seed) {
  return {{"continuation", options_json(o)}, {"seed", options_json(seed)}};
}

class Continue : public Command {
 public:
  explicit Continue(CLI::App& app) {
    sub_ = app.add_subcommand("continue", "pseudo-arclength continuation of a structure until events end it");
    scene_.add_to(*sub_);
    sub_->add_option("--structure", structure_, "mapping structure, e.g. 201")->required();
    add_number(*sub_, "--from", from_, "start value of the parameter")->required();
    sub_->add_option("--param", param_, "the continued parameter: " + param_names() + " (default omega)");
    add_number(*sub_, "--to", to_, "stop at this value (a range-end)");
    sub_->add_option("--direction", direction_, "up, down or both (default both)")->check(CLI::IsMember({"up", "down", "both"}));
    add_number(*sub_, "--tol", tol_, "event location tolerance in the parameter (default 1e-10)");
    sub_->add_option("--solver", solver_, "corrector: newton (default) or ceres")->check(CLI::IsMember({"newton", "ceres"}));
    add_integer(*sub_, "--periods", periods_, "excitation periods N of the orbit (default 1)")->check(CLI::Range(1, 4096));
    add_numbers(*sub_, "--guess", guess_, 2, "first switching point X,PHASE at the start");
    sub_->add_option("--csv", csv_, "write the branch: value, stability, eigenvalues, switching points");
    sub_->add_option("--plot", plot_, "draw Fig. 13 (switching phases, displacements) and Fig. 14 (eigenvalues) panels; unforced: amplitude and period");
    plot_flags_.add_to(*sub_, "the parameter", "the switching displacement; unforced: the amplitude");
  }

  int run() override {
    if (!sub_->parsed()) return -1;
    const Param param = parameter_option("continue", "--param", param_);
    const PlotOptions plot = plot_flags_.resolve("continue");
    Scene scene = scene_.resolve("continue", {{param, "--param " + param_ + " --from " + num(from_, 17)}});
    ContinuationOptions o;
    o.param = param;
    o.direction = direction_ == "up" ? Direction::up : direction_ == "down" ? Direction::down : Direction::both;
    if (sub_->count("--tol")) {
      if (!(tol_ > 0.0 && tol_ < 1.0)) throw InputError("continue: --tol " + num(tol_) + " must be in (0, 1)");
      o.tolerance = tol_;
    }
    if (sub_->count("--to")) {
      if (!std::isfinite(to_) || to_ == from_) throw InputError("continue: --to " + num(to_) + " must be finite and differ from --from");
      if ((to_ < from_ && o.direction == Direction::up) || (to_ > from_ && o.direction == Direction::down))
        throw InputError("continue: --to " + num(to_) + " lies " + (to_ < from_ ? "below" : "above") + " --from " + num(from_) +
                         ", against --direction " + direction_ + " (use --direction " + (to_ < from_ ? "down" : "up") + " or both)");
      (to_ > from_ ? o.upper_bound : o.lower_bound) = to_;
    }
    o.corrector = solver_ == "ceres" ? SolverKind::ceres : SolverKind::newton;
    if (structure_ == "NM")
      return continue_no_contact_command(scene, scene_.json(), param, from_, o.lower_bound, o.upper_bound, o.tolerance, guess_, periods_);
    const Structure s = Structure::parse(structure_, periods_);
    SolveOptions seed;
    seed.solver = o.corrector;
    if (guess_.size() == 2) seed.guess = Eigen::Vector2d(guess_[0], guess_[1]);
    ProgressReport progress("continue");
    o.progress = progress.callback();
    seed.progress = progress.callback();
    scene.params.set(param, from_);
    const Branch b = continue_branch(s, scene.params, o, seed);
    progress.finish();
    if (interrupted())
      return report_interrupted("continue", b.ok() ? "after " + std::to_string(b.points.size()) + " branch points" : "while seeding");
    if (!b.ok()) {
      if (scene_.json()) std::cout << with_provenance({{"structure", s.str()}, {"param", param_}, {"reason", b.reason}}, scene.params, run_options(o, seed)).dump(2) << '\n';
      std::cerr << "stickslip continue: " << b.reason << '\n';
      return 1;
    }
    if (!csv_.empty()) write_branch_csv(csv_, b);
    if (!plot_.empty()) {
      const std::string title = "P_{" + s.str() + "}: its branch in " + param_ + " from " + num(from_) + "\n" + scene_title(scene.params, {param});
      const std::string why = scene.params.A0 == 0.0 ? plot_unforced_branch(plot_, b, title, plot)
                                                     : plot_branches(plot_, {b}, std::string(param_name(b.param)), title, Panels::all, plot);
      if (!why.empty()) {
        std::cerr << "stickslip continue: --plot " << plot_ << ": " << why << '\n';
        return 1;
      }
    }
    if (scene_.json()) std::cout << with_provenance(branch_json(b), scene.params, run_options(o, seed)).dump(2) << '\n';
    else print_branch(std::cout, b);
    return 0;
  }

 private:
  CLI::App* sub_ = nullptr;
  SceneOptions scene_;
  PlotFlags plot_flags_;
  std::string structure_, param_ = "omega", direction_ = "both", solver_ = "newton", csv_, plot_;
  double from_ = 0.0, to_ = 0.0, tol_ = 1e-10;
  int periods_ = 1;
  std::vector<double> guess_;
};

}  // namespace

std::unique_ptr<Command> add_continue(CLI::App& app) { return std::make_unique<Continue>(app); }

}  // namespace stickslip::cli
