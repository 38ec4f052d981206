// `kpo pa10 fk Q1…Q7` and `kpo pa10 ik --position X Y Z --rotation R11…R33 [--seed Q1…Q7]`
// (docs/cli.md): forward and inverse kinematics of the PA10-7C
// (docs/kinematics.md#pa10-parameters).
//
// Units: joint angles are human-facing, so they are in DEGREES on input and output
// (docs/conventions.md#frames-and-units); `--radians` switches both to radians. Positions are
// metres, the rotation is the 3×3 matrix of the tool frame in the base frame, row by row (R11 R12
// R13 R21 … R33). `--model simulator` selects the 0.315/0.45/0.50/0.08 m geometry instead of that
// of docs/kinematics.md#pa10-parameters.
//
// ik without --seed returns the maximum-margin solution; with --seed, the solution that
// continues the seed (its branch and the nearest arm angle). Exit 1 when the pose has no
// in-limit solution (unreachable, joint limits, or a singular pose whose solution is not
// isolated); exit 2 for bad input (a NaN, a joint outside its limits, a matrix that is not a
// rotation).
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "kpo/robot/pa10.hpp"
#include "tool.hpp"

namespace {

using ordered_json = nlohmann::ordered_json;
using vec7 = Eigen::Matrix<double, 7, 1>;

// Removes `name V1 … Vn` from args and parses the n values; nullopt if `name` is absent.
std::optional<std::vector<double>> take_values(std::vector<std::string>& args,
                                               const std::string& name, std::size_t n) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] != name) continue;
    if (i + n >= args.size())
      throw kpo::tool::usage_error(name + " needs " + std::to_string(n) + " numbers");
    std::vector<double> v;
    for (std::size_t k = 1; k <= n; ++k)
      v.push_back(kpo::tool::parse_double(
          args[i + k], name + (name == "--seed" ? " joint " : " value ") + std::to_string(k)));
    args.erase(args.begin() + static_cast<std::ptrdiff_t>(i),
               args.begin() + static_cast<std::ptrdiff_t>(i + n + 1));
    return v;
  }
  return std::nullopt;
}

// Numbers for people: 8 significant digits, rounding noise below 5e-13 shown as 0.
double clean(double x) { return std::abs(x) < 5e-13 ? 0.0 : x; }
std::string num(double x) {
  std::ostringstream os;
  os.precision(8);
  os << clean(x);
  return os.str();
}

vec7 joints_from(const std::vector<double>& v, double scale) {
  vec7 q;
  for (int i = 0; i < 7; ++i) q(i) = v[static_cast<std::size_t>(i)] * scale;
  return q;
}

int run_fk(kpo::tool::context& ctx, const kpo::pa10& arm, bool json, double scale) {
  auto& args = ctx.args;
  kpo::tool::reject_unknown_options(args);
  if (args.size() != 7)
    throw kpo::tool::usage_error("pa10 fk needs 7 joint values Q1..Q7, got " +
                                 std::to_string(args.size()));
  std::vector<double> v;
  for (std::size_t i = 0; i < 7; ++i)
    v.push_back(kpo::tool::parse_double(args[i], "joint " + std::to_string(i + 1)));
  const vec7 q = joints_from(v, scale);
  arm.chain().check_limits(q);  // NaN or out-of-limit joint: invalid_kinematics, exit 2
  const Eigen::Isometry3d t = arm.forward(q);
  if (json) {
    ordered_json j;
    j["position"] = {clean(t.translation().x()), clean(t.translation().y()),
                     clean(t.translation().z())};
    ordered_json rot = ordered_json::array();
    for (int r = 0; r < 3; ++r)
      rot.push_back({clean(t.linear()(r, 0)), clean(t.linear()(r, 1)), clean(t.linear()(r, 2))});
    j["rotation"] = rot;
    ctx.out << j.dump() << '\n';
  } else {
    ctx.out << "position " << num(t.translation().x()) << ' ' << num(t.translation().y()) << ' '
            << num(t.translation().z()) << "\nrotation\n";
    for (int r = 0; r < 3; ++r)
      ctx.out << "  " << num(t.linear()(r, 0)) << ' ' << num(t.linear()(r, 1)) << ' '
              << num(t.linear()(r, 2)) << '\n';
  }
  return kpo::tool::success;
}

