#pragma once
// A general planetary transmission model built from a TransmissionDescription.
//
// SIGN CONVENTION (the project's, stated once here):
//   * member speeds w_i (rad/s) are positive in each member's forward direction; the
//     wheels member is positive when the car moves forward;
//   * an applied torque on a member is positive in its positive speed direction, so the
//     power it puts in is tau_i * w_i; a machine torque is positive when motoring in that
//     sense (the caller passes engine, machine, road-load and brake torques this way);
//   * reaction_nm of an element is the torque the element applies to its reported
//     member (see element list below); drag_nm is the drag torque on each member
//     (it opposes motion, drag_nm * w <= 0).
//
// Model. n rigid members with diagonal inertia J (own + external inertia). Each mode
// engages some clutches and brakes; together with the Willis relations and meshes they
// give linear constraints A w = 0 (one row each, normalised so the reported member's
// coefficient is 1). The mode's chosen free coordinates q (a subset of member speeds)
// determine all speeds: w = T q with A T = 0 and T[free, :] = I. Equations of motion
// (the saddle-point system, solved in reduced form):
//     [ J  A' ] [ wdot   ]   [ tau ]        M = T' J T,  qdot = M^-1 T' tau,
//     [ A  0  ] [ lambda ] = [ 0   ]   =>   wdot = T qdot,
//                                           lambda = (A A')^-1 A (tau - J wdot),
// where tau = applied + drag + friction-brake torque, and the constraint torque on the
// members is -A' lambda. Every matrix (T, M^-1 T', the reaction map, the projection
// T M^-1 T' J) is precomputed at construction for each mode x {engine free, engine held
// by the one-way clutch} x {wheels free, wheels held by the friction brake}; advance()
// only multiplies small fixed-maximum-size matrices and never allocates.
//
// Unilateral and friction elements (resolved by an active-set test each sub-step):
//   * one-way clutch: held (w_e = 0) while its reaction on the engine is >= 0; released
//     when holding would need a negative reaction (the torques turn the engine forward).
//     While free, a step in which w_e would cross zero is split at the crossing and the
//     rest of the step is taken held, so w_e never goes negative;
//   * friction brake at the wheels, requested magnitude B >= 0: while the wheels turn it
//     applies -B sign(w); a step in which w would cross zero is split there; at rest the
//     wheels are held while the holding torque is within B, otherwise the brake slips
//     with torque B opposing the breakaway direction. A stopped car with enough brake
//     stays at exactly w = 0.
// Integration: explicit (semi-implicit in the sense that the kinematic map is applied
// after the update) Euler on the free coordinates, q += h qdot, w = T q, drag evaluated
// at the sub-step start. Powers in StepResult are step averages evaluated at mid-step
// speeds, so that   dKE = (power_in_w - drag_loss_w - brake_loss_w) * dt - impact_loss_j
// holds to rounding (impact_loss_j: the tiny plastic loss of the projection when the
// one-way clutch or the brake catches a member; it is O(rounding)).
//
// Preconditions: a TransmissionState comes from make_state()/state_at() (speeds
// consistent with its mode, w_engine >= 0); dt_s > 0; external inertias are set before
// the simulation starts (setting one recomputes the per-mode matrices).
#include <array>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "numerics/table.h"
#include "transmission/description.h"

