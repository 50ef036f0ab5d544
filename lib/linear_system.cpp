#include "stickslip/linear_system.hpp"

#include <cmath>

#include "stickslip/error.hpp"
#include "stickslip/number_text.hpp"
#include "stickslip/parameters.hpp"

namespace stickslip {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("several masses: " + what);
}

std::string size_text(const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }

void check_square(const Eigen::MatrixXd& m, int n, const std::string& name) {
  require(m.rows() == n && m.cols() == n, name + " is " + size_text(m) + ", must be " + std::to_string(n) + "x" +
                                              std::to_string(n) + " (the mass matrix's size)");
  require(m.allFinite(), name + " has an entry that is not finite");
}

}  // namespace

void LinearSystem::validate() const {
  const int n = dofs();
  require(n >= 1 && mass.cols() == n, "the mass matrix is " + size_text(mass) + ", must be square and at least 1x1");
  require(mass.allFinite(), "the mass matrix has an entry that is not finite");
  require((mass - mass.transpose()).cwiseAbs().maxCoeff() <= 1e-14 * mass.cwiseAbs().maxCoeff(),
          "the mass matrix must be symmetric");
  require(mass.llt().info() == Eigen::Success && mass.ldlt().vectorD().minCoeff() > 0.0,
          "the mass matrix must be positive definite");
  const char* names[2][2] = {{"damping1", "damping2"}, {"stiffness1", "stiffness2"}};
  for (int a = 0; a < 2; ++a) {
    check_square(damping[a], n, names[0][a]);
    check_square(stiffness[a], n, names[1][a]);
  }
  require(forcing.size() == n, "forcing has " + std::to_string(forcing.size()) + " entries, must have " + std::to_string(n));
  require(forcing.allFinite(), "forcing has an entry that is not finite");
  require(std::isfinite(omega) && omega > 0.0, "omega = " + number_text(omega) + " must be positive");
  require(!contacts.empty(), "at least one contact is needed");
  std::vector<int> held(n, -1);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    const std::string who = "contact " + std::to_string(i + 1);
    require(c.dof >= 0 && c.dof < n, who + ": dof = " + std::to_string(c.dof + 1) + " must be in [1, " + std::to_string(n) + "]");
    require(held[c.dof] < 0, who + ": dof " + std::to_string(c.dof + 1) + " already has contact " +
                                 std::to_string(held[c.dof] + 1) + " (one contact per DOF)");
    held[c.dof] = static_cast<int>(i);
    require(std::isfinite(c.V), who + ": V must be finite");
    require(std::isfinite(c.b) && c.b >= 0.0, who + ": b = " + number_text(c.b) + " must be at least 0");
    require(std::isfinite(c.s) && c.s >= c.b, who + ": s = " + number_text(c.s) + " must be at least b = " + number_text(c.b));
    require(c.friction == SlipLaw::coulomb, who + ": friction = \"" + std::string(slip_law_name(c.friction)) +
                                                "\" is not yet for several masses (only \"coulomb\")");
  }
  // Split matrices may differ only in the first contact's row: the other DOFs' equations must not
  // depend on which way that contact slips (in a stick of it, they would have no domain).
  const int k = contacts[0].dof;
  for (int r = 0; r < n; ++r) {
    if (r == k) continue;
    require(damping[0].row(r) == damping[1].row(r), "damping1 and damping2 differ in row " + std::to_string(r + 1) +
                                                        ": they may differ only in row " + std::to_string(k + 1) +
                                                        " (the DOF of contact 1)");
    require(stiffness[0].row(r) == stiffness[1].row(r), "stiffness1 and stiffness2 differ in row " + std::to_string(r + 1) +
                                                            ": they may differ only in row " + std::to_string(k + 1) +
                                                            " (the DOF of contact 1)");
  }
}

LinearSystem LinearSystem::one_mass(const Parameters& p) {
  const DomainCoefficients &d1 = p.coefficients(1), &d2 = p.coefficients(2);
  require(d2.b == -d1.b, "the one-mass b1 = " + number_text(d1.b) + ", b2 = " + number_text(d2.b) + " must satisfy b2 = -b1");
  require(d2.static_limit() == -d1.static_limit(), "the one-mass static limits must satisfy s2 = -s1");
  require(d1.cubic == 0.0 && d2.cubic == 0.0, "a cubic spring is not yet for several masses");
  LinearSystem s;
  s.mass = Eigen::MatrixXd::Identity(1, 1);
  for (int a = 0; a < 2; ++a) {
    s.damping[a] = Eigen::MatrixXd::Constant(1, 1, 2.0 * p.domain[a].d);
    s.stiffness[a] = Eigen::MatrixXd::Constant(1, 1, p.domain[a].c);
  }
  s.forcing = Eigen::VectorXd::Constant(1, p.A0);
  s.omega = p.omega;
  s.contacts.push_back(Contact{0, p.V, d1.b, d1.static_limit(), p.friction});
  s.validate();
  return s;
}

std::string joint_domain_text(const JointDomain& d) {
  std::string t;
  for (int l : d) t += static_cast<char>('0' + l);
  return d.size() == 1 ? t : "[" + t + "]";
}

}  // namespace stickslip
