#include "stickslip/branch_io.hpp"

#include <cerrno>
#include <cmath>
#include <complex>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <tuple>

#include "stickslip/equation_system.hpp"
#include "stickslip/error.hpp"
#include "stickslip/number_text.hpp"
#include "stickslip/orbit_measures.hpp"
#include "stickslip/provenance.hpp"

namespace stickslip {

double reduced_phase(double phase) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double r = std::fmod(phase, two_pi);
  if (r < 0.0) r += two_pi;
  if (r >= two_pi) r -= two_pi;
  return r;
}

nlohmann::json event_json(const Event& e) {
  return {{"direction", e.direction == Direction::up ? "up" : "down"},
          {"event", std::string(event_kind_name(e.kind))},
          {"value", e.value},
          {"bracket", e.bracket},
          {"next_structure", e.next ? nlohmann::json(e.next->str()) : e.beyond_no_contact ? nlohmann::json("NM") : nlohmann::json(nullptr)},
          {"detail", e.detail}};
}

std::string_view label_type(EventKind k) {
  switch (k) {
    case EventKind::fold: return "LP";
    case EventKind::period_doubling: return "PD";
    case EventKind::saddle_node: return "SN";
    case EventKind::neimark_sacker: return "NS";
    default: return "EP";
  }
}

std::vector<BranchLabel> branch_labels(const Branch& b, std::map<std::string, int>* numbers) {
  std::map<std::string, int> own;
  std::map<std::string, int>& n = numbers ? *numbers : own;
  std::vector<BranchLabel> out;
  if (b.points.empty()) return out;
  auto add = [&](std::size_t i, std::optional<EventKind> kind) {
    const std::string type(kind ? label_type(*kind) : "EP");
    out.push_back({type + std::to_string(++n[type]), i, kind});
  };
  auto end_kind = [&](Direction d) -> std::optional<EventKind> {
    const BranchEnd* e = b.end(d);
    return e ? std::optional<EventKind>(e->event.kind) : std::nullopt;
  };
  add(0, end_kind(Direction::down));
  // A local bifurcation passed is a point of the branch at the event's own value (continuation.cpp).
  for (std::size_t i = 1; i + 1 < b.points.size(); ++i) {
    if (!b.points[i].bifurcation) continue;
    for (const Event& e : b.events)
      if (!is_terminal(e.kind) && e.value == b.points[i].value) {
        add(i, e.kind);
        break;
      }
  }
  if (b.points.size() > 1) add(b.points.size() - 1, end_kind(Direction::up));
  return out;
}

nlohmann::json label_json(const Branch& b, const BranchLabel& l) {
  const BranchPoint& p = b.points[l.point];
  return {{"label", l.label},
          {"event", l.kind ? nlohmann::json(std::string(event_kind_name(*l.kind))) : nlohmann::json(nullptr)},
          {"value", p.value},
          {"point", l.point},
          {"word", b.structure.word()},
          {"unknowns", std::vector<double>(p.unknowns.begin(), p.unknowns.end())}};
}

OrbitMeasures point_measures(const Branch& b, const BranchPoint& p) {
  Parameters q = b.params;
  q.set(b.param, p.value);
  return orbit_measures(EquationSystem(b.structure, q), p.unknowns);
}

nlohmann::json measures_json(const OrbitMeasures& m) {
  return {{"period", m.period},
          {"max_x", m.max_x},
          {"max_v", m.max_v},
          {"amplitude", m.amplitude},
          {"max_force", m.max_force},
          {"dissipated", m.dissipated},
          {"stick_fraction", m.stick_fraction}};
}

nlohmann::json point_json(const Branch& b, const BranchPoint& p) {
  const std::size_t n = b.structure.size();
  nlohmann::json pts = nlohmann::json::array();
  for (std::size_t k = 0; k < n; ++k) {
    const double ph = p.unknowns[2 * k + 1];
    // The last map ends one period after the first point: 2πN, or an unforced orbit's Θ = Ω T.
    const double omega = b.param == Param::omega ? p.value : b.params.omega;
    const double ph1 = k + 1 < n ? p.unknowns[2 * k + 3] : p.unknowns[1] + p.period * omega;
    pts.push_back({{"map", b.structure.map(k)}, {"x", p.unknowns[2 * k]}, {"phase", reduced_phase(ph)}, {"duration", ph1 - ph}});
  }
  nlohmann::json eig = nlohmann::json::array();
  for (int i = 0; i < p.stability.count; ++i)
    eig.push_back({{"re", p.stability.eigenvalues[i].real()}, {"im", p.stability.eigenvalues[i].imag()}});
  return {{"value", p.value}, {"period", p.period}, {"points", pts}, {"eigenvalues", eig}, {"stable", p.stability.stable},
          {"measures", measures_json(point_measures(b, p))}};
}