namespace hevsim::transmission {

inline constexpr int kMaxMembers = 16;
inline constexpr int kMaxDof = 8;
inline constexpr int kMaxRows = 16;
inline constexpr int kMaxElements = 32;

using MemberVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxMembers, 1>;
using ElementVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxElements, 1>;
using DofVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
// The modes' matrices, built with the transmission and only read afterwards: sized to the
// transmission (a fixed capacity of 16 members would make each mode's four variants 35 kB, and
// every page of them touched while loading is a page fault).
using KinematicMap = Eigen::MatrixXd;      // T (n x d)
using ConstraintMatrix = Eigen::MatrixXd;  // A (r x n)
using DofMatrix = Eigen::MatrixXd;         // d x d
using DofByMember = Eigen::MatrixXd;       // d x n
using MemberMatrix = Eigen::MatrixXd;      // n x n

inline constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

// The elements that can carry a reaction torque, in this order: planetary sets, meshes,
// clutches and brakes (file order), the one-way clutch, the wheel friction brake.
enum class ElementKind { planetary, mesh, clutch, brake, one_way_clutch, wheel_brake };
struct Element {
  ElementKind kind;
  std::string name;
  std::size_t member = npos;  // the member whose torque reaction_nm reports:
                              // planetary: sun; mesh: a; clutch: b (torque passed from a
                              // into b); brake/one-way clutch/wheel brake: the held member
  std::size_t other = npos;   // clutch: a; mesh: b
};

struct TransmissionState {
  std::size_t mode = 0;
  bool engine_held = false;  // one-way clutch engaged: w_engine = 0 exactly
  MemberVector speed_rad_s;  // one per member
};

struct StepResult {
  MemberVector acceleration_rad_s2;  // at the end of the step (last sub-step)
  MemberVector mean_speed_rad_s;     // step average of each speed, the powers' speeds (a split step
                                     // weights its sub-steps' mid speeds; else the mid-step speed)
  MemberVector drag_nm;              // drag torque on each member (last sub-step)
  MemberVector constraint_nm;        // total constraint torque on each member, -A' lambda
  ElementVector reaction_nm;         // per element(); 0 for elements not engaged
  double wheel_brake_nm = 0;         // friction-brake torque on the wheels (slipping or holding)
  bool wheels_held = false;          // the brake holds the wheels at rest at the end of the step
  double power_in_w = 0;             // sum applied_i * w_i, step average at mid-step speeds
                                     // (StepDetail::reactions only: 0 with powers)
  double drag_loss_w = 0;            // -sum drag_i * w_i >= 0, step average
  double brake_loss_w = 0;           // friction-brake slip loss >= 0, step average
  double kinetic_energy_change_j = 0;  // StepDetail::reactions only (0 with powers)
  double impact_loss_j = 0;
  int substeps = 0;
  bool engine_caught = false;    // the one-way clutch engaged during the step
  bool engine_released = false;  // ... or released
};

enum class StepDetail { powers, reactions };

struct ClutchSlip {
  std::size_t clutch = npos;  // index into clutches()
  double slip_rad_s = 0;      // w_a - w_b (brake: w_member)
  double relative = 0;        // slip / max(|w_a|, |w_b|) (0 when both are at rest)
  bool synchronous = false;   // within the description's tolerance
};
inline constexpr std::size_t kMaxShiftClutches = 8;
// Fixed-size so that the control may ask synchronous_slip() every step without allocating.
struct ShiftResult {
  bool ok = false;                   // all newly engaged clutches synchronous
  std::size_t count = 0;             // clutches engaged by the shift: engaged[0 .. count)
  std::array<ClutchSlip, kMaxShiftClutches> engaged{};
  double worst_relative_slip = 0;    // largest |relative| among them
  double kinetic_energy_loss_j = 0;  // of the projection onto the new mode (0 if synchronous)
  std::span<const ClutchSlip> slips() const { return {engaged.data(), count}; }
};

class Transmission final {
 public:
  // Validates and precomputes. Throws io::DataError naming the file:line:key for
  // impossible descriptions (unknown or duplicate names, a mode whose free coordinates
  // do not determine the speeds, redundant constraints, ...).
  explicit Transmission(TransmissionDescription description);
  static Transmission load(const std::filesystem::path& file);

  const TransmissionDescription& description() const { return desc_; }
  std::size_t member_count() const { return desc_.members.size(); }
  std::size_t mode_count() const { return desc_.modes.size(); }
  const std::vector<Element>& elements() const { return elements_; }
  std::size_t element_index(std::string_view name) const;  // throws if unknown

  // Member indices: by name, by role (npos when no member has it), or throwing.
  std::size_t member_index(std::string_view name) const;
  std::size_t find_role(Role role) const;
  std::size_t role_index(Role role) const;
  std::size_t member_with_symbol(std::string_view symbol) const;  // npos if none
  std::size_t mode_index(std::string_view name) const;
  // The mode with this role (npos when none has it), or throwing with the file.
  std::size_t find_mode_role(ModeRole role) const;
  std::size_t mode_role_index(ModeRole role) const;
  std::size_t engine() const { return owc_member_; }  // the one-way clutch's member (npos if none)
  std::size_t wheels() const { return wheels_member_; }
  bool has_one_way_clutch() const { return owc_member_ != npos; }

