#include "transmission/transmission.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>

#include "io/error.h"

namespace hevsim::transmission {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using RowVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;

constexpr double kRankTolerance = 1e-9;

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

Index rank_of(const MatrixXd& m) {
  if (m.rows() == 0 || m.cols() == 0) return 0;
  Eigen::FullPivLU<MatrixXd> lu(m);
  lu.setThreshold(kRankTolerance);
  return lu.rank();
}

// All k-subsets of `pool`, in lexicographic order, until f returns true.
template <class F>
bool for_each_subset(const std::vector<std::size_t>& pool, std::size_t k, F&& f) {
  if (k > pool.size()) return false;
  std::vector<std::size_t> idx(k);
  for (std::size_t i = 0; i < k; ++i) idx[i] = i;
  while (true) {
    std::vector<std::size_t> pick(k);
    for (std::size_t i = 0; i < k; ++i) pick[i] = pool[idx[i]];
    if (f(pick)) return true;
    std::size_t i = k;
    while (i > 0 && idx[i - 1] == pool.size() - k + i - 1) --i;
    if (i == 0) return false;
    ++idx[i - 1];
    for (std::size_t j = i; j < k; ++j) idx[j] = idx[j - 1] + 1;
  }
}

}  // namespace

void Transmission::fail(const std::string& where, const std::string& message) const {
  throw io::DataError(where + ": " + message);
}

Transmission Transmission::load(const std::filesystem::path& file) { return Transmission(load_description(file)); }

Transmission::Transmission(TransmissionDescription description) : desc_(std::move(description)) {
  const std::string file_where = desc_.file.string();
  const auto n = desc_.members.size();
  if (n == 0) fail(file_where, "a transmission needs at least one [[member]]");
  if (n > static_cast<std::size_t>(kMaxMembers))
    fail(desc_.members.back().where, "too many members (at most " + std::to_string(kMaxMembers) + ")");

  std::map<std::string, std::size_t, std::less<>> names;
  std::set<Role> roles;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& m = desc_.members[i];
    if (!names.emplace(m.name, i).second) fail(m.where, "duplicate member name \"" + m.name + "\"");
    if (m.role != Role::none && !roles.insert(m.role).second)
      fail(m.where, std::string("a second member with role \"") + role_name(m.role) + "\"");
  }
  std::vector<std::string> member_names;
  for (const auto& m : desc_.members) member_names.push_back(m.name);
  auto member = [&](const std::string& name, const std::string& where, const char* what) {
    const auto it = names.find(name);
    if (it == names.end())
      fail(where, std::string(what) + " names unknown member \"" + name + "\" (members: " + join(member_names) + ")");
    return it->second;
  };

  std::set<std::string, std::less<>> element_names;
  auto add_element = [&](Element e, Eigen::RowVectorXd row, const std::string& where) {
    if (!element_names.insert(e.name).second) fail(where, "duplicate element name \"" + e.name + "\"");
    elements_.push_back(std::move(e));
    element_rows_.push_back(std::move(row));
  };
  const auto N = static_cast<Index>(n);

  for (const auto& p : desc_.planetaries) {
    const auto s = member(p.sun, p.where, "planetary set sun");
    const auto r = member(p.ring, p.where, "planetary set ring");
    const auto c = member(p.carrier, p.where, "planetary set carrier");
    if (s == r || s == c || r == c) fail(p.where, "sun, ring and carrier must be three different members");
    if (p.z_ring <= p.z_sun || p.z_sun <= 0)
      fail(p.where, "expected more ring teeth than sun teeth, found z_sun = " + std::to_string(p.z_sun) +
                        ", z_ring = " + std::to_string(p.z_ring));
    // Willis, divided by z_sun: w_s + (z_r/z_s) w_r - (1 + z_r/z_s) w_c = 0.
    const double k = static_cast<double>(p.z_ring) / static_cast<double>(p.z_sun);
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(N);
    row[static_cast<Index>(s)] = 1.0;
    row[static_cast<Index>(r)] = k;
    row[static_cast<Index>(c)] = -(1.0 + k);
    add_element({ElementKind::planetary, p.name, s, npos}, row, p.where);
  }
  for (const auto& m : desc_.meshes) {
    const auto a = member(m.a, m.where, "mesh");
    const auto b = member(m.b, m.where, "mesh");
    if (a == b) fail(m.where, "a mesh needs two different members");
    // w_a = -+ ratio w_b  =>  w_a +- ratio w_b = 0.
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(N);
    row[static_cast<Index>(a)] = 1.0;
    row[static_cast<Index>(b)] = m.reverses ? m.ratio_a_over_b : -m.ratio_a_over_b;
    add_element({ElementKind::mesh, m.name, a, b}, row, m.where);
  }
  for (const auto& c : desc_.clutches) {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(N);
    if (c.is_brake) {
      const auto a = member(c.a, c.where, "brake");
      row[static_cast<Index>(a)] = 1.0;
      add_element({ElementKind::brake, c.name, a, npos}, row, c.where);
    } else {
      const auto a = member(c.a, c.where, "clutch");
      const auto b = member(c.b, c.where, "clutch");
      if (a == b) fail(c.where, "a clutch needs two different members");
      row[static_cast<Index>(b)] = 1.0;
      row[static_cast<Index>(a)] = -1.0;
      add_element({ElementKind::clutch, c.name, b, a}, row, c.where);
    }
  }
  if (desc_.one_way_clutch) {
    const auto& o = *desc_.one_way_clutch;
    owc_member_ = member(o.member, o.where, "one-way clutch");
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(N);
    row[static_cast<Index>(owc_member_)] = 1.0;
    owc_element_ = elements_.size();
    add_element({ElementKind::one_way_clutch, o.name, owc_member_, npos}, row, o.where);
  }
  wheels_member_ = find_role(Role::wheels);
  if (const auto w = wheels_member_; w != npos) {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(N);
    row[static_cast<Index>(w)] = 1.0;
    wheel_brake_element_ = elements_.size();
    add_element({ElementKind::wheel_brake, "wheel_brake", w, npos}, row, desc_.members[w].where);
  }
  if (elements_.size() > static_cast<std::size_t>(kMaxElements))
    fail(file_where, "too many gear sets, meshes and clutches (at most " + std::to_string(kMaxElements) + ")");

  drag_.resize(n);
  for (const auto& d : desc_.drags) {
    const auto m = member(d.member, d.where, "drag");
    if (drag_[m].active) fail(d.where, "a second drag curve for member \"" + d.member + "\"");
    auto& g = drag_[m];
    g.active = true;
    g.c0 = d.constant_nm;
    g.c1 = d.linear_nm_per_rad_s;
    g.c2 = d.quadratic_nm_per_rad_s2;
    g.smoothing = d.smoothing_rad_s;
    g.inv_smoothing = 1.0 / d.smoothing_rad_s;
    g.tabulated = !d.speed_rad_s.empty();
    if (g.tabulated)
      g.table = numerics::Table1D(d.speed_rad_s, d.torque_nm, numerics::Extrapolation::linear, d.member + " drag");
    dragged_[dragged_count_++] = m;  // members are at most kMaxMembers, each with one curve
  }
  std::sort(dragged_.begin(), dragged_.begin() + static_cast<std::ptrdiff_t>(dragged_count_));  // member order (the step sums over them)

  if (desc_.modes.empty()) fail(file_where, "a transmission needs at least one [[mode]]");
  std::set<std::string, std::less<>> mode_names;
  std::vector<std::string> clutch_names;
  for (const auto& c : desc_.clutches) clutch_names.push_back(c.name);
  for (const auto& m : desc_.modes) {
    if (!mode_names.insert(m.name).second) fail(m.where, "duplicate mode name \"" + m.name + "\"");
    std::vector<std::size_t> els;
    for (const auto& e : m.engaged) {
      const auto it = std::find(clutch_names.begin(), clutch_names.end(), e);
      if (it == clutch_names.end())
        fail(m.where_engaged, "unknown clutch or brake \"" + e + "\" (known: " + join(clutch_names) + ")");
      const auto k = desc_.planetaries.size() + desc_.meshes.size() + static_cast<std::size_t>(it - clutch_names.begin());
      if (std::find(els.begin(), els.end(), k) != els.end()) fail(m.where_engaged, "\"" + e + "\" engaged twice");
      els.push_back(k);
    }
    if (m.free.empty()) fail(m.where_free, "mode \"" + m.name + "\" has no free coordinate (free = [] )");
    for (const auto& f : m.free) member(f, m.where_free, "free coordinate");
    mode_elements_.push_back(std::move(els));
  }

  own_inertia_.resize(N);
  for (std::size_t i = 0; i < n; ++i) own_inertia_[static_cast<Index>(i)] = desc_.members[i].inertia_kgm2;
  external_inertia_ = MemberVector::Zero(N);
  inertia_ = own_inertia_;
  build_variants();
}