int run_ik(kpo::tool::context& ctx, const kpo::pa10& arm, bool json, double scale) {
  auto& args = ctx.args;
  const auto pos = take_values(args, "--position", 3);
  const auto rot = take_values(args, "--rotation", 9);
  const auto seed = take_values(args, "--seed", 7);
  kpo::tool::reject_unknown_options(args);
  if (!args.empty()) throw kpo::tool::usage_error("unexpected argument '" + args[0] + "'");
  if (!pos || !rot)
    throw kpo::tool::usage_error("pa10 ik needs --position X Y Z and --rotation R11..R33");
  Eigen::Matrix3d r;
  for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = (*rot)[static_cast<std::size_t>(i)];
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite((*pos)[static_cast<std::size_t>(i)]))
      throw kpo::invalid_kinematics("position value " + std::to_string(i + 1) + " is not finite");
  if (!r.allFinite()) throw kpo::invalid_kinematics("rotation has a non-finite entry");
  // Typed-in matrices carry rounding (0.7071…): accept 1e-3 and use the nearest rotation.
  const double dev = (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (dev > 1e-3 || r.determinant() < 0)
    throw kpo::invalid_kinematics("--rotation is not a rotation matrix (R·Rᵀ differs from I by " +
                                  num(dev) + (r.determinant() < 0 ? ", det < 0)" : ")"));
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(r).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d((*pos)[0], (*pos)[1], (*pos)[2]);

  kpo::srs_ik_result res;
  if (seed) {
    const vec7 s = joints_from(*seed, scale);
    arm.chain().check_joints(s);  // NaN seed: exit 2 naming the joint
    res = arm.solve(t, s);
  } else {
    kpo::srs_ik_options o;
    o.policy = kpo::srs_policy::max_margin;
    res = arm.solve(t, o);
  }
  if (!res.ok()) {
    if (json) {
      ordered_json j;
      j["q"] = nullptr;
      j["status"] = std::string(kpo::to_string(res.status));
      ctx.out << j.dump() << '\n';
    } else {
      ctx.out << kpo::to_string(res.status) << '\n';
    }
    return kpo::tool::answer_no;
  }
  if (json) {
    ordered_json j;
    ordered_json q = ordered_json::array();
    for (int i = 0; i < 7; ++i) q.push_back(clean(res.q(i) / scale));
    j["q"] = q;
    ctx.out << j.dump() << '\n';
  } else {
    ctx.out << "q";
    for (int i = 0; i < 7; ++i) ctx.out << ' ' << num(res.q(i) / scale);
    auto sgn = [](int s) { return s > 0 ? '+' : '-'; };
    ctx.out << "\narm_angle " << num(res.arm_angle / scale) << "\nbranch shoulder"
            << sgn(res.branch.shoulder) << " elbow" << sgn(res.branch.elbow) << " wrist"
            << sgn(res.branch.wrist) << "\nmargin " << num(res.margin) << '\n';
  }
  return kpo::tool::success;
}

int run(kpo::tool::context& ctx) {
  auto& args = ctx.args;
  const bool json = kpo::tool::take_flag(args, "--json");
  const bool radians = kpo::tool::take_flag(args, "--radians");
  const std::string model = kpo::tool::take_option(args, "--model").value_or("spec");
  kpo::pa10_parameters p;
  if (model == "simulator")
    p = kpo::pa10_parameters::simulator();
  else if (model != "spec")
    throw kpo::tool::usage_error("--model must be 'spec' or 'simulator', got '" + model + "'");
  const kpo::pa10 arm(p);
  const double scale = radians ? 1.0 : std::numbers::pi / 180.0;
  if (args.empty()) throw kpo::tool::usage_error("pa10 needs 'fk' or 'ik'");
  const std::string what = args[0];
  args.erase(args.begin());
  if (what == "fk") return run_fk(ctx, arm, json, scale);
  if (what == "ik") return run_ik(ctx, arm, json, scale);
  throw kpo::tool::usage_error("pa10 needs 'fk' or 'ik', got '" + what + "'");
}

const kpo::tool::registrar reg{
    "pa10",
    "fk Q1..Q7 | ik --position X Y Z --rotation R11..R33 [--seed Q1..Q7] [--radians] "
    "[--model spec|simulator] [--json]  PA10-7C kinematics; joint angles in degrees unless "
    "--radians, metres, rotation row by row; exit 1 if unreachable",
    &run};

}  // namespace
