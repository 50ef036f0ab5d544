// stickslip atlas: every branch over a range, switched automatically at every event.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <iostream>

#include "atlas_output.hpp"
#include "branch_output.hpp"
#include "commands.hpp"
#include "system_atlas.hpp"
#include "numbers.hpp"
#include "output.hpp"
#include "output_file.hpp"
#include "progress.hpp"
#include "scene.hpp"
#include "self_excited_output.hpp"
#include "stickslip/atlas.hpp"
#include "stickslip/error.hpp"
#include "stickslip/run.hpp"
#include "stickslip/sweep.hpp"
#include "sweep_output.hpp"

namespace stickslip::cli {

namespace {

class AtlasCommand : public Command {
 public:
  explicit AtlasCommand(CLI::App& sub) : sub_(&sub) {
    scene_.add_to(*sub_);
    add_number(*sub_, "--from", from_, "lower end of the range (or [atlas] from in the scene)");
    add_number(*sub_, "--to", to_, "upper end of the range (or [atlas] to in the scene)");
    sub_->add_option("--param", param_, "the parameter: " + param_names() + " (default omega)");
    sub_->add_option("--structure", structure_, "also start from this structure");
    add_integer(*sub_, "--max-word", max_word_, "the longest structure followed, in maps (default " + std::to_string(AtlasOptions{}.max_word) + ")", 1, 512);
    add_number(*sub_, "--tol", tol_, "event location tolerance (default " + num(AtlasOptions{}.continuation.tolerance) + ")");
    sub_->add_option("--plot", plot_dir_, "write fig12 (sweep), fig13 (branches), fig14 (eigenvalues) here");
    sub_->add_option("--format", format_, "the figures' format: png (the default), svg or pdf");
    add_integer(*sub_, "--sweep-points", sweep_points_, "the values of fig12's brute-force sweep (default 2000)", 2, 1000000);
    add_integer(*sub_, "--cloud", cloud_, "fig12 as the stroboscopic section: each sweep value's last K section points (x at the forcing "
                                          "periods' ends, from the run already made) with the branches' own over them", 1, 100000);
    sub_->add_flag("--no-sweep", no_sweep_, "leave out fig12's sweep (on numeric flows it takes 10-30 times the atlas)");
    add_numbers(*sub_, "--lambda-range", lambda_range_, 2, "C,D: fig14's range of |λ| (default: the data's, clipped at 4)");
    sub_->add_option("--markdown", markdown_, "write the table in the paper's form (Markdown)");
    sub_->add_option("--csv", csv_, "write the branches as CSV");
    plot_flags_.add_to(*sub_, "the parameter", "the switching displacement in fig12/fig13, |λ| in fig14; the amplitude unforced");
    sub_->add_option("--measure", measure_name_, "with --plot: fig13's lower panel draws this orbit measure (the JSON's \"measures\" key) "
                                                 "instead of the switching displacements: " + measure_names());
    sub_->add_option("--compare", compare_, "the paper's table1.csv (table1-events.csv beside it): compare side by side");
  }

