// The period-doubling cascades of an atlas: chains of branches, each the doubled orbit (the word
// twice, N doubled) of the one before, joined at the doublings the branches located.
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "stickslip/atlas.hpp"
#include "stickslip/number_text.hpp"
#include "stickslip/rewrite.hpp"

namespace stickslip {

std::string cascade_end_name(CascadeEnd e) {
  switch (e) {
    case CascadeEnd::depth_limit: return "depth limit";
    case CascadeEnd::window: return "window";
    case CascadeEnd::step_limit: return "step limit";
    case CascadeEnd::branch_limit: return "branch limit";
    case CascadeEnd::not_found: return "not found";
    case CascadeEnd::ended: return "ended";
  }
  return "?";
}

namespace {

class Chains {
 public:
  Chains(const Atlas& a, std::size_t max_word, double tol, const std::vector<DoublingSearch>& s)
      : a_(a), max_word_(max_word), tol_(tol), searches_(s) {}

  std::vector<Cascade> run() const {
    std::vector<Cascade> out;
    for (const AtlasBranch& b : a_.branches) {
      const Branch& br = b.branch;
      if (is_child(br)) continue;  // on the chain of its parent
      if (const std::optional<double> birth = birth_of(br)) {
        // A doubled orbit whose parent's branch is not in the atlas starts a chain at its birth.
        if (br.structure.size() % 2 || br.structure.periods() % 2) continue;
        Cascade c;
        c.first = half(br.structure);
        c.doublings.push_back({c.first, *birth, bracket_at(br, *birth), false});
        follow(c, br, *birth);
        out.push_back(std::move(c));
        continue;
      }
      for (const Event* e : own_doublings(br, std::nullopt)) {
        Cascade c;
        c.first = br.structure;
        c.doublings.push_back({br.structure, e->value, e->bracket, true});
        step(c, br, *e);
        out.push_back(std::move(c));
      }
    }
    for (Cascade& c : out) ratios(c);
    std::sort(out.begin(), out.end(), [](const Cascade& x, const Cascade& y) { return x.doublings.front().value < y.doublings.front().value; });
    return out;
  }

 private:
  bool same(double x, double y) const { return std::abs(x - y) <= 1e3 * tol_ * (1.0 + std::abs(x)); }

  // Where a doubled orbit's branch is born, if it ends at a period doubling (an end there, or a
  // passed period-doubling point at one of its ends: the branch turns back there).
  std::optional<double> birth_of(const Branch& br) const {
    for (const BranchEnd& e : br.ends)
      if (e.event.kind == EventKind::period_doubling) return e.event.value;
    for (const Event& e : br.events)
      if (e.kind == EventKind::period_doubling && (same(e.value, br.low()) || same(e.value, br.high()))) return e.value;
    return std::nullopt;
  }

  static double bracket_at(const Branch& br, double v) {
    for (const Event& e : br.events)
      if (e.kind == EventKind::period_doubling && e.value == v) return e.bracket;
    for (const BranchEnd& e : br.ends)
      if (e.event.value == v) return e.event.bracket;
    return 0.0;
  }

  bool is_child(const Branch& br) const {
    for (const AtlasBranch& b : a_.branches)
      for (const Event* e : own_doublings(b.branch, std::nullopt))
        if (child_of(*e) == &br) return true;
    return false;
  }

  // The end of br nearest v.
  static double end_near(const Branch& br, double v) { return std::abs(br.low() - v) <= std::abs(br.high() - v) ? br.low() : br.high(); }

  // The branch's own doublings (passed period-doubling points that name the doubled orbit), one
  // per value, leaving out its birth (at `birth`, or at its end nearest it).
  std::vector<const Event*> own_doublings(const Branch& br, std::optional<double> birth) const {
    std::vector<const Event*> out;
    const std::optional<double> b = birth ? std::optional<double>(end_near(br, *birth)) : birth_of(br);
    for (const Event& e : br.events) {
      if (e.kind != EventKind::period_doubling || !e.next) continue;
      if ((b && same(e.value, *b)) || (birth && same(e.value, *birth))) continue;
      if (std::none_of(out.begin(), out.end(), [&](const Event* x) { return same(x->value, e.value); })) out.push_back(&e);
    }
    return out;
  }

  // The doubled orbit's branch born at doubling e, if the atlas has it: of e's doubled structure,
  // with an end at e (the continuation of a doubled orbit may stop a little short of its birth,
  // where its two halves merge: within 1e-4).
  const Branch* child_of(const Event& e) const {
    const Branch* best = nullptr;
    double gap = 1e-4 * (1.0 + std::abs(e.value));
    for (const AtlasBranch& b : a_.branches) {
      if (!(b.branch.structure == *e.next)) continue;
      const double d = std::abs(end_near(b.branch, e.value) - e.value);
      if (d <= gap) best = &b.branch, gap = d;
    }
    return best;
  }

