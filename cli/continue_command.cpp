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
#include "plot_text.hpp"
#include "progress.hpp"
#include "scene.hpp"
#include "self_excited_output.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/error.hpp"
#include "stickslip/run.hpp"
#include "system_solve.hpp"

namespace stickslip::cli {

namespace {

// Why a continued branch holds only its start (empty when it took a step): each end's brief.
std::string no_step_reason(const Branch& b) {
  if (b.points.size() > 1) return "";
  std::string why = "no step from the start " + std::string(param_name(b.param)) + " = " + num(b.params.get(b.param), 17) + "; ";
  for (std::size_t i = 0; i < b.ends.size(); ++i) why += (i ? "; " : "") + b.ends[i].brief();
  return why;
}

nlohmann::json run_options(const ContinuationOptions& o, const SolveOptions& seed) {
  return {{"continuation", options_json(o)}, {"seed", options_json(seed)}};
}

class Continue : public Command {
 public:
  explicit Continue(CLI::App& sub) : sub_(&sub) {
    scene_.add_to(*sub_);
    sub_->add_option("--structure", structure_, "mapping structure, e.g. 201 (default: the scene's [orbit] structure)");
    add_number(*sub_, "--from", from_, "start value of the parameter (default: its value in the scene)");
    sub_->add_option("--param", param_, "the continued parameter: " + param_names() + " (default omega)");
    add_number(*sub_, "--to", to_, "stop at this value (a range-end)");
    sub_->add_option("--direction", direction_, "up, down or both (default both)")->check(CLI::IsMember({"up", "down", "both"}));
    add_number(*sub_, "--tol", tol_, "event location tolerance in the parameter (default " + num(ContinuationOptions{}.tolerance) + ")");
    sub_->add_option("--solver", solver_, "corrector: newton (default) or ceres")->check(CLI::IsMember({"newton", "ceres"}));
    add_integer(*sub_, "--periods", periods_, "excitation periods N of the orbit (default: the scene's, " + std::to_string(Scene{}.periods) + ")", 1, 4096)->check(CLI::Range(1, 4096));
    add_numbers(*sub_, "--guess", guess_, 2, "first switching point X,PHASE at the start");
    sub_->add_option("--restart", restart_, "FILE:LABEL: start at a labelled point (EP1, LP1, ...) of a branch written by continue --json or atlas --json");
    sub_->add_flag("--switch", switch_,
                   "with --restart: switch branches at the label: at PD onto the doubled orbit, at an EP of a structural event onto "
                   "the structure beyond, at LP back from the fold (default: continue the label's own branch both ways)");
    sub_->add_option("--csv", csv_, "write the branch: value, stability, eigenvalues, switching points");
    sub_->add_option("--plot", plot_, "draw Fig. 13 (switching phases, displacements) and Fig. 14 (eigenvalues) panels; unforced: amplitude and period");
    plot_flags_.add_to(*sub_, "the parameter", "the switching displacement; unforced: the amplitude");
    sub_->add_option("--measure", measure_name_, "with --plot: draw this orbit measure (the JSON's \"measures\" key) instead of the switching "
                                                 "displacements: " + measure_names());
  }