nlohmann::json branch_json(const Branch& b, std::map<std::string, int>* numbers) {
  nlohmann::json j;
  j["structure"] = b.structure.str();
  j["periods"] = b.structure.periods();
  j["param"] = std::string(param_name(b.param));
  j["parameters"] = parameters_json(b.params);
  j["flows"] = flows_json(b.params);
  j["range"] = {b.low(), b.high()};
  j["start"] = b.start;
  j["ends"] = nlohmann::json::array();
  for (const BranchEnd& e : b.ends) {
    j["ends"].push_back(event_json(e.event));
    j["ends"].back()["event"] = std::string(end_name(e));  // what ended it: the event, a bound, or the cause
  }
  j["events"] = nlohmann::json::array();
  for (const Event& e : b.events)
    if (!is_terminal(e.kind)) j["events"].push_back(event_json(e));
  j["unstable"] = nlohmann::json::array();
  for (const auto& [lo, hi] : b.unstable) j["unstable"].push_back({lo, hi});
  const std::vector<BranchLabel> labels = branch_labels(b, numbers);
  j["labels"] = nlohmann::json::array();
  for (const BranchLabel& l : labels) j["labels"].push_back(label_json(b, l));
  j["points"] = nlohmann::json::array();
  for (const BranchPoint& p : b.points) j["points"].push_back(point_json(b, p));
  for (const BranchLabel& l : labels) j["points"][l.point]["label"] = l.label;
  j["summary"] = {{"steps", b.summary.steps}, {"rejected", b.summary.rejected}, {"time_ms", b.summary.time_ms},
                  {"report", b.summary.brief_report()}};
  return j;
}

void write_branch_csv(std::ostream& out, const Branch& b) {
  out.precision(15);
  out << param_name(b.param) << ",stable,abs_l1,abs_l2,re_l1,re_l2";
  for (std::size_t k = 0; k < b.structure.size(); ++k) out << ",map" << k << ",x" << k << ",phase" << k;
  out << ",period,max_x,max_v,amplitude,max_force,dissipated,stick_fraction,label\n";
  const std::vector<BranchLabel> labels = branch_labels(b);
  std::vector<std::string> label(b.points.size());
  for (const BranchLabel& l : labels) label[l.point] = l.label;
  for (std::size_t i = 0; i < b.points.size(); ++i) {
    const BranchPoint& p = b.points[i];
    const auto& l = p.stability.eigenvalues;
    out << p.value << ',' << p.stability.stable << ',' << std::abs(l[0]) << ',' << std::abs(l[1]) << ',' << l[0].real()
        << ',' << l[1].real();
    for (std::size_t k = 0; k < b.structure.size(); ++k)
      out << ',' << b.structure.map(k) << ',' << p.unknowns[2 * k] << ',' << reduced_phase(p.unknowns[2 * k + 1]);
    const OrbitMeasures m = point_measures(b, p);
    out << ',' << m.period << ',' << m.max_x << ',' << m.max_v << ',' << m.amplitude << ',' << m.max_force << ','
        << m.dissipated << ',' << m.stick_fraction << ',' << label[i] << '\n';
  }
}

std::optional<EventKind> event_kind_from_name(const std::string& name) {
  for (int k = 0; k <= static_cast<int>(EventKind::range_end); ++k)
    if (event_kind_name(static_cast<EventKind>(k)) == name) return static_cast<EventKind>(k);
  return std::nullopt;
}

