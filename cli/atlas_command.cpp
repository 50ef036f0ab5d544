// stickslip atlas: every branch over a range, switched automatically at every event.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "atlas_output.hpp"
#include "branch_output.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "scene.hpp"
#include "stickslip/atlas.hpp"
#include "stickslip/error.hpp"
#include "stickslip/sweep.hpp"
#include "sweep_output.hpp"

namespace stickslip::cli {

namespace {

class AtlasCommand : public Command {
 public:
  explicit AtlasCommand(CLI::App& app) {
    sub_ = app.add_subcommand("atlas", "map a whole range: every branch, switched automatically at each event");
    scene_.add_to(*sub_);
    sub_->add_option("--from", from_, "lower end of the range")->required();
    sub_->add_option("--to", to_, "upper end of the range")->required();
    sub_->add_option("--param", param_, "the parameter: " + param_names() + " (default omega)");
    sub_->add_option("--structure", structure_, "also start from this structure");
    sub_->add_option("--max-word", max_word_, "the longest structure followed, in maps (default 24)")->check(CLI::Range(1, 512));
    sub_->add_option("--tol", tol_, "event location tolerance (default 1e-10)");
    sub_->add_option("--plot", plot_dir_, "write fig12.png (sweep), fig13.png (branches), fig14.png (eigenvalues) here");
    sub_->add_option("--markdown", markdown_, "write the table in the paper's form (Markdown)");
    sub_->add_option("--csv", csv_, "write the branches as CSV");
    sub_->add_option("--compare", compare_, "the paper's table1.csv (table1-events.csv beside it): compare side by side");
  }

  int run() override {
    if (!sub_->parsed()) return -1;
    const Scene scene = scene_.resolve();
    const Param param = parameter_option("atlas", "--param", param_);
    AtlasOptions o;
    o.param = param;
    o.max_word = static_cast<std::size_t>(max_word_);
    if (sub_->count("--tol")) {
      if (!(tol_ > 0.0 && tol_ < 1.0)) throw InputError("atlas: --tol " + num(tol_) + " must be in (0, 1)");
      o.continuation.tolerance = tol_;
    }
    std::optional<ProgressReport> progress;
    progress.emplace("atlas");
    o.progress = progress->callback();
    std::optional<Structure> start;
    if (!structure_.empty()) start = Structure::parse(structure_);
    last_ = map_range(scene.params, {from_, to_}, o, start);
    const Atlas& a = last_;
    progress.reset();  // ends the bar's line before the results
    if (!markdown_.empty()) {
      std::ofstream md(markdown_);
      if (!md) throw InputError("--markdown " + markdown_ + ": cannot write the file");
      md << atlas_markdown(a);
      if (!compare_.empty()) md << "\n## Against the paper's Table 1\n\n" << comparison();
    }
    if (!csv_.empty()) write_atlas_csv(csv_, a);
    if (!plot_dir_.empty()) {
      const std::string why = draw(scene.params, a);
      if (!why.empty()) {
        std::cerr << "stickslip atlas: --plot " << plot_dir_ << ": " << why << '\n';
        return 1;
      }
    }
    if (scene_.json()) {
      nlohmann::json j = atlas_json(a);
      if (!compare_.empty()) j["comparison_markdown"] = comparison_cache_;
      std::cout << j.dump(2) << '\n';
    } else {
      print_atlas(std::cout, a);
      if (!compare_.empty()) std::cout << "\nagainst the paper's Table 1:\n" << comparison();
    }
    return 0;
  }

 private:
  std::string comparison() {
    if (comparison_cache_.empty()) {
      const auto dir = std::filesystem::path(compare_).parent_path();
      comparison_cache_ = compare_with_paper(last_, compare_, (dir / "table1-events.csv").string());
    }
    return comparison_cache_;
  }

  std::string draw(const Parameters& p, const Atlas& a) {
    std::filesystem::create_directories(plot_dir_);
    SweepOptions so;
    so.param = a.param;
    so.points = 2000;
    const auto samples = sweep(p, {a.from, a.to}, so);
    const std::string pn(param_name(a.param));
    std::string why = plot_sweep((std::filesystem::path(plot_dir_) / "fig12.png").string(), samples, pn,
                                 "Fig. 12: brute-force simulation, 2000 values");
    if (!why.empty()) return why;
    std::vector<Branch> bs;
    for (const AtlasBranch& b : a.branches) bs.push_back(b.branch);
    why = plot_branches((std::filesystem::path(plot_dir_) / "fig13.png").string(), bs, pn,
                        "Fig. 13: the atlas's branches (dashed lines: events)", Panels::switching);
    if (!why.empty()) return why;
    return plot_branches((std::filesystem::path(plot_dir_) / "fig14.png").string(), bs, pn,
                         "Fig. 14: eigenvalues of DP along the branches", Panels::eigenvalues);
  }

  CLI::App* sub_ = nullptr;
  SceneOptions scene_;
  std::string param_ = "omega", structure_, plot_dir_, markdown_, csv_, compare_, comparison_cache_;
  double from_ = 0.0, to_ = 0.0, tol_ = 1e-10;
  int max_word_ = 24;
  Atlas last_;  // the atlas run() found, which the comparison reads
};

}  // namespace

std::unique_ptr<Command> add_atlas(CLI::App& app) { return std::make_unique<AtlasCommand>(app); }

}  // namespace stickslip::cli