std::size_t Transmission::member_index(std::string_view name) const {
  for (std::size_t i = 0; i < desc_.members.size(); ++i)
    if (desc_.members[i].name == name) return i;
  throw std::invalid_argument(desc_.file.string() + ": no member named \"" + std::string(name) + "\"");
}
std::size_t Transmission::find_role(Role role) const {
  for (std::size_t i = 0; i < desc_.members.size(); ++i)
    if (desc_.members[i].role == role) return i;
  return npos;
}
std::size_t Transmission::role_index(Role role) const {
  const auto i = find_role(role);
  if (i == npos)
    throw std::invalid_argument(desc_.file.string() + ": no member has role \"" + role_name(role) + "\"");
  return i;
}
std::size_t Transmission::member_with_symbol(std::string_view symbol) const {
  for (std::size_t i = 0; i < desc_.members.size(); ++i)
    if (desc_.members[i].symbol == symbol) return i;
  return npos;
}
std::size_t Transmission::mode_index(std::string_view name) const {
  for (std::size_t i = 0; i < desc_.modes.size(); ++i)
    if (desc_.modes[i].name == name) return i;
  throw std::invalid_argument(desc_.file.string() + ": no mode named \"" + std::string(name) + "\"");
}
std::size_t Transmission::find_mode_role(ModeRole role) const {
  for (std::size_t i = 0; i < desc_.modes.size(); ++i)
    if (desc_.modes[i].role == role) return i;
  return npos;
}
std::size_t Transmission::mode_role_index(ModeRole role) const {
  const auto i = find_mode_role(role);
  if (i == npos)
    throw io::DataError(desc_.file.string() + ": no [[mode]] has role = \"" + mode_role_name(role) +
                        "\" (a power-split hybrid's rule-based strategy needs one input_split, one compound_split and one "
                        "lockup mode)");
  return i;
}
std::size_t Transmission::element_index(std::string_view name) const {
  for (std::size_t i = 0; i < elements_.size(); ++i)
    if (elements_[i].name == name) return i;
  throw std::invalid_argument(desc_.file.string() + ": no element named \"" + std::string(name) + "\"");
}