Parameters parameters_from_json(const nlohmann::json& pj, const nlohmann::json& flows) {
  Parameters p;
  for (Param q : all_params()) p.set(q, pj.at(std::string(param_name(q))).get<double>());
  p.friction = slip_law_from_name(pj.at("friction").get<std::string>()).value();
  // Numeric where a domain was numeric: "numeric" when both were, else "auto" (numeric exactly
  // where a domain is nonlinear), which gives the flows written.
  const bool n1 = flows.at("1") == "numeric", n2 = flows.at("2") == "numeric";
  p.flow.kind = n1 && n2 ? FlowKind::numeric : FlowKind::automatic;
  if (flows.contains("rtol")) p.flow.rtol = flows.at("rtol").get<double>();
  return p;
}

namespace {

// Each branch in a document with its labels: continue's JSON is one, atlas's has "branches", the
// unforced atlas's "stick_slip" and "NM".
std::vector<const nlohmann::json*> labelled_branches(const nlohmann::json& doc) {
  std::vector<const nlohmann::json*> out;
  if (doc.is_object() && doc.contains("labels")) out.push_back(&doc);
  for (const char* list : {"branches", "stick_slip", "NM"})
    if (doc.is_object() && doc.contains(list) && doc[list].is_array())
      for (const nlohmann::json& b : doc[list])
        if (b.contains("labels")) out.push_back(&b);
  return out;
}

// The structure in the rotation of a label's unknowns: its "word" (written since the unknowns'
// rotation differs from the canonical "structure"), or for older files the rotation of
// "structure" whose equations the unknowns solve best.
Structure label_structure(const nlohmann::json& b, const nlohmann::json& l, const Parameters& p, const Eigen::VectorXd& u) {
  const int periods = b.at("periods").get<int>();
  const Structure s = Structure::parse(b.at("structure").get<std::string>(), periods);
  if (l.contains("word")) return Structure::parse(l.at("word").get<std::string>(), periods);
  Structure best = s;
  double least = INFINITY;
  for (const Structure& r : s.rotations()) {
    const EquationSystem sys(r, p);
    if (static_cast<std::size_t>(u.size()) != sys.size()) continue;
    if (const double res = sys.residual_norm(u); res < least) least = res, best = r;
  }
  return best;
}

// The label's place on its branch, and its neighbour towards the start with the label's phases.
void place_on_branch(const nlohmann::json& b, const nlohmann::json& l, RestartPoint& r) {
  const nlohmann::json& pts = b.at("points");
  r.point = l.at("point").get<std::size_t>();
  r.points = pts.size();
  r.start = b.value("start", std::size_t{0});
  if (r.points < 2 || r.point >= r.points) return;
  const std::size_t nb = r.point > r.start || r.point + 1 == r.points ? r.point - 1 : r.point + 1;
  const nlohmann::json& sw = pts[nb].at("points");
  if (2 * sw.size() != static_cast<std::size_t>(r.unknowns.size())) return;  // an unforced orbit's Θ: no turn
  Eigen::VectorXd u(r.unknowns.size());
  double phase = sw[0].at("phase").get<double>();
  phase += 2.0 * std::numbers::pi * std::round((r.unknowns[1] - phase) / (2.0 * std::numbers::pi));
  for (std::size_t k = 0; k < sw.size(); ++k) {
    u[static_cast<Eigen::Index>(2 * k)] = sw[k].at("x").get<double>();
    u[static_cast<Eigen::Index>(2 * k + 1)] = phase;
    phase += sw[k].at("duration").get<double>();
  }
  r.towards_start = std::make_pair(u, pts[nb].at("value").get<double>());
}

}  // namespace

SwitchStart switch_start(const RestartPoint& r) {
  SwitchStart s;
  s.kind = r.kind.value_or(EventKind::range_end);
  if (r.point == 0) s.end = Direction::down;
  else if (r.point + 1 == r.points) s.end = Direction::up;
  s.back = r.towards_start;
  return s;
}

double restart_residual(const RestartPoint& r) {
  const EquationSystem sys(r.structure, r.params);
  return sys.residual_norm(r.unknowns);
}