  int run() override {
    if (!sub_->parsed()) return -1;
    if (scene_.has_file())
      if (const Scene file = scene_.read(true); file.several) return several(*file.several);
    plot_ = plot_flags_.resolve("atlas");
    if (format_ != "png" && format_ != "svg" && format_ != "pdf")
      throw InputError("atlas: --format " + format_ + ": the figures are png, svg or pdf");
    if (sweep_points_ < 2 || sweep_points_ > 1000000)
      throw InputError("atlas: --sweep-points " + std::to_string(sweep_points_) + ": fig12's sweep takes from 2 to 1000000 values");
    check_lambda_range();
    if (sub_->count("--cloud")) {
      if (cloud_ < 1 || cloud_ > 100000) throw InputError("atlas: --cloud " + std::to_string(cloud_) + ": fig12 keeps from 1 to 100000 section points a value");
      if (plot_dir_.empty() || no_sweep_) throw InputError("atlas: --cloud " + std::to_string(cloud_) + " draws fig12's sweep; it needs --plot DIR (and no --no-sweep)");
    }
    if (sub_->count("--measure")) {
      measure_ = &measure_choice("atlas", measure_name_);
      if (plot_dir_.empty()) throw InputError("atlas: --measure " + measure_name_ + " is a choice of fig13; it needs --plot DIR");
    }
    const Scene scene = resolve();
    const AtlasSettings& settings = *scene.atlas;
    if (scene.params.A0 == 0.0) {
      if (!settings.from || !settings.to) throw InputError("atlas: the range needs --from and --to (or [atlas] from, to in the scene)");
      refuse_unforced_options();
      if (!settings.param)
        std::cerr << "stickslip atlas: an unforced scene (A0 = 0) is mapped in V (omega means nothing without forcing): "
                     "--from, --to are values of V\n";
      SelfExcitedOptions so;
      so.param = settings.param.value_or(so.param);
      so.from = *settings.from;
      so.to = *settings.to;
      if (settings.tol) so.tolerance = *settings.tol;
      return self_excited_atlas_command(scene, scene_.json(), so, plot_dir_, plot_, format_);
    }
    AtlasRun r = atlas_run(scene);
    AtlasOptions& o = r.options;
    // The comparison's input is read (and checked) before anything is computed.
    std::optional<PaperTable> paper;
    if (!compare_.empty())
      paper = read_paper_table(compare_, (std::filesystem::path(compare_).parent_path() / "table1-events.csv").string());
    ProgressReport progress("atlas");
    o.progress = progress.callback();
    const Atlas a = map_range(r.params, r.range, o, r.start);
    progress.finish();
    if (a.end == AtlasEnd::stopped || interrupted())
      return report_interrupted("atlas", "after " + std::to_string(a.branches.size()) + " branches");
    const std::string comparison = paper ? compare_with_paper(a, *paper) : "";
    if (!markdown_.empty())
      write_file(markdown_, atlas_markdown(a) + (paper ? "\n## Against the paper's Table 1\n\n" + comparison : ""));
    if (!csv_.empty()) write_atlas_csv(csv_, a, provenance(r.params, options_json(o)));
    if (!plot_dir_.empty()) {
      const std::string why = draw(scene.params, a);
      if (interrupted()) return report_interrupted("atlas", "while drawing");
      if (!why.empty()) {
        std::cerr << "stickslip atlas: --plot " << plot_dir_ << ": " << why << '\n';
        return 1;
      }
    }
    if (scene_.json()) {
      nlohmann::json j = atlas_json(a);
      if (paper) j["comparison_markdown"] = comparison;
      std::cout << with_provenance(j, scene.params, options_json(o)).dump(2) << '\n';
    } else {
      print_atlas(std::cout, a);
      if (paper) std::cout << "\nagainst the paper's Table 1:\n" << comparison;
    }
    if (a.empty()) {
      std::cerr << "stickslip atlas: nothing mapped over [" << num(r.range.first) << ", " << num(r.range.second) << "]: " << nothing_mapped(a) << '\n';
      return 1;
    }
    return 0;
  }

 private:
  // A scene of several masses: n-DOF branches chained over the range (cli/system_atlas.cpp).
  int several(const SystemScene& sc) const {
    for (const char* opt : {"--structure", "--max-word", "--format", "--sweep-points", "--cloud", "--no-sweep", "--lambda-range",
                            "--markdown", "--measure", "--compare"})
      if (sub_->count(opt)) throw InputError(std::string("atlas: ") + opt + " does not apply to a scene of several masses yet (text, --json, --csv and --plot FILE do)");
    if (const std::string o = scene_.first_override(); !o.empty())
      throw InputError("atlas: " + o + " does not apply to a scene of several masses (its values are in [system] and [[contact]]; map one with --param)");
    if (!sub_->count("--from") || !sub_->count("--to")) throw InputError("atlas: a scene of several masses needs --from and --to");
    SystemAtlasRequest rq;
    rq.param = param_.empty() ? "omega" : param_;
    rq.from = from_;
    rq.to = to_;
    if (sub_->count("--tol")) rq.tolerance = tol_;
    rq.csv = csv_;
    rq.plot = plot_dir_;  // one figure, a file
    rq.plot_options = plot_flags_.resolve("atlas");
    return atlas_several(sc, scene_.path(), rq, scene_.json());
  }

  // The scene with the command's options over the run file's [atlas] table.
  Scene resolve() const {
    Scene file = scene_.read();
    AtlasSettings& a = file.atlas ? *file.atlas : file.atlas.emplace();
    if (sub_->count("--param")) a.param = parameter_option("atlas", "--param", param_);
    if (sub_->count("--from")) a.from = from_;
    if (sub_->count("--to")) a.to = to_;
    if (!structure_.empty()) a.structure = structure_;
    if (sub_->count("--max-word")) {
      check_option("atlas", "--max-word", max_word_, AtlasOptions{.max_word = static_cast<std::size_t>(std::max(max_word_, 0))});
      a.max_word = max_word_;
    }
    if (sub_->count("--tol")) {
      AtlasOptions o;
      o.continuation.tolerance = tol_;
      check_option("atlas", "--tol", tol_, o);
      a.tol = tol_;
    }
    // An unforced scene is mapped in V by default (Ω means nothing there).
    const bool unforced = !a.param && scene_.resolve("atlas", {}, &file).params.A0 == 0.0;
    const Param param = a.param.value_or(unforced ? Param::V : AtlasOptions{}.param);
    const std::string name(param_name(param));
    auto value = [](const std::optional<double>& v) { return v ? num(*v, 17) : std::string("?"); };
    return scene_.resolve("atlas", {{param, "--param " + name + " --from " + value(a.from) + " --to " + value(a.to)}}, &file);
  }