void Transmission::set_external_inertia(std::size_t member, double inertia_kgm2) {
  if (member >= member_count() || !(inertia_kgm2 >= 0.0) || !std::isfinite(inertia_kgm2))
    throw std::invalid_argument("set_external_inertia: expected a member index and a finite inertia >= 0");
  external_inertia_[static_cast<Index>(member)] = inertia_kgm2;
  inertia_ = own_inertia_ + external_inertia_;
  for (auto& v : variants_) fill_dynamics(v);
}
void Transmission::add_external_inertia(std::size_t member, double inertia_kgm2) {
  add_external_inertias({{member, inertia_kgm2}});
}
void Transmission::add_external_inertias(std::initializer_list<ExternalInertia> inertias) {
  MemberVector external = external_inertia_;
  for (const auto& [member, inertia_kgm2] : inertias) {
    if (member >= member_count()) throw std::invalid_argument("add_external_inertia: no such member");
    const double total = external[static_cast<Index>(member)] + inertia_kgm2;
    if (!(total >= 0.0) || !std::isfinite(total))
      throw std::invalid_argument("add_external_inertia: expected a finite inertia >= 0");
    external[static_cast<Index>(member)] = total;
  }
  external_inertia_ = external;
  inertia_ = own_inertia_ + external_inertia_;
  for (auto& v : variants_) fill_dynamics(v);
}

void Transmission::build_variants() {
  variants_.clear();
  variants_.reserve(desc_.modes.size() * 4);
  for (std::size_t m = 0; m < desc_.modes.size(); ++m)
    for (int e = 0; e < 2; ++e)
      for (int w = 0; w < 2; ++w) variants_.push_back(build_variant(m, e == 1, w == 1));
}

Transmission::Variant Transmission::build_variant(std::size_t mode, bool engine_held, bool wheels_held) const {
  const auto& md = desc_.modes[mode];
  const auto n = static_cast<Index>(member_count());
  Variant v;
  // Rows: every gear set and mesh, the mode's clutches and brakes, then the unilateral
  // holds of this variant when they add a constraint.
  std::vector<std::size_t> rows;
  for (std::size_t k = 0; k < desc_.planetaries.size() + desc_.meshes.size(); ++k) rows.push_back(k);
  for (auto k : mode_elements_[mode]) rows.push_back(k);
  auto stack = [&](const std::vector<std::size_t>& r) {
    MatrixXd A(static_cast<Index>(r.size()), n);
    for (std::size_t i = 0; i < r.size(); ++i) A.row(static_cast<Index>(i)) = element_rows_[r[i]];
    return A;
  };
  // The mode itself must be statically determinate: no redundant constraint. Rows of full rank
  // have prefixes of full rank; otherwise the first row that adds no rank is named.
  if (rank_of(stack(rows)) < static_cast<Index>(rows.size()))
    for (std::size_t i = 1; i <= rows.size(); ++i) {
      std::vector<std::size_t> first(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(i));
      if (rank_of(stack(first)) < static_cast<Index>(i))
        fail(md.where_engaged, "mode \"" + md.name + "\": \"" + elements_[rows[i - 1]].name +
                                   "\" is redundant with the other constraints (statically indeterminate: its "
                                   "reaction torque would be undefined)");
    }
  auto try_add = [&](std::size_t element) {
    auto r = rows;
    r.push_back(element);
    if (rank_of(stack(r)) == static_cast<Index>(r.size())) {
      rows = r;
      return true;
    }
    return false;
  };
  if (engine_held && owc_element_ != npos && try_add(owc_element_)) v.owc_row = static_cast<std::ptrdiff_t>(rows.size() - 1);
  if (wheels_held && wheel_brake_element_ != npos && try_add(wheel_brake_element_))
    v.brake_row = static_cast<std::ptrdiff_t>(rows.size() - 1);
  if (rows.size() > static_cast<std::size_t>(kMaxRows)) fail(md.where, "too many constraints");

  const MatrixXd A = stack(rows);
  const Index r = A.rows();
  const Index d = n - r;
  if (d > kMaxDof) fail(md.where_free, "too many degrees of freedom (at most " + std::to_string(kMaxDof) + ")");

  std::vector<std::size_t> free_idx;
  for (const auto& f : md.free) free_idx.push_back(member_index(f));
  const bool base = !engine_held && !wheels_held;
  MatrixXd T(n, d);
  if (d > 0) {
    Eigen::FullPivLU<MatrixXd> lu(A.rows() > 0 ? A : MatrixXd::Zero(1, n));
    lu.setThreshold(kRankTolerance);
    const MatrixXd Nk = lu.kernel();
    auto determines = [&](const std::vector<std::size_t>& pick) {
      MatrixXd S(d, d);
      for (Index i = 0; i < d; ++i) S.row(i) = Nk.row(static_cast<Index>(pick[static_cast<std::size_t>(i)]));
      return rank_of(S) == d ? std::optional<MatrixXd>(Nk * S.inverse()) : std::nullopt;
    };
    std::optional<MatrixXd> found;
    std::vector<std::size_t> chosen;
    if (base) {
      if (static_cast<Index>(free_idx.size()) != d)
        fail(md.where_free, "mode \"" + md.name + "\" has " + std::to_string(d) + " degree(s) of freedom, but " +
                                std::to_string(free_idx.size()) + " free coordinate(s) were given: [" + join(md.free) +
                                "]");
      found = determines(free_idx);
      if (!found)
        fail(md.where_free, "mode \"" + md.name + "\": the free coordinates [" + join(md.free) +
                                "] do not determine all member speeds (rank check failed; choose members whose "
                                "speeds are independent in this mode)");
      chosen = free_idx;
    } else {
      // Prefer the mode's own free coordinates minus the held members, then any members.
      std::vector<std::size_t> pool;
      for (auto f : free_idx)
        if (!(engine_held && f == owc_member_) && !(wheels_held && f == find_role(Role::wheels))) pool.push_back(f);
      auto pick = [&](const std::vector<std::size_t>& p) {
        found = determines(p);
        if (found) chosen = p;
        return found.has_value();
      };
      if (!for_each_subset(pool, static_cast<std::size_t>(d), pick)) {
        std::vector<std::size_t> all;
        for (std::size_t i = 0; i < member_count(); ++i) all.push_back(i);
        if (!for_each_subset(all, static_cast<std::size_t>(d), pick))
          fail(md.where_free, "internal: no free coordinates for a held variant of mode \"" + md.name + "\"");
      }
    }
    T = *found;
    const double scale = T.cwiseAbs().maxCoeff();
    for (Index i = 0; i < T.size(); ++i)
      if (std::abs(T.data()[i]) < 1e-13 * scale) T.data()[i] = 0.0;
    for (Index k = 0; k < d; ++k) {
      T.row(static_cast<Index>(chosen[static_cast<std::size_t>(k)])).setZero();
      T(static_cast<Index>(chosen[static_cast<std::size_t>(k)]), k) = 1.0;
    }
    for (Index k = 0; k < d; ++k) v.free[static_cast<std::size_t>(k)] = chosen[static_cast<std::size_t>(k)];
  } else if (base) {
    fail(md.where_free, "mode \"" + md.name + "\" has no free coordinate: its constraints hold every member at rest");
  }
  v.dof = static_cast<std::size_t>(d);
  v.T = T;
  v.A = A;
  for (std::size_t i = 0; i < rows.size(); ++i) v.row_element[i] = rows[i];
  const auto wi = find_role(Role::wheels);
  v.wheels_grounded = wi != npos && (d == 0 || T.row(static_cast<Index>(wi)).cwiseAbs().maxCoeff() == 0.0);
  fill_dynamics(v);
  return v;
}