  // External inertia per member (engine, machine rotors, vehicle m r^2 + wheels at the
  // wheels member). set replaces, add accumulates; both recompute the per-mode matrices
  // (allocates: call at set-up, not in the loop).
  void set_external_inertia(std::size_t member, double inertia_kgm2);
  void add_external_inertia(std::size_t member, double inertia_kgm2);
  // Several at once: the variants' dynamics are computed once, not once per member.
  struct ExternalInertia {
    std::size_t member;
    double inertia_kgm2;
  };
  void add_external_inertias(std::initializer_list<ExternalInertia> inertias);
  // Total inertia per member (own + external).
  const MemberVector& inertia_kgm2() const { return inertia_; }
  // Drag on/off (for energy tests and drag-free analyses).
  void set_drag_enabled(bool on) { drag_enabled_ = on; }
  // The drag torque on each member at these speeds (as advance() applies it; zero with drag
  // off): for quasi-static analyses such as the optimal-control bound (src/optimal).
  MemberVector drag_nm(const MemberVector& speeds_rad_s) const;

  // Per mode and one-way-clutch state: the kinematics and constraints.
  const KinematicMap& kinematic_map(std::size_t mode, bool engine_held = false) const;    // T, w = T q
  std::span<const std::size_t> free_coordinates(std::size_t mode, bool engine_held = false) const;
  const ConstraintMatrix& constraint_matrix(std::size_t mode, bool engine_held = false) const;  // A
  std::vector<std::string> constraint_labels(std::size_t mode, bool engine_held = false) const; // one per row of A
  const DofMatrix& reflected_inertia(std::size_t mode, bool engine_held = false) const;   // T' J T
  std::size_t degrees_of_freedom(std::size_t mode, bool engine_held = false) const;
  std::vector<std::size_t> engaged_clutches(std::size_t mode) const;  // indices into clutches()
  const std::vector<ClutchDesc>& clutches() const { return desc_.clutches; }

  // Kinematic helpers (for set-up and control; these may allocate).
  // Member speeds for the given known member speeds in a mode; throws unless they
  // determine all speeds consistently.
  MemberVector speeds_given(std::size_t mode, bool engine_held,
                            const std::vector<std::pair<std::size_t, double>>& known) const;
  // Member speeds for (wheels, engine) speeds; the engine-held variant when engine = 0
  // and the mode has one free coordinate fewer there.
  MemberVector speeds_at(std::size_t mode, double wheels_rad_s, double engine_rad_s) const;
  TransmissionState state_at(std::size_t mode, double wheels_rad_s, double engine_rad_s) const;
  // Checks consistency (residual of A w) and w_engine >= 0; throws std::invalid_argument.
  TransmissionState make_state(std::size_t mode, bool engine_held, const MemberVector& speeds) const;
  double itot(const MemberVector& speeds) const;  // w_wheels / w_engine (inf at w_engine = 0)
  // w_a / w_b when it is fixed in the mode (rows of T proportional), else NaN.
  double member_ratio(std::size_t mode, std::size_t a, std::size_t b) const;
  // Itot in a mode at the point where member m is at rest (NaN if not unique).
  double itot_at_rest(std::size_t mode, std::size_t member) const;
  // Itot at which every clutch newly engaged by from -> to is synchronous (NaN if none).
  double synchronous_itot(std::size_t from, std::size_t to) const;
  double kinetic_energy_j(const TransmissionState& s) const;
  // The mode that engages exactly the clutches and brakes of `a` and of `b` together (npos if
  // the description has none): the transmission during a shift between them, both dogs closed.
  // Where the two modes share a synchronous ratio it is a fixed ratio, that ratio.
  std::size_t overlap_mode(std::size_t a, std::size_t b) const;