  // The options the self-excited diagram has no use for are refused, not dropped.
  void refuse_unforced_options() const {
    for (const char* flag : {"--csv", "--markdown", "--compare", "--structure", "--max-word", "--sweep-points", "--no-sweep", "--lambda-range", "--measure", "--cloud"})
      if (sub_->count(flag))
        throw InputError("atlas: " + std::string(flag) + " is not available for unforced scenes (A0 = 0): their diagram is written by --json, --plot and the text");
  }

  // Why an atlas found no branch and no stretch without contact, in one line.
  static std::string nothing_mapped(const Atlas& a) {
    if (!a.unresolved.empty()) {
      const Unresolved& u = a.unresolved.front();
      std::string e = u.evidence.substr(0, 300);
      return "no branch was found; " + u.what + " on (" + num(u.low, 8) + ", " + num(u.high, 8) + "): " + e +
             (a.unresolved.size() > 1 ? " (and " + std::to_string(a.unresolved.size() - 1) + " more unresolved stretches)" : "");
    }
    return a.notes.empty() ? "no simulation settled and no branch was found" : "no branch was found; " + a.notes.front().substr(0, 300);
  }

  std::string draw(const Parameters& p, const Atlas& a) {
    std::error_code ec;
    std::filesystem::create_directories(plot_dir_, ec);
    if (ec) throw OutputError("cannot write " + plot_dir_ + ": " + ec.message());
    const std::string pn(param_name(a.param));
    std::vector<Branch> bs;
    for (const AtlasBranch& b : a.branches) bs.push_back(b.branch);
    const std::string scene = "\n" + scene_title(p, {a.param});
    // Each figure's data kept in a directory of its own under --keep-plot-data.
    auto kept = [&](const char* fig) {
      PlotOptions o = plot_;
      if (!o.keep_dir.empty()) o.keep_dir = (std::filesystem::path(o.keep_dir) / fig).string();
      return o;
    };
    const auto file = [&](const char* fig) { return (std::filesystem::path(plot_dir_) / (fig + ("." + format_))).string(); };
    if (!no_sweep_) {
      SweepOptions so;
      so.param = a.param;
      so.points = sweep_points_;
      so.cloud = sub_->count("--cloud") ? cloud_ : 0;  // the section points of each run, no further simulation
      const std::string values = std::to_string(sweep_points_) + "-value";
      ProgressReport progress("atlas: the " + values + " sweep for fig12");
      so.progress = progress.callback();
      const SweepResult sw = sweep(p, {a.from, a.to}, so);
      progress.finish();
      if (sw.end == SweepEnd::stopped) return "interrupted";
      const std::string clouds = so.cloud ? ", the last " + std::to_string(so.cloud) + " stroboscopic points of each, the branches over them" : "";
      const std::string why = plot_sweep(file("fig12"), sw.samples, pn, "Fig. 12: brute-force simulation, " + std::to_string(sweep_points_) +
                                         " values" + clouds + scene, event_marks(bs), kept("fig12"), so.cloud ? &bs : nullptr);
      if (!why.empty()) return why;
    }
    const std::string what = measure_ ? std::string("switching phases and ") + measure_->label : std::string("switching phases and displacements");
    const std::string why = plot_branches(file("fig13"), bs, pn, "Fig. 13: " + what + " of the atlas's branches" + scene,
                                          Panels::switching, kept("fig13"), measure_);
    if (!why.empty()) return why;
    // --yrange is fig12's and fig13's (the displacement); fig14's is --lambda-range.
    PlotOptions eig = kept("fig14");
    eig.yrange.reset();
    if (lambda_range_.size() == 2) eig.yrange = std::array<double, 2>{lambda_range_[0], lambda_range_[1]};
    return plot_branches(file("fig14"), bs, pn, "Fig. 14: eigenvalues of DP along the branches" + scene, Panels::eigenvalues, eig);
  }

  // --lambda-range C,D: two finite numbers, C < D (as --yrange).
  void check_lambda_range() const {
    if (lambda_range_.size() != 2) return;
    const double c = lambda_range_[0], d = lambda_range_[1];
    if (!(std::isfinite(c) && std::isfinite(d) && c < d))
      throw InputError("atlas: --lambda-range " + num(c) + "," + num(d) + ": two finite numbers C,D with C < D");
  }

  CLI::App* sub_ = nullptr;
  SceneOptions scene_;
  PlotFlags plot_flags_;
  PlotOptions plot_;
  std::string param_, structure_, plot_dir_, markdown_, csv_, compare_, measure_name_, format_ = "png";
  const MeasureChoice* measure_ = nullptr;  // --measure: fig13's lower panel
  int sweep_points_ = 2000, cloud_ = 0;
  bool no_sweep_ = false;
  std::vector<double> lambda_range_;
  double from_ = 0.0, to_ = 0.0, tol_ = 0.0;
  int max_word_ = 0;
};

}  // namespace

std::unique_ptr<Command> make_atlas(CLI::App& sub) { return std::make_unique<AtlasCommand>(sub); }

}  // namespace stickslip::cli