void Transmission::fill_dynamics(Variant& v) const {
  const auto n = static_cast<Index>(member_count());
  const MatrixXd T = v.T;
  const MatrixXd A = v.A;
  const MatrixXd J = inertia_.asDiagonal().toDenseMatrix();
  const Index d = T.cols();
  MatrixXd G = MatrixXd::Zero(d, n);
  MatrixXd M = MatrixXd::Zero(d, d);
  if (d > 0) {
    M = T.transpose() * J * T;
    Eigen::LLT<MatrixXd> llt(M);
    // Without inertia on some free coordinate the step is undefined; it may still be
    // added as external inertia, so this is checked when the step is taken.
    v.dynamics_ok = llt.info() == Eigen::Success && M.diagonal().minCoeff() > 0.0;
    if (v.dynamics_ok) G = llt.solve(T.transpose());
  }
  v.M = M;
  v.G = G;
  const MatrixXd I = MatrixXd::Identity(n, n);
  MatrixXd R = MatrixXd::Zero(A.rows(), n);
  if (A.rows() > 0) R = (A * A.transpose()).ldlt().solve(A * (I - J * T * G));
  v.R = R;
  v.P = T * G * J;
}

// --- queries ---------------------------------------------------------------------------

const KinematicMap& Transmission::kinematic_map(std::size_t mode, bool engine_held) const {
  return variant(mode, engine_held, false).T;
}
std::span<const std::size_t> Transmission::free_coordinates(std::size_t mode, bool engine_held) const {
  const auto& v = variant(mode, engine_held, false);
  return {v.free.data(), v.dof};
}
const ConstraintMatrix& Transmission::constraint_matrix(std::size_t mode, bool engine_held) const {
  return variant(mode, engine_held, false).A;
}
std::vector<std::string> Transmission::constraint_labels(std::size_t mode, bool engine_held) const {
  const auto& v = variant(mode, engine_held, false);
  std::vector<std::string> out;
  for (Index i = 0; i < v.A.rows(); ++i) out.push_back(elements_[v.row_element[static_cast<std::size_t>(i)]].name);
  return out;
}
const DofMatrix& Transmission::reflected_inertia(std::size_t mode, bool engine_held) const {
  return variant(mode, engine_held, false).M;
}
std::size_t Transmission::degrees_of_freedom(std::size_t mode, bool engine_held) const {
  return variant(mode, engine_held, false).dof;
}
std::vector<std::size_t> Transmission::engaged_clutches(std::size_t mode) const {
  std::vector<std::size_t> out;
  const auto offset = desc_.planetaries.size() + desc_.meshes.size();
  for (auto k : mode_elements_.at(mode)) out.push_back(k - offset);
  return out;
}