RestartPoint read_restart(const std::string& path, const std::string& label) {
  const std::string file = "restart " + path;
  if (!std::filesystem::is_regular_file(path))
    throw InputError(file + ": " + (std::filesystem::exists(path) ? "is not a regular file" : "no such file"));
  std::ifstream in(path);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": not a JSON document (continue --json or atlas --json writes one): " + e.what());
  }
  std::string known;
  try {
    const auto branches = labelled_branches(doc);
    for (const nlohmann::json* b : branches)
      for (const nlohmann::json& l : b->at("labels")) {
        const std::string name = l.at("label").get<std::string>();
        known += (known.empty() ? "" : ", ") + name;
        if (name != label) continue;
        RestartPoint r;
        r.label = name;
        r.param = param_from_name(doc.at("param").get<std::string>()).value();
        const nlohmann::json& pj = b->contains("parameters") ? b->at("parameters") : doc.at("parameters");
        r.params = parameters_from_json(pj, b->contains("flows") ? b->at("flows") : doc.at("flows"));
        r.params.set(r.param, l.at("value").get<double>());
        const std::vector<double> u = l.at("unknowns").get<std::vector<double>>();
        r.unknowns = Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
        if (!l.at("event").is_null()) r.event_name = l.at("event").get<std::string>();
        if (l.contains("word") && l.at("word") == "NM") {  // checked by the caller, which has the NM equations
          r.no_contact = true;
          r.domain = b->at("domain").get<int>();
          r.periods = b->at("periods").get<int>();
          if (u.size() != 2) throw InputError(file + ": label " + name + " holds " + std::to_string(u.size()) + " unknowns, not the 2 of NM");
          return r;
        }
        r.structure = label_structure(*b, l, r.params, r.unknowns);
        place_on_branch(*b, l, r);
        // An unforced orbit's unknowns end with its period's phase length Θ (equation_system.hpp).
        const std::size_t expected = EquationSystem(r.structure, r.params).size();
        if (u.size() != expected)
          throw InputError(file + ": label " + name + " holds " + std::to_string(u.size()) + " unknowns, not the " +
                           std::to_string(expected) + " of " + r.structure.str());
        if (const double res = restart_residual(r); !(res <= kRestartResidual))
          throw InputError(file + ": label " + name + "'s orbit does not solve the equations of " + r.structure.str() +
                           " there (scaled residual " + number_text(res, 3) + ", above " + number_text(kRestartResidual, 3) + ")");
        if (!l.at("event").is_null()) r.kind = event_kind_from_name(l.at("event").get<std::string>());
        return r;
      }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": not a branch output of this program (" + e.what() + ")");
  } catch (const std::bad_optional_access&) {
    throw InputError(file + ": names a parameter or slip law this program does not know");
  }
  if (known.empty()) throw InputError(file + ": holds no labelled points (continue --json or atlas --json writes them)");
  throw InputError(file + ": no label '" + label + "'; the labels are " + known);
}

}  // namespace stickslip