  // The simulation step. Updates `state` in place (speeds, engine_held) and reports.
  // applied_nm: one torque per member (engine, machines, road load at the wheels ...);
  // wheel_brake_nm >= 0: requested friction-brake torque magnitude at the wheels.
  // Does not allocate.
  StepResult advance(TransmissionState& state, const MemberVector& applied_nm, double dt_s,
                     double wheel_brake_nm = 0.0) const;
  // The same, into a result the caller keeps (the step loop: no copy of the result). With
  // StepDetail::powers the element reactions and constraint torques are not computed
  // (reaction_nm and constraint_nm come back empty, kinetic_energy_change_j and power_in_w 0):
  // the simulation needs only the speeds, mean speeds, accelerations, brake torque and the drag
  // and brake losses, and audits the kinetic energy and the input power itself; the reactions
  // are a third of the step's cost.
  void advance(TransmissionState& state, const MemberVector& applied_nm, double dt_s, double wheel_brake_nm,
               StepResult& result, StepDetail detail) const;

  // Mode shifts. synchronous_slip reports how far from synchronous each clutch newly
  // engaged by the shift is (state unchanged); shift performs it when all are within the
  // tolerance, or when the caller saw their slips pass through zero within the last step
  // (`crossed_synchronous`: the clutches met between two steps): the speeds are projected onto
  // the new mode's kinematics with the inertia metric (the engagement impulse), which leaves
  // them unchanged when synchronous.
  ShiftResult synchronous_slip(const TransmissionState& state, std::size_t new_mode) const;
  ShiftResult shift(TransmissionState& state, std::size_t new_mode, bool crossed_synchronous = false) const;

 private:
  struct Variant {
    std::size_t dof = 0;
    std::array<std::size_t, kMaxDof> free{};
    KinematicMap T;
    ConstraintMatrix A;
    std::array<std::size_t, kMaxRows> row_element{};
    DofMatrix M;
    DofByMember G;          // M^-1 T'
    ConstraintMatrix R;     // lambda = R tau
    MemberMatrix P;         // projection T M^-1 T' J
    std::ptrdiff_t owc_row = -1, brake_row = -1;
    bool wheels_grounded = false;
    bool dynamics_ok = true;  // wheels at rest in this variant (held by brake or by the mode)
  };
  struct Drag {
    double c0 = 0, c1 = 0, c2 = 0, smoothing = 1, inv_smoothing = 1;  // 1 / smoothing: no division a step
    numerics::Table1D table;
    bool tabulated = false;  // the table, not the polynomial (a flag: the step asks every member)
    bool active = false;
  };

  const Variant& variant(std::size_t mode, bool engine_held, bool wheels_held) const {
    return variants_[mode * 4 + (engine_held ? 2 : 0) + (wheels_held ? 1 : 0)];
  }
  void build_variants();
  Variant build_variant(std::size_t mode, bool engine_held, bool wheels_held) const;
  void fill_dynamics(Variant& v) const;
  static double drag_torque(const Drag& curve, double w);
  // advance() with the member count known at compile time (N > 0: its loops unrolled) or not (0).
  template <int N>
  void advance_members(TransmissionState& state, const MemberVector& applied_nm, double dt_s, double wheel_brake_nm,
                       StepResult& result, StepDetail detail) const;
  ShiftResult slip_report(const TransmissionState& state, std::size_t new_mode) const;
  [[noreturn]] void fail(const std::string& where, const std::string& message) const;

  TransmissionDescription desc_;
  std::vector<Element> elements_;
  std::vector<Eigen::RowVectorXd> element_rows_;  // normalised constraint row of each element
  std::vector<std::vector<std::size_t>> mode_elements_;
  std::vector<Drag> drag_;
  std::array<std::size_t, kMaxMembers> dragged_{};  // members with a drag curve
  std::size_t dragged_count_ = 0;
  std::vector<Variant> variants_;
  MemberVector own_inertia_, external_inertia_, inertia_;
  std::size_t owc_member_ = npos, owc_element_ = npos, wheel_brake_element_ = npos;
  std::size_t wheels_member_ = npos;
  bool drag_enabled_ = true;
};

}  // namespace hevsim::transmission