  int run() override {
    if (!sub_->parsed()) return -1;
    plot_options_ = plot_flags_.resolve("continue");
    if (sub_->count("--measure")) {
      measure_ = &measure_choice("continue", measure_name_);
      if (plot_.empty()) throw InputError("continue: --measure " + measure_name_ + " is a choice of the figure; it needs --plot FILE");
    }
    if (switch_ && restart_.empty()) throw InputError("continue: --switch needs --restart FILE:LABEL (the label to switch at)");
    if (scene_.has_file() && restart_.empty())
      if (const Scene file = scene_.read(true); file.several) return several(*file.several);
    if (!restart_.empty()) {
      const std::string file = restart_.substr(0, restart_.rfind(':'));
      if (restart_.rfind(':') != std::string::npos && is_system_branch(file)) {
        if (switch_) throw InputError("continue: --switch is not available for branches of several masses yet (a plain --restart is)");
        if (measure_) throw InputError("continue: --measure does not apply to branches of several masses yet");
        return restart_several();
      }
      return restart();
    }
    Scene scene = resolve();
    const ContinuationOptions file_options = continuation_options(scene);
    const Param param = file_options.param;
    const std::string text = scene.structure ? *scene.structure : "";
    if (text.empty()) throw InputError("continue: --structure is required (e.g. --structure 201), or [orbit] structure in the scene");
    if (text == "sliding") return continue_sliding_command(scene, scene_.json(), file_options);
    if (text == "NM") {
      const std::vector<double> guess = scene.guess ? *scene.guess : std::vector<double>{};
      return continue_no_contact_command(scene, scene_.json(), param, scene.params.get(param), file_options.lower_bound,
                                         file_options.upper_bound, file_options.tolerance, guess, scene.periods);
    }
    ContinueRun r = continue_run(scene);
    ProgressReport progress("continue");
    r.options.progress = progress.callback();
    r.seed.progress = progress.callback();
    const Branch b = continue_branch(r.structure, r.params, r.options, r.seed);
    progress.finish();
    return report(b, r);
  }

 private:
  // A scene of several masses: the n-DOF branch (cli/system_solve.cpp).
  int several(const SystemScene& sc) const {
    for (const char* opt : {"--guess", "--solver", "--measure"})
      if (sub_->count(opt)) throw InputError(std::string("continue: ") + opt + " does not apply to a scene of several masses yet");
    if (const std::string o = scene_.first_override(); !o.empty())
      throw InputError("continue: " + o + " does not apply to a scene of several masses (its values are in [system] and [[contact]]; continue one with --param)");
    SystemContinueRequest rq;
    rq.structure = structure_;
    rq.param = param_;
    if (sub_->count("--periods")) {
      if (structure_.empty()) throw InputError("continue: --periods " + std::to_string(periods_) + " needs --structure (without it the simulated steady state gives N)");
      rq.periods = periods_;
    }
    if (sub_->count("--from")) rq.from = from_;
    if (sub_->count("--to")) rq.to = to_;
    if (sub_->count("--direction")) rq.direction = direction_ == "up" ? Direction::up : direction_ == "down" ? Direction::down : Direction::both;
    if (sub_->count("--tol")) rq.tolerance = tol_;
    rq.csv = csv_;
    rq.plot = plot_;
    rq.plot_options = plot_options_;
    return continue_several(sc, scene_.path(), rq, scene_.json());
  }

  // From a label of a branch of several masses: its system, parameter and orbit from the file.
  int restart_several() const {
    for (const char* flag : {"--structure", "--from", "--periods", "--guess", "--solver"})
      if (sub_->count(flag)) throw InputError(std::string("continue: --restart takes the structure, system and start from its file; leave out ") + flag);
    if (const std::string given = scene_.first_given(); !given.empty())
      throw InputError("continue: --restart takes the structure, system and start from its file; leave out " + given);
    const auto colon = restart_.rfind(':');
    const std::string file = restart_.substr(0, colon);
    if (colon == 0 || colon + 1 == restart_.size()) throw InputError("continue: --restart " + restart_ + " must be FILE:LABEL, e.g. branch.json:EP2");
    SystemContinueRequest rq;
    if (sub_->count("--direction")) rq.direction = direction_ == "up" ? Direction::up : direction_ == "down" ? Direction::down : Direction::both;
    if (sub_->count("--tol")) rq.tolerance = tol_;
    if (sub_->count("--to")) rq.to = to_;
    if (sub_->count("--param") && param_ != nlohmann::json::parse(std::ifstream(file)).value("param", std::string()))
      throw InputError("continue: --param " + param_ + " differs from the branch's parameter in " + file);
    rq.csv = csv_;
    rq.plot = plot_;
    rq.plot_options = plot_options_;
    return stickslip::cli::restart_several(file, restart_.substr(colon + 1), rq, scene_.json());
  }