namespace stickslip {

namespace {

Direction direction_from_json(const nlohmann::json& d) { return d == "up" ? Direction::up : Direction::down; }

Event event_from_json(const nlohmann::json& e, const Structure& s, Direction d) {
  Event ev;
  const std::string name = e.at("event").get<std::string>();
  ev.kind = event_kind_from_name(name).value_or(EventKind::range_end);
  ev.value = e.at("value").get<double>();
  ev.bracket = e.value("bracket", 0.0);
  ev.detail = e.value("detail", std::string());
  ev.direction = e.contains("direction") ? direction_from_json(e.at("direction")) : d;
  const nlohmann::json next = e.value("next_structure", nlohmann::json());
  if (next == "NM") ev.beyond_no_contact = true;
  else if (next.is_string())
    ev.next = Structure::parse(next.get<std::string>(), s.periods() * (ev.kind == EventKind::period_doubling ? 2 : 1));
  return ev;
}

// An end as branch_json writes it: "event" is end_name (an event kind, or the cause).
BranchEnd end_from_json(const nlohmann::json& e, const Structure& s, Param param) {
  BranchEnd end;
  end.direction = direction_from_json(e.at("direction"));
  end.param = param;
  end.event = event_from_json(e, s, end.direction);
  const std::string name = e.at("event").get<std::string>();
  if (event_kind_from_name(name)) return end;
  for (BranchEndCause c : {BranchEndCause::observer, BranchEndCause::min_step, BranchEndCause::corrector, BranchEndCause::step_limit,
                           BranchEndCause::no_start}) {
    end.cause = c;
    if (end_name(end) == name) return end;
  }
  throw InputError("branch: end '" + name + "' is no event or cause this program writes");
}

BranchPoint point_from_json(const nlohmann::json& pj) {
  BranchPoint p;
  p.value = pj.at("value").get<double>();
  p.period = pj.value("period", 0.0);
  const nlohmann::json& sw = pj.at("points");
  p.unknowns.resize(static_cast<Eigen::Index>(2 * sw.size()));
  double phase = sw.empty() ? 0.0 : sw[0].at("phase").get<double>();
  for (std::size_t k = 0; k < sw.size(); ++k) {
    p.unknowns[static_cast<Eigen::Index>(2 * k)] = sw[k].at("x").get<double>();
    p.unknowns[static_cast<Eigen::Index>(2 * k + 1)] = phase;
    phase += sw[k].at("duration").get<double>();
  }
  const nlohmann::json& eig = pj.at("eigenvalues");
  p.stability.count = static_cast<int>(std::min<std::size_t>(eig.size(), 2));
  p.stability.eigenvalues = {std::complex<double>(NAN, NAN), std::complex<double>(NAN, NAN)};
  for (int i = 0; i < p.stability.count; ++i) {
    p.stability.eigenvalues[i] = {eig[i].at("re").get<double>(), eig[i].at("im").get<double>()};
    p.stability.spectral_radius = std::max(p.stability.spectral_radius, std::abs(p.stability.eigenvalues[i]));
  }
  p.stability.stable = pj.at("stable").get<bool>();
  return p;
}

}  // namespace

Branch branch_from_json(const nlohmann::json& b, const nlohmann::json& doc) {
  try {
    Branch br;
    br.structure = Structure::parse(b.at("structure").get<std::string>(), b.at("periods").get<int>());
    br.param = param_from_name((b.contains("param") ? b : doc).at("param").get<std::string>()).value();
    const nlohmann::json& holder = b.contains("parameters") ? b : doc;
    br.params = parameters_from_json(holder.at("parameters"), holder.at("flows"));
    for (const nlohmann::json& p : b.at("points")) br.points.push_back(point_from_json(p));
    br.start = b.value("start", std::size_t{0});
    if (!br.points.empty() && !b.contains("start")) br.params.set(br.param, br.points.front().value);
    for (const nlohmann::json& l : b.value("labels", nlohmann::json::array())) {
      const auto i = l.at("point").get<std::size_t>();
      if (i >= br.points.size()) throw InputError("branch: label " + l.at("label").get<std::string>() + " names no point");
      const std::vector<double> u = l.at("unknowns").get<std::vector<double>>();
      br.points[i].unknowns = Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
      const std::string type = l.at("label").get<std::string>().substr(0, 2);
      br.points[i].bifurcation = type != "EP";
    }
    for (const nlohmann::json& e : b.value("events", nlohmann::json::array()))
      br.events.push_back(event_from_json(e, br.structure, Direction::up));
    if (b.contains("ends")) {
      for (const nlohmann::json& e : b.at("ends")) br.ends.push_back(end_from_json(e, br.structure, br.param));
    } else if (!br.points.empty()) {  // an atlas's branch: its ends by name at its two ends
      for (const auto& [key, end, d] : {std::tuple{"low_event", "low", Direction::down}, std::tuple{"high_event", "high", Direction::up}}) {
        if (!b.contains(key) || !b.contains(end)) continue;
        nlohmann::json e{{"direction", d == Direction::up ? "up" : "down"}, {"event", b.at(key)}, {"value", b.at(end)}};
        try {
          br.ends.push_back(end_from_json(e, br.structure, br.param));
        } catch (const InputError&) {  // "not named": no end to give
        }
      }
    }
    for (const nlohmann::json& u : b.value("unstable", nlohmann::json::array()))
      br.unstable.emplace_back(u.at(0).get<double>(), u.at(1).get<double>());
    if (b.contains("summary")) {
      br.summary.steps = b["summary"].value("steps", 0);
      br.summary.rejected = b["summary"].value("rejected", 0);
      br.summary.time_ms = b["summary"].value("time_ms", 0.0);
    }
    br.status = BranchStatus::continued;
    return br;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("branch: not a branch output of this program (") + e.what() + ")");
  } catch (const std::bad_optional_access&) {
    throw InputError("branch: names a parameter or slip law this program does not know");
  }
}

}  // namespace stickslip
