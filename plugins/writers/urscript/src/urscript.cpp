#include "mimic/urscript/urscript.hpp"

#include <cctype>
#include <cmath>
#include <stdexcept>

#include "mimic/geometry/rotation.hpp"
#include "mimic/program_text.hpp"

namespace mimic::ur {
namespace {
constexpr const char* kWriter = "urscript";
constexpr int kStandardOutputs = 8;  // set_standard_digital_out(0..7)

// Position-triggered outputs: a line after a blended movel runs when the blend begins, before the
// point, so an output at a blended switch point runs in a thread that waits until the TCP has
// passed its closest point to the target (within 5 mm), whatever the blend.
constexpr const char* kPassFunction =
    "  # returns once the TCP has passed its closest point to target (within 5 mm)\n"
    "  def mimic_pass(target):\n"
    "    d = 1000\n"
    "    n = point_dist(get_actual_tcp_pose(), target)\n"
    "    while not (n > d and d < 0.005):\n"
    "      d = n\n"
    "      sync()\n"
    "      n = point_dist(get_actual_tcp_pose(), target)\n"
    "    end\n"
    "  end\n";

std::string digital_out(int n, bool on) {
  return "set_standard_digital_out(" + std::to_string(n) + ", " + (on ? "True" : "False") + ")";
}

std::string pose_m(const Eigen::Vector3d& p, const Eigen::Vector3d& rv) {
  return "p[" + format_fixed(p.x(), 6) + "," + format_fixed(p.y(), 6) + "," +
         format_fixed(p.z(), 6) + "," + format_fixed(rv.x(), 6) + "," + format_fixed(rv.y(), 6) +
         "," + format_fixed(rv.z(), 6) + "]";
}
}  // namespace

RobotProgram write(const MotionPlan& plan, const Options& o) {
  check_plan(plan, kWriter, 0);
  if (!(o.accel_m_s2 > 0) || !(o.blend_fraction >= 0 && o.blend_fraction <= 0.5))
    throw std::runtime_error(std::string(kWriter) +
                             ": acceleration must be > 0 and the blend fraction in [0, 0.5]");
  // URScript is case-sensitive; lower case keeps clear of nothing in particular but reads as
  // the manual's examples do.
  std::string name = safe_identifier(o.name.empty() ? plan.name : o.name, 32, false, "mimic");
  for (auto& c : name) c = char(std::tolower(static_cast<unsigned char>(c)));
  const auto lengths = neighbour_lengths(plan);

  RobotProgram prog;
  prog.language = kWriter;
  size_t reduced = 0, raised = 0;
  std::vector<double> r_m(plan.steps.size(), 0.0);
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    if (plan.steps[i].kind != PlanStep::Kind::move) continue;
    const double r_mm = limited_blend_mm(plan, lengths, i, o.blend_fraction);
    if (r_mm < plan.steps[i].move.blend_mm - 1e-9 && lengths.after_mm[i] > 0) ++reduced;
    r_m[i] = std::floor(r_mm * 100.0) / 1e5;  // never round past the limit
  }
  const SwitchPoints sp = switch_points(plan, r_m);
  std::string s = "def " + name + "():\n";
  s += "  # " + generated_by(plan) + "; metres, radians, m/s\n";
  std::string threads, body;
  size_t triggers = 0;
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    const auto& st = plan.steps[i];
    if (st.kind == PlanStep::Kind::move) {
      const auto& m = st.move;
      if (m.speed_mm_s > plan.max_tcp_speed_mm_s + 0.005)
        throw std::runtime_error(std::string(kWriter) + ": step " + std::to_string(i) + ": speed " +
                                 format_fixed(m.speed_mm_s, 1) + " mm/s exceeds the robot's " +
                                 format_fixed(plan.max_tcp_speed_mm_s, 1) + " mm/s");
      double v_m_s = std::round(m.speed_mm_s * 100.0) / 1e5;  // 0.01 mm/s
      if (v_m_s < 1e-5) {
        v_m_s = 1e-5;
        ++raised;
      }
      // movel poses are in the base frame: a plan in the user frame is mapped back into it.
      const Eigen::Vector3d p_mm =
          plan.in_user_frame ? Eigen::Vector3d(plan.base_from_user * m.position_mm) : m.position_mm;
      const Eigen::Quaterniond q =
          plan.in_user_frame ? Eigen::Quaterniond(plan.base_from_user.rotation()) * m.orientation
                             : m.orientation;
      const Eigen::Vector3d rv = rotation_vector(q);
      const Eigen::Vector3d p = p_mm / 1000.0;
      if (sp.blended[i]) {
        const std::string t = "mimic_io_" + std::to_string(++triggers);
        threads +=
            "  thread " + t + "():\n    mimic_pass(" + pose_m(p, Eigen::Vector3d::Zero()) + ")\n";
        for (size_t j = i + 1;
             j < plan.steps.size() && plan.steps[j].kind == PlanStep::Kind::set_output; ++j) {
          const auto& so = plan.steps[j].set_output;
          if (so.output >= kStandardOutputs) break;  // the error below names it
          threads += "    " + digital_out(so.output, so.on) + "\n";
        }
        threads += "  end\n";
        body += "  " + t + "_thread = run " + t + "()\n";
      }
      body += "  movel(" + pose_m(p, rv) + ", a=" + format_fixed(o.accel_m_s2, 3) +
              ", v=" + format_fixed(v_m_s, 5) + ", r=" + format_fixed(r_m[i], 5) + ")\n";
      ++prog.positions;
    } else if (st.kind == PlanStep::Kind::set_output) {
      const int n = st.set_output.output;
      if (n >= kStandardOutputs)
        throw std::runtime_error(std::string(kWriter) + ": step " + std::to_string(i) +
                                 ": output " + std::to_string(n) +
                                 " is not a standard digital output (0-7); map the signal to 0-7 "
                                 "in the robot resource");
      if (sp.move_of[i] >= 0 && sp.blended[size_t(sp.move_of[i])]) continue;  // in a thread
      body += "  " + digital_out(n, st.set_output.on) + "\n";
    } else {
      body += "  sleep(" + format_fixed(st.wait.duration_s, 3) + ")\n";
    }
  }
  if (triggers) s += kPassFunction + threads;
  s += body;
  s += "end\n" + name + "()\n";
  prog.files.push_back({name + ".script", s});
  prog.main_file = name + ".script";
  if (plan.in_user_frame)
    prog.notes.push_back("the plan's user-frame targets were written in the base frame");
  if (reduced)
    prog.notes.push_back(std::to_string(reduced) + " blend radii reduced to " +
                         format_fixed(100 * o.blend_fraction, 0) +
                         " % of the shorter neighbouring move");
  if (raised) prog.notes.push_back(std::to_string(raised) + " speeds below 0.01 mm/s raised");
  return prog;
}

}  // namespace mimic::ur