  // From doubling e of br on to the doubled orbit's branch.
  void step(Cascade& c, const Branch& br, const Event& e) const {
    const Branch* child = child_of(e);
    if (!child) return missing_child(c, br.structure, e);
    follow(c, *child, e.value);
  }

  // From a member's branch, born at `birth`, to its own next doubling: the nearest one.
  void follow(Cascade& c, const Branch& br, double birth) const {
    const std::vector<const Event*> own = own_doublings(br, birth);
    if (own.empty()) return no_doubling(c, br, birth);
    const Event* next = *std::min_element(own.begin(), own.end(), [&](const Event* x, const Event* y) {
      return std::abs(x->value - birth) < std::abs(y->value - birth);
    });
    c.doublings.push_back({br.structure, next->value, next->bracket, true});
    step(c, br, *next);
  }

  // "(21201)^(2^k), k >= 3, unresolved": the members from the one not found on.
  static std::string unresolved_from(const Cascade& c, std::size_t k) {
    return "(" + c.first.str() + ")^(2^k), k >= " + std::to_string(k) + ", unresolved";
  }

  // The last doubling's doubled orbit has no branch in the atlas.
  void missing_child(Cascade& c, const Structure& s, const Event& e) const {
    const Structure next = doubled(s);
    const std::size_t k = c.doublings.size();  // the exponent of the member not found
    c.left = unresolved_from(c, k);
    if (next.size() > max_word_) {
      c.end = CascadeEnd::depth_limit;
      c.why = "depth limit: the doubled orbit " + next.describe() + " has " + std::to_string(next.size()) +
              " maps, more than the longest followed (max word = " + std::to_string(max_word_) + ")";
      return;
    }
    if (a_.end == AtlasEnd::branch_limit) {
      c.end = CascadeEnd::branch_limit;
      c.why = "branch limit: the atlas stopped at its limit of branches before following " + next.describe();
      return;
    }
    for (const DoublingSearch& d : searches_)
      if (d.structure == s && same(d.value, e.value)) {
        c.end = d.end;
        c.why = cascade_end_name(d.end) + ": " + d.what;
        return;
      }
    c.end = CascadeEnd::not_found;
    c.why = "not found: the doubled orbit " + next.describe() + " was not sought beyond the doubling";
  }

  // A member's branch without a further doubling: the end away from its birth says why.
  void no_doubling(Cascade& c, const Branch& br, double birth) const {
    const BranchEnd* far = nullptr;
    for (const BranchEnd& e : br.ends)
      if (!far || std::abs(e.event.value - birth) > std::abs(far->event.value - birth)) far = &e;
    const std::string p(param_name(br.param));
    const std::string at = far ? " at " + p + " = " + number_text(far->event.value, 12) : "";
    const std::size_t k = c.doublings.size() + 1;  // the member after br
    if (!far || far->cause == BranchEndCause::event) {
      if (far && far->event.kind == EventKind::range_end) {
        c.end = CascadeEnd::window;
        c.left = unresolved_from(c, k);
        c.why = "window: the branch of " + br.structure.describe() + " reaches the range's end" + at + " without doubling";
        return;
      }
      c.end = CascadeEnd::ended;
      c.left = "ends at " + br.structure.describe();
      c.why = "ended: its branch ends at a " + std::string(far ? end_name(*far) : "point") + at + " without doubling";
      return;
    }
    c.left = unresolved_from(c, k);
    c.end = far->cause == BranchEndCause::step_limit ? CascadeEnd::step_limit : CascadeEnd::not_found;
    c.why = cascade_end_name(c.end) + ": the continuation of " + br.structure.describe() + " stopped (" + std::string(end_name(*far)) + ")" + at;
  }

  // δ_k from three consecutive doublings; its error to first order from theirs: each located to
  // its bracket, and at best to the location tolerance.
  void ratios(Cascade& c) const {
    const auto& d = c.doublings;
    const auto e = [&](std::size_t k) { return std::max(d[k].bracket, tol_); };
    for (std::size_t k = 1; k + 1 < d.size(); ++k) {
      const double a = d[k].value - d[k - 1].value, b = d[k + 1].value - d[k].value;
      const double ea = e(k) + e(k - 1), eb = e(k + 1) + e(k);
      const double r = a / b;
      c.ratios.push_back(r);
      c.ratio_errors.push_back(std::abs(r) * (ea / std::abs(a) + eb / std::abs(b)));
    }
  }

  // The orbit a doubled orbit doubles: its word's first half, N halved.
  static Structure half(const Structure& s) {
    const std::vector<int> m(s.maps().begin(), s.maps().begin() + static_cast<std::ptrdiff_t>(s.size() / 2));
    return Structure::from_maps(m, std::max(1, s.periods() / 2));
  }

  const Atlas& a_;
  std::size_t max_word_;
  double tol_;
  const std::vector<DoublingSearch>& searches_;
};

}  // namespace

std::vector<Cascade> find_cascades(const Atlas& a, std::size_t max_word, double tolerance, const std::vector<DoublingSearch>& searches) {
  return Chains(a, max_word, tolerance, searches).run();
}

}  // namespace stickslip