  // From a labelled point of a branch output: its structure, parameters and orbit, continued with
  // the options given here ([continue]'s defaults otherwise).
  int restart() const {
    const auto colon = restart_.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == restart_.size())
      throw InputError("continue: --restart " + restart_ + " must be FILE:LABEL, e.g. branch.json:EP2");
    for (const char* flag : {"--structure", "--from", "--periods", "--guess"})
      if (sub_->count(flag)) throw InputError(std::string("continue: --restart takes the structure, parameters and start from its file; leave out ") + flag);
    if (const std::string given = scene_.first_given(); !given.empty())
      throw InputError("continue: --restart takes the structure, parameters and start from its file; leave out " + given);
    const RestartPoint rp = read_restart(restart_.substr(0, colon), restart_.substr(colon + 1));
    if (sub_->count("--param") && parameter_option("continue", "--param", param_) != rp.param)
      throw InputError("continue: --param " + param_ + " differs from the branch's parameter " + std::string(param_name(rp.param)) + " in " +
                       restart_.substr(0, colon));
    Scene scene;
    scene.params = rp.params;
    scene.continuation = settings(ContinueSettings{.param = rp.param});
    if (switch_ && rp.no_contact) throw InputError("continue: --switch at " + rp.label + ", a label of an NM branch: no switch there (leave out --switch)");
    if (switch_ && sub_->count("--direction")) throw InputError("continue: --switch decides the direction; leave out --direction " + direction_);
    if (rp.no_contact) return restart_no_contact(rp, scene);
    ContinueRun r{rp.structure, rp.params, continuation_options(scene), SolveOptions{}};
    r.options.start_on_event = true;  // a label is often an end: an event
    ProgressReport progress("continue");
    r.options.progress = progress.callback();
    const EquationSystem sys(rp.structure, rp.params);
    const Branch b = switch_ ? switch_branch(sys, rp.unknowns, switch_start(rp), r.options) : continue_from(sys, rp.unknowns, r.options);
    progress.finish();
    r.structure = b.structure;
    if (b.ok()) r.params = b.params;
    return report(b, r);
  }

  // An NM label: its orbit, checked in the NM equations, continued from there both ways.
  int restart_no_contact(const RestartPoint& rp, const Scene& scene) const {
    const std::string file = "restart " + restart_.substr(0, restart_.rfind(':'));
    if (rp.domain != 1 && rp.domain != 2) throw InputError(file + ": label " + rp.label + "'s NM domain " + std::to_string(rp.domain) + " must be 1 or 2");
    const NoContactSystem sys(rp.params, rp.domain, rp.periods);
    const Eigen::Vector2d z(rp.unknowns[0], rp.unknowns[1]);
    Eigen::Vector2d res;
    sys.residual(z, res);
    const double scaled = res.norm() / (1.0 + z.norm());
    if (!(scaled <= kRestartResidual))
      throw InputError(file + ": label " + rp.label + "'s orbit does not solve the NM equations there (scaled residual " + num(scaled, 3) +
                       ", above " + num(kRestartResidual, 3) + ")");
    if (scene.continuation->direction.value_or(Direction::both) != Direction::both)
      throw InputError("continue: --direction " + direction_ + ": an NM branch is continued both ways from " + rp.label +
                       " (NM continuation has no one-way mode); leave out --direction, bound it with --to");
    const ContinuationOptions o = continuation_options(scene);
    return continue_no_contact_from(rp.params, scene_.json(), rp.param, rp.domain, rp.periods, z, o.lower_bound, o.upper_bound, o.tolerance);
  }

  // The options given here over the run file's settings `s`.
  ContinueSettings settings(ContinueSettings s) const {
    if (sub_->count("--to")) s.to = to_;
    if (sub_->count("--direction")) s.direction = direction_ == "up" ? Direction::up : direction_ == "down" ? Direction::down : Direction::both;
    if (sub_->count("--tol")) {
      check_option("continue", "--tol", tol_, ContinuationOptions{.tolerance = tol_});
      s.tol = tol_;
    }
    if (sub_->count("--solver")) s.solver = solver_ == "ceres" ? SolverKind::ceres : SolverKind::newton;
    return s;
  }