MemberVector Transmission::speeds_given(std::size_t mode, bool engine_held,
                                        const std::vector<std::pair<std::size_t, double>>& known) const {
  const auto& v = variant(mode, engine_held, false);
  const auto n = static_cast<Index>(member_count());
  const auto d = static_cast<Index>(v.dof);
  const auto k = static_cast<Index>(known.size());
  MatrixXd S(k, d);
  Eigen::VectorXd b(k);
  for (Index i = 0; i < k; ++i) {
    S.row(i) = v.T.row(static_cast<Index>(known[static_cast<std::size_t>(i)].first));
    b[i] = known[static_cast<std::size_t>(i)].second;
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(d);
  if (d > 0) {
    if (rank_of(S) < d)
      throw std::invalid_argument("mode \"" + desc_.modes[mode].name + "\": the given speeds do not determine the others");
    q = S.colPivHouseholderQr().solve(b);
  }
  if (k > 0 && (S * q - b).norm() > 1e-9 * (1.0 + b.norm()))
    throw std::invalid_argument("mode \"" + desc_.modes[mode].name + "\": the given speeds are inconsistent with its kinematics");
  MemberVector w = MemberVector::Zero(n);
  if (d > 0) w = v.T * q;
  return w;
}

MemberVector Transmission::speeds_at(std::size_t mode, double wheels_rad_s, double engine_rad_s) const {
  const auto e = owc_member_ != npos ? owc_member_ : role_index(Role::engine);
  return speeds_given(mode, false, {{role_index(Role::wheels), wheels_rad_s}, {e, engine_rad_s}});
}

TransmissionState Transmission::state_at(std::size_t mode, double wheels_rad_s, double engine_rad_s) const {
  const bool held = owc_member_ != npos && engine_rad_s == 0.0;
  return make_state(mode, held, speeds_at(mode, wheels_rad_s, engine_rad_s));
}

TransmissionState Transmission::make_state(std::size_t mode, bool engine_held, const MemberVector& speeds) const {
  if (mode >= mode_count()) throw std::invalid_argument("make_state: no such mode");
  if (speeds.size() != static_cast<Index>(member_count())) throw std::invalid_argument("make_state: one speed per member expected");
  if (engine_held && owc_member_ == npos) throw std::invalid_argument("make_state: engine_held without a one-way clutch");
  const auto& v = variant(mode, engine_held, false);
  if ((v.A * speeds).norm() > 1e-9 * (1.0 + speeds.norm()))
    throw std::invalid_argument("make_state: speeds inconsistent with mode \"" + desc_.modes[mode].name + "\"" +
                                (engine_held ? " with the engine held" : ""));
  if (owc_member_ != npos && speeds[static_cast<Index>(owc_member_)] < 0.0)
    throw std::invalid_argument("make_state: the one-way clutch forbids a negative engine speed");
  TransmissionState s;
  s.mode = mode;
  s.engine_held = engine_held;
  s.speed_rad_s = v.P * speeds;  // removes rounding; the identity for consistent speeds
  return s;
}

double Transmission::itot(const MemberVector& w) const {
  const auto e = owc_member_ != npos ? owc_member_ : role_index(Role::engine);
  const double we = w[static_cast<Index>(e)];
  const double ww = w[static_cast<Index>(role_index(Role::wheels))];
  return we == 0.0 ? std::numeric_limits<double>::infinity() : ww / we;
}

double Transmission::member_ratio(std::size_t mode, std::size_t a, std::size_t b) const {
  const auto& T = variant(mode, false, false).T;
  const Eigen::RowVectorXd ta = T.row(static_cast<Index>(a)), tb = T.row(static_cast<Index>(b));
  const double nb = tb.squaredNorm();
  if (nb == 0.0) return std::numeric_limits<double>::quiet_NaN();
  const double k = ta.dot(tb) / nb;
  if ((ta - k * tb).norm() > 1e-12 * (1.0 + ta.norm())) return std::numeric_limits<double>::quiet_NaN();
  return k;
}

double Transmission::itot_at_rest(std::size_t mode, std::size_t member) const {
  const auto e = owc_member_ != npos ? owc_member_ : role_index(Role::engine);
  try {
    return itot(speeds_given(mode, false, {{member, 0.0}, {e, 1.0}}));
  } catch (const std::invalid_argument&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

double Transmission::synchronous_itot(std::size_t from, std::size_t to) const {
  const auto& v = variant(from, false, false);
  const auto& now = mode_elements_.at(from);
  std::vector<std::size_t> fresh;
  for (auto k : mode_elements_.at(to))
    if (std::find(now.begin(), now.end(), k) == now.end()) fresh.push_back(k);
  const auto nan = std::numeric_limits<double>::quiet_NaN();
  if (fresh.empty() || v.dof == 0) return nan;
  const auto d = static_cast<Index>(v.dof);
  const auto e = owc_member_ != npos ? owc_member_ : role_index(Role::engine);
  // Slips of the newly engaged clutches are linear in q: rows element_row * T; ask them
  // zero with w_engine = 1.
  MatrixXd S(static_cast<Index>(fresh.size()) + 1, d);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(S.rows());
  const MatrixXd T = v.T;
  for (std::size_t i = 0; i < fresh.size(); ++i) S.row(static_cast<Index>(i)) = element_rows_[fresh[i]] * T;
  S.row(S.rows() - 1) = T.row(static_cast<Index>(e));
  b[b.size() - 1] = 1.0;
  if (rank_of(S) < d) return nan;
  const Eigen::VectorXd q = S.colPivHouseholderQr().solve(b);
  if ((S * q - b).norm() > 1e-9) return nan;
  const MemberVector w = v.T * q;
  return itot(w);
}

double Transmission::kinetic_energy_j(const TransmissionState& s) const {
  return 0.5 * s.speed_rad_s.cwiseProduct(s.speed_rad_s).dot(inertia_);
}

// Inline: the step asks for four of them.
inline double Transmission::drag_torque(const Drag& g, double w) {
  if (w == 0.0) return 0.0;
  const double a = std::abs(w);
  const double magnitude = !g.tabulated ? g.c0 + g.c1 * a + g.c2 * a * a : std::max(0.0, g.table(a));
  // tanh(x) rounds to +-1 in double beyond |x| = 19.1 (1 - tanh x = 2 exp(-2x) < 2^-54 there):
  // skip the call.
  const double x = w * g.inv_smoothing;
  const double s = x > 19.1 ? 1.0 : x < -19.1 ? -1.0 : std::tanh(x);
  return -s * magnitude;
}

MemberVector Transmission::drag_nm(const MemberVector& speeds_rad_s) const {
  MemberVector d = MemberVector::Zero(static_cast<Eigen::Index>(member_count()));
  if (!drag_enabled_) return d;
  for (std::size_t k = 0; k < dragged_count_; ++k) {
    const auto m = dragged_[k];
    d[static_cast<Eigen::Index>(m)] = drag_torque(drag_[m], speeds_rad_s[static_cast<Eigen::Index>(m)]);
  }
  return d;
}

// --- the step ---------------------------------------------------------------------------

namespace {
// y = M x, for the small matrices of advance() (at most 16 x 16): coefficient-wise, inline,
// on plain arrays. Eigen's general kernel, its resizes and its memset/memcpy calls cost more
// than these sizes need. Summed as y_i = m_i0 x_0 + m_i1 x_1 + ... in that order whatever the
// kernel, so the specialised ones below give bit for bit the same results.
template <class Matrix>
inline void multiply_small(const Matrix& m, const double* x, double* y) {
  const Index rows = m.rows(), cols = m.cols();
  const double* a = m.data();  // column-major, leading dimension = rows
  if (cols == 0) {
    for (Index i = 0; i < rows; ++i) y[i] = 0.0;
    return;
  }
  for (Index i = 0; i < rows; ++i) y[i] = a[i] * x[0];
  for (Index j = 1; j < cols; ++j) {
    const double xj = x[j];
    const double* col = a + j * rows;
    for (Index i = 0; i < rows; ++i) y[i] += col[i] * xj;
  }
}
// The step's two products with the mode's degrees of freedom d known at compile time (one or
// two in every practical mode): G tau (d x n) and T q (n x d).
template <int D>
inline void dof_by_member(const double* g, const double* x, Index n, double* y) {
  double acc[D];
  for (int k = 0; k < D; ++k) acc[k] = g[k] * x[0];
  for (Index j = 1; j < n; ++j)
    for (int k = 0; k < D; ++k) acc[k] += g[j * D + k] * x[j];
  for (int k = 0; k < D; ++k) y[k] = acc[k];
}
template <int D>
inline void member_by_dof(const double* t, const double* q, Index n, double* y) {
  for (Index i = 0; i < n; ++i) {
    double acc = t[i] * q[0];
    for (int k = 1; k < D; ++k) acc += t[k * n + i] * q[k];
    y[i] = acc;
  }
}
// n: the member count (G's columns, T's rows), a compile-time constant where the caller has one.
inline void times_g(const DofByMember& g, const double* tau, Index n, double* qdot) {
  switch (g.rows()) {
    case 1: dof_by_member<1>(g.data(), tau, n, qdot); break;
    case 2: dof_by_member<2>(g.data(), tau, n, qdot); break;
    default: multiply_small(g, tau, qdot);
  }
}
inline void times_t(const KinematicMap& t, const double* q, Index n, double* w) {
  switch (t.cols()) {
    case 1: member_by_dof<1>(t.data(), q, n, w); break;
    case 2: member_by_dof<2>(t.data(), q, n, w); break;
    default: multiply_small(t, q, w);
  }
}
// Row r of m (n columns) times x, summed in the order multiply_small() sums it (so bit for bit the same).
template <class Matrix>
inline double row_times(const Matrix& m, Index r, const double* x, Index n) {
  const Index rows = m.rows();
  const double* a = m.data();
  if (n == 0) return 0.0;
  double y = a[r] * x[0];
  for (Index j = 1; j < n; ++j) y += a[j * rows + r] * x[j];
  return y;
}
inline double kinetic_energy(const double* w, const double* inertia, Index n) {
  double e = 0.0;
  for (Index i = 0; i < n; ++i) e += w[i] * w[i] * inertia[i];
  return 0.5 * e;
}
}  // namespace

StepResult Transmission::advance(TransmissionState& state, const MemberVector& applied, double dt_s,
                                 double brake_nm) const {
  StepResult out;
  advance(state, applied, dt_s, brake_nm, out, StepDetail::reactions);
  return out;
}

void Transmission::advance(TransmissionState& state, const MemberVector& applied_nm, double dt_s, double brake_nm,
                           StepResult& out, StepDetail detail) const {
  // The step's loops run over the members: with their count a compile-time constant the
  // compiler unrolls them (a tenth fewer instructions in this step, measured on the NEDC; the
  // same operations in the same order, so the same results).
  static constexpr auto by_count = []<std::size_t... I>(std::index_sequence<I...>) {
    return std::array{&Transmission::advance_members<static_cast<int>(I)>...};
  }(std::make_index_sequence<kMaxMembers + 1>{});
  const std::size_t n = member_count();
  (this->*by_count[n <= static_cast<std::size_t>(kMaxMembers) ? n : 0])(state, applied_nm, dt_s, brake_nm, out, detail);
}

template <int N>
void Transmission::advance_members(TransmissionState& state, const MemberVector& applied_nm, double dt_s,
                                   double brake_nm, StepResult& out, StepDetail detail) const {
  const bool reactions = detail == StepDetail::reactions;
  const Index n = N > 0 ? Index{N} : static_cast<Index>(member_count());
  if (!(dt_s > 0.0) || applied_nm.size() != n || !(brake_nm >= 0.0) || state.speed_rad_s.size() != n) {
    throw std::invalid_argument(
        "Transmission::advance: expected dt_s > 0, one speed and one torque per member, brake torque >= 0");
  }
  out.engine_caught = out.engine_released = false;
  if (reactions) {
    out.constraint_nm.setZero(n);
    out.reaction_nm.setZero(static_cast<Index>(elements_.size()));
  } else {
    out.constraint_nm.resize(0);
    out.reaction_nm.resize(0);
  }
  out.drag_nm.resize(n);
  out.acceleration_rad_s2.resize(n);
  out.mean_speed_rad_s.resize(n);
  const auto wi = wheels();
  const auto ei = owc_member_;
  const double B = wi == npos ? 0.0 : brake_nm;
  const Index wI = static_cast<Index>(wi), eI = static_cast<Index>(ei);

  // Worked on in place: the speeds in the state, the last sub-step's drag and accelerations
  // in the result; the rest on the stack.
  double* w = state.speed_rad_s.data();
  double* drag = out.drag_nm.data();
  double* wdot = out.acceleration_rad_s2.data();
  double* mean = out.mean_speed_rad_s.data();
  const double* applied = applied_nm.data();
  const double* inertia = inertia_.data();
  bool eh = state.engine_held && ei != npos;
  // The kinetic energy change is a check for the tests (reactions); the step loop audits the
  // energies itself.
  const double ke0 = reactions ? kinetic_energy(w, inertia, n) : 0.0;
  double e_in = 0, e_drag = 0, e_brake = 0, impact = 0;
  double remaining = dt_s;
  constexpr int kMaxSubsteps = 8;

  double tau[kMaxMembers], w1[kMaxMembers], mid[kMaxMembers], projected[kMaxMembers], qdot[kMaxDof], q[kMaxDof], lambda[kMaxRows];
  for (Index i = 0; i < n; ++i) drag[i] = 0.0;  // members without drag stay at 0
  const std::size_t dragged = drag_enabled_ ? dragged_count_ : 0;
  for (int sub = 0; sub < kMaxSubsteps && remaining > 0.0; ++sub) {
    for (std::size_t k = 0; k < dragged; ++k) {
      const auto m = static_cast<Index>(dragged_[k]);
      drag[m] = drag_torque(drag_[dragged_[k]], w[m]);  // an active curve: only those are listed
    }
    // Active set of the one-way clutch and the friction brake.
    bool wh = B > 0.0 && w[wI] == 0.0;
    double brake_dir = (B > 0.0 && w[wI] != 0.0) ? (w[wI] > 0.0 ? -1.0 : 1.0) : 0.0;
    const Variant* v = nullptr;
    for (int it = 0; it < 6; ++it) {
      v = &variant(state.mode, eh, wh);
      if (!v->dynamics_ok)
        throw std::logic_error("Transmission::advance: a free coordinate of mode \"" + desc_.modes[state.mode].name +
                               "\" carries no inertia (set inertia_kgm2 or add external inertia)");
      for (Index i = 0; i < n; ++i) tau[i] = applied[i] + drag[i];
      if (B > 0.0 && !wh) tau[wI] += brake_dir * B;
      times_g(v->G, tau, n, qdot);
      // All the reactions, or (the step loop) only those the active set and the brake need.
      if (reactions) {
        multiply_small(v->R, tau, lambda);
      } else {
        if (v->owc_row >= 0) lambda[v->owc_row] = row_times(v->R, v->owc_row, tau, n);
        if (v->brake_row >= 0) lambda[v->brake_row] = row_times(v->R, v->brake_row, tau, n);
      }
      bool changed = false;
      if (eh && v->owc_row >= 0 && -lambda[v->owc_row] < 0.0) {
        eh = false;  // holding would pull the engine backwards: the torques turn it forward
        out.engine_released = true;
        changed = true;
      } else if (wh && v->brake_row >= 0 && std::abs(lambda[v->brake_row]) > B) {
        wh = false;  // breakaway: the brake slips, opposing the way the wheels start to turn
        brake_dir = -lambda[v->brake_row] > 0.0 ? 1.0 : -1.0;
        changed = true;
      }
      if (!changed) break;
    }
    const auto dof = static_cast<Index>(v->dof);
    if (dof > 0) times_t(v->T, qdot, n, wdot);
    else for (Index i = 0; i < n; ++i) wdot[i] = 0.0;

    // Events inside the sub-step: the engine reaching zero, the braked wheels reaching zero.
    double h = remaining;
    int event = 0;
    const bool last = sub == kMaxSubsteps - 1;
    if (!eh && ei != npos && wdot[eI] < 0.0) {
      const double t = w[eI] / -wdot[eI];
      if (t < h) h = std::max(t, 0.0), event = 1;
    }
    if (B > 0.0 && !wh && w[wI] != 0.0 && w[wI] * wdot[wI] < 0.0) {
      const double t = -w[wI] / wdot[wI];
      if (t < h) h = t, event = 2;
    }
    if (last) h = remaining;

    for (Index k = 0; k < dof; ++k) q[k] = w[static_cast<Index>(v->free[static_cast<std::size_t>(k)])] + h * qdot[k];
    if (dof > 0) times_t(v->T, q, n, w1);
    else for (Index i = 0; i < n; ++i) w1[i] = 0.0;
    double p_in = 0.0, p_drag = 0.0;
    for (Index i = 0; i < n; ++i) {
      mid[i] = 0.5 * (w[i] + w1[i]);
      mean[i] = sub == 0 ? mid[i] : mean[i] + h * mid[i];  // a split step: h-weighted sum (first term below)
    }
    // The input power, like the kinetic-energy change, is the tests' check (reactions): the step
    // loop audits the powers it applied at the mean speeds itself.
    if (reactions)
      for (Index i = 0; i < n; ++i) p_in += applied[i] * mid[i];
    if (sub == 0 && h < remaining)
      for (Index i = 0; i < n; ++i) mean[i] *= h;
    // Over the dragged members only, in member order: the others' zero terms leave the sum as it is.
    for (std::size_t k = 0; k < dragged; ++k) {
      const auto m = static_cast<Index>(dragged_[k]);
      p_drag += drag[m] * mid[m];
    }
    e_in += h * p_in;
    e_drag -= h * p_drag;
    if (B > 0.0 && !wh) e_brake -= h * brake_dir * B * mid[wI];

    if (reactions) {
      out.reaction_nm.setZero();
      const Index rows = v->A.rows();
      for (Index r = 0; r < rows; ++r) out.reaction_nm[static_cast<Index>(v->row_element[static_cast<std::size_t>(r)])] = -lambda[r];
      // Constraint torque on the members, -A' lambda.
      const double* a = v->A.data();
      for (Index j = 0; j < n; ++j) {
        double c = 0.0;
        for (Index r = 0; r < rows; ++r) c += a[j * rows + r] * lambda[r];
        out.constraint_nm[j] = -c;
      }
    }
    out.wheels_held = wh || (B > 0.0 && v->wheels_grounded);
    out.wheel_brake_nm = 0.0;
    if (B > 0.0) out.wheel_brake_nm = wh ? (v->brake_row >= 0 ? -lambda[v->brake_row] : 0.0) : brake_dir * B;
    if (reactions && wheel_brake_element_ != npos) out.reaction_nm[static_cast<Index>(wheel_brake_element_)] = out.wheel_brake_nm;

    const bool engine_crossed = !eh && ei != npos && w1[eI] < 0.0;
    if (event == 1 || engine_crossed) {
      eh = true;
      out.engine_caught = true;
    }
    const bool wheels_crossed = B > 0.0 && !wh && w[wI] != 0.0 && w1[wI] * w[wI] <= 0.0;
    if (event == 2 || wheels_crossed) wh = true;
    if (event != 0 || engine_crossed || wheels_crossed) {
      // The hold catches the member at (numerically) zero speed: project with the
      // inertia metric (a plastic engagement impulse) so the held speed is exactly 0.
      const double before = kinetic_energy(w1, inertia, n);
      multiply_small(variant(state.mode, eh, wh).P, w1, projected);
      for (Index i = 0; i < n; ++i) w1[i] = projected[i];
      impact += before - kinetic_energy(w1, inertia, n);
    }
    for (Index i = 0; i < n; ++i) w[i] = w1[i];
    remaining -= h;
    out.substeps = sub + 1;
  }
  state.engine_held = eh;
  if (out.substeps > 1)
    for (Index i = 0; i < n; ++i) mean[i] /= dt_s;
  out.power_in_w = e_in / dt_s;
  out.drag_loss_w = e_drag / dt_s;
  out.brake_loss_w = e_brake / dt_s;
  out.impact_loss_j = impact;
  out.kinetic_energy_change_j = reactions ? kinetic_energy(w, inertia, n) - ke0 : 0.0;
}

// --- shifts -----------------------------------------------------------------------------

ShiftResult Transmission::slip_report(const TransmissionState& s, std::size_t new_mode) const {
  if (new_mode >= mode_count()) throw std::invalid_argument("shift: no such mode");
  ShiftResult r;
  r.ok = true;
  const auto offset = desc_.planetaries.size() + desc_.meshes.size();
  const auto& now = mode_elements_[s.mode];
  for (auto k : mode_elements_[new_mode]) {
    if (std::find(now.begin(), now.end(), k) != now.end()) continue;
    if (r.count == kMaxShiftClutches) break;
    const auto& c = desc_.clutches[k - offset];
    const auto& e = elements_[k];
    ClutchSlip cs;
    cs.clutch = k - offset;
    const double wa = s.speed_rad_s[static_cast<Index>(c.is_brake ? e.member : e.other)];
    const double wb = c.is_brake ? 0.0 : s.speed_rad_s[static_cast<Index>(e.member)];
    cs.slip_rad_s = wa - wb;
    const double ref = std::max(std::abs(wa), std::abs(wb));
    cs.relative = ref > 0.0 ? cs.slip_rad_s / ref : 0.0;
    cs.synchronous = std::abs(cs.slip_rad_s) <= std::max(desc_.sync_tolerance_rad_s, desc_.sync_tolerance_relative * ref);
    r.ok = r.ok && cs.synchronous;
    r.worst_relative_slip = std::max(r.worst_relative_slip, std::abs(cs.relative));
    r.engaged[r.count++] = cs;
  }
  return r;
}

std::size_t Transmission::overlap_mode(std::size_t a, std::size_t b) const {
  if (a >= mode_count() || b >= mode_count()) throw std::invalid_argument("overlap_mode: no such mode");
  std::vector<std::size_t> both = mode_elements_[a];
  both.insert(both.end(), mode_elements_[b].begin(), mode_elements_[b].end());
  std::sort(both.begin(), both.end());
  both.erase(std::unique(both.begin(), both.end()), both.end());
  for (std::size_t m = 0; m < mode_count(); ++m) {
    std::vector<std::size_t> own = mode_elements_[m];
    std::sort(own.begin(), own.end());
    if (m != a && m != b && own == both) return m;
  }
  return npos;
}

ShiftResult Transmission::synchronous_slip(const TransmissionState& s, std::size_t new_mode) const {
  return slip_report(s, new_mode);
}

ShiftResult Transmission::shift(TransmissionState& s, std::size_t new_mode, bool crossed_synchronous) const {
  ShiftResult r = slip_report(s, new_mode);
  if (!r.ok && !crossed_synchronous) return r;
  r.ok = true;
  const double before = 0.5 * s.speed_rad_s.cwiseProduct(s.speed_rad_s).dot(inertia_);
  const MemberVector w = variant(new_mode, s.engine_held, false).P * s.speed_rad_s;
  s.speed_rad_s = w;
  s.mode = new_mode;
  r.kinetic_energy_loss_j = before - 0.5 * w.cwiseProduct(w).dot(inertia_);
  return r;
}

}  // namespace hevsim::transmission
