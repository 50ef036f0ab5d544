// stickslip sweep: brute-force simulation over a range (the paper's Fig. 12).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "numbers.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "plot.hpp"
#include "scene.hpp"
#include "stickslip/error.hpp"
#include "stickslip/structure.hpp"
#include "stickslip/sweep.hpp"
#include "sweep_output.hpp"
#include "system_sweep.hpp"

namespace stickslip::cli {

namespace {

class Sweep : public Command {
 public:
  explicit Sweep(CLI::App& sub) : sub_(&sub) {
    scene_.add_to(*sub_);
    add_number(*sub_, "--from", from_, "lower end of the range")->required();
    add_number(*sub_, "--to", to_, "upper end of the range")->required();
    add_integer(*sub_, "--points", points_, "number of values M (default " + std::to_string(SweepOptions{}.points) + ")", 1, 10000000);
    sub_->add_option("--param", param_, "the swept parameter: " + param_names() + " (default omega)");
    add_integer(*sub_, "--threads", threads_, "worker threads (default: all hardware threads)", 0, 1024);
    add_number(*sub_, "--periods", periods_, "simulated periods at most per value: excitation periods, unforced free-oscillation periods (default " +
               num(SweepOptions{}.periods) + "; stops once settled)");
    add_integer(*sub_, "--cloud", cloud_, "keep each value's last K stroboscopic section points (JSON; the plot draws the unsettled ones as grey dots)", 0, 100000);
    sub_->add_flag("--lyapunov", lyapunov_, "also the largest Lyapunov exponent per value (lyapunov's default window; the plot's third panel)");
    sub_->add_option("--csv", csv_, "write value, structure, N and the switching points");
    sub_->add_option("--plot", plot_, "draw switching phases and displacements against the parameter (Fig. 12)");
    sub_->add_option("--measure", measure_, "scenes of several masses: what the plot draws of each DOF at the stroboscopic section, x (default) or v")
        ->check(CLI::IsMember({"x", "v"}));
    plot_flags_.add_to(*sub_, "the parameter", "the switching displacement");
  }

  int run() override {
    if (!sub_->parsed()) return -1;
    if (scene_.has_file())
      if (const Scene file = scene_.read(true); file.several) return several(*file.several);
    if (sub_->count("--measure")) throw InputError("sweep: --measure applies to scenes of several masses ([system]); one mass: the plot draws x");
    const Param param = parameter_option("sweep", "--param", param_);
    const PlotOptions plot = plot_flags_.resolve("sweep");
    const Scene scene = scene_.resolve("sweep", {{param, "--param " + param_ + " --from " + num(from_, 17) + " --to " + num(to_, 17)}});
    if (scene.params.A0 == 0.0 && param == Param::omega)
      throw InputError("sweep: --param omega on an unforced scene (A0 = 0) changes nothing (no forcing): sweep V, s, vs, d, c, ...");
    SweepOptions o;
    o.param = param;
    check_option("sweep", "--points", std::to_string(points_), SweepOptions{.points = points_});
    check_option("sweep", "--threads", std::to_string(threads_), SweepOptions{.threads = threads_});
    o.points = points_;
    o.threads = threads_;
    o.periods = periods_;
    check_option("sweep", "--cloud", std::to_string(cloud_), SweepOptions{.cloud = cloud_});
    o.cloud = cloud_;
    o.lyapunov = lyapunov_;
    const auto t0 = std::chrono::steady_clock::now();
    ProgressReport progress("sweep");
    o.progress = progress.callback();
    const SweepResult result = sweep(scene.params, {from_, to_}, o);
    progress.finish();
    if (result.end == SweepEnd::stopped)
      return report_interrupted("sweep", "after " + std::to_string(result.simulated) + " of " + std::to_string(points_) + " values");
    const std::vector<SweepSample>& samples = result.samples;
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!csv_.empty()) write_sweep_csv(csv_, samples, param_, provenance(scene.params, options_json(o)));
    if (!plot_.empty()) {
      const std::string why = plot_sweep(plot_, samples, param_,
                                         "brute-force simulation (" + std::to_string(points_) + " values)\n" + scene_title(scene.params, {param}), {}, plot);
      if (!why.empty()) {
        std::cerr << "stickslip sweep: --plot " << plot_ << ": " << why << '\n';
        return 1;
      }
    }
    if (scene_.json()) {
      std::cout << with_provenance(sweep_json(samples, param_), scene.params, options_json(o)).dump(2) << '\n';
    } else {
      std::cout << "sweep of " << param_ << " over [" << num(from_) << ", " << num(to_) << "]: " << samples.size()
                << " simulations in " << fixed(ms, 0) << " ms\n"
                << "runs of one steady state (value range, samples, structure):\n";
      for (const auto& r : sweep_runs(samples))
        std::cout << "  [" << num(r.low, 8) << ", " << num(r.high, 8) << "]  " << r.count << "  " << r.label << '\n';
      if (lyapunov_) std::cout << lyapunov_summary(samples) << '\n';
    }
    return nothing_settled(samples, o.periods);
  }

  // A sweep where no simulation settled found no answer (exit 1, with the reason).
  static int nothing_settled(const std::vector<SweepSample>& samples, double periods) {
    for (const SweepSample& q : samples)
      if (q.steady.kind != SteadyKind::unsettled) return 0;
    std::cerr << "stickslip sweep: none of the " << samples.size() << " simulations settled within " << num(periods)
              << " periods (--periods sets the length)\n";
    return 1;
  }

 private:
  // A scene of several masses: the n-DOF simulator at each value (cli/system_sweep.cpp).
  int several(const SystemScene& sc) const {
    if (lyapunov_) throw InputError("sweep: --lyapunov does not apply to a scene of several masses yet");
    if (const std::string o = scene_.first_override(); !o.empty())
      throw InputError("sweep: " + o + " does not apply to a scene of several masses (its values are in [system] and [[contact]]; sweep one with --param)");
    SystemSweepRequest rq;
    rq.param = param_;
    rq.from = from_;
    rq.to = to_;
    check_option("sweep", "--points", std::to_string(points_), SweepOptions{.points = points_});
    check_option("sweep", "--threads", std::to_string(threads_), SweepOptions{.threads = threads_});
    check_option("sweep", "--cloud", std::to_string(cloud_), SweepOptions{.cloud = cloud_});
    rq.options.points = points_;
    rq.options.threads = threads_;
    rq.options.periods = periods_;
    rq.options.cloud = cloud_;
    rq.measure = measure_;
    rq.csv = csv_;
    rq.plot = plot_;
    rq.plot_options = plot_flags_.resolve("sweep");
    return sweep_several(sc, scene_.path(), rq, scene_.json());
  }

  CLI::App* sub_ = nullptr;
  SceneOptions scene_;
  PlotFlags plot_flags_;
  std::string param_ = "omega", csv_, plot_, measure_ = "x";
  double from_ = 0.0, to_ = 0.0, periods_ = SweepOptions{}.periods;
  int points_ = SweepOptions{}.points, threads_ = SweepOptions{}.threads, cloud_ = 0;
  bool lyapunov_ = false;
};

}  // namespace

std::unique_ptr<Command> make_sweep(CLI::App& sub) { return std::make_unique<Sweep>(sub); }

}  // namespace stickslip::cli