  // The scene with the command's options over the run file's: the structure, its N and guess
  // over [orbit] (a structure given here drops the scene's guess, which was for its own),
  // --from over the parameter's value, the rest over [continue].
  Scene resolve() const {
    // Without a scene the start would be the built-in scene's value, which nobody chose.
    if (!scene_.has_file() && !sub_->count("--from"))
      throw InputError("continue: --from is required (the start value of the parameter), or --scene with the start in [parameters]");
    Scene file = scene_.read();
    ContinueSettings& c = file.continuation ? *file.continuation : file.continuation.emplace();
    if (sub_->count("--param")) c.param = parameter_option("continue", "--param", param_);
    const Param param = c.param.value_or(ContinuationOptions{}.param);
    std::vector<OwnedParam> owned;
    if (sub_->count("--from")) owned.push_back({param, "--param " + std::string(param_name(param)) + " --from " + num(from_, 17)});
    Scene scene = scene_.resolve("continue", owned, &file);
    if (sub_->count("--from")) {
      scene.params.set(param, from_);
      scene.params.validate();
    }
    if (!structure_.empty()) {
      scene.structure = structure_;
      scene.guess.reset();
    }
    if (sub_->count("--periods")) scene.periods = periods_;
    if (guess_.size() == 2) scene.guess = guess_;
    scene.continuation = settings(*scene.continuation);
    return scene;
  }

  int report(const Branch& b, const ContinueRun& r) const {
    if (interrupted())
      return report_interrupted("continue", b.ok() ? "after " + std::to_string(b.points.size()) + " branch points" : "while seeding");
    // A branch of its start alone is no branch: each direction ended before its first step.
    const std::string reason = b.ok() ? no_step_reason(b) : b.reason;
    if (!reason.empty()) {
      if (scene_.json())
        std::cout << with_provenance({{"structure", r.structure.str()}, {"param", std::string(param_name(b.param))}, {"reason", reason}},
                                     r.params, run_options(r.options, r.seed))
                         .dump(2)
                  << '\n';
      std::cerr << "stickslip continue: " << reason << '\n';
      return 1;
    }
    if (!csv_.empty()) write_branch_csv(csv_, b, provenance(r.params, run_options(r.options, r.seed)));
    if (!plot_.empty()) {
      const std::string pn(param_name(b.param));
      const std::string title = "P_{" + structure_text(r.structure.str()) + "}: its branch in " + param_text(pn) + " from " + num(r.params.get(b.param)) + "\n" +
                                scene_title(r.params, {b.param});
      if (r.params.A0 == 0.0 && measure_)
        throw InputError("continue: --measure " + measure_name_ + ": an unforced branch's figure draws its amplitude and period; leave out --measure");
      const std::string why = r.params.A0 == 0.0 ? plot_unforced_branch(plot_, b, title, plot_options_)
                                                 : plot_branches(plot_, {b}, pn, title, Panels::all, plot_options_, measure_);
      if (!why.empty()) {
        std::cerr << "stickslip continue: --plot " << plot_ << ": " << why << '\n';
        return 1;
      }
    }
    if (scene_.json()) std::cout << with_provenance(branch_json_with_accuracy(b), r.params, run_options(r.options, r.seed)).dump(2) << '\n';
    else print_branch(std::cout, b);
    return 0;
  }

  CLI::App* sub_ = nullptr;
  SceneOptions scene_;
  PlotFlags plot_flags_;
  PlotOptions plot_options_;
  std::string structure_, param_, direction_, solver_, csv_, plot_, restart_, measure_name_;
  const MeasureChoice* measure_ = nullptr;  // --measure: fig13's lower panel
  double from_ = 0.0, to_ = 0.0, tol_ = 0.0;
  int periods_ = 1;
  bool switch_ = false;
  std::vector<double> guess_;
};

}  // namespace

std::unique_ptr<Command> make_continue(CLI::App& sub) { return std::make_unique<Continue>(sub); }

}  // namespace stickslip::cli
