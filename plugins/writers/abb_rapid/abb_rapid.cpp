#include "abb_rapid.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "mimic/geometry/rotation.hpp"
#include "mimic/program_text.hpp"

namespace mimic::abb {
namespace {

constexpr const char* kWriter = "abb_rapid";
constexpr size_t kOverhead = 16;  // header, PROC/ENDPROC, ConfL, ENDMODULE, comments

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// 123.4 -> "123_4": data names may not contain '.'
std::string number_name(double v) {
  std::string s = format_fixed(v, 1);
  std::replace(s.begin(), s.end(), '.', '_');
  return s;
}

}  // namespace

RobotProgram write(const MotionPlan& plan, const Options& o) {
  check_plan(plan, kWriter, 0);
  const std::string base =
      safe_identifier(o.name.empty() ? plan.name : o.name, kMaxIdentifier - 4, false);
  const std::string tool = safe_identifier(o.tool, kMaxIdentifier, false, "tool0");
  std::string wobj = safe_identifier(o.wobj, kMaxIdentifier, false, "wobj0");
  // Targets in the user frame need a work object that is that frame: with the default wobj0 (the
  // base frame) the module declares one from the plan's base_from_user (uframe of wobjdata).
  std::string wobj_decl;
  if (plan.in_user_frame && wobj == "wobj0") {
    wobj = "wobjMimic";
    const Eigen::Vector3d t = plan.base_from_user.translation();
    const Eigen::Vector4d q = abb_quaternion(Eigen::Quaterniond(plan.base_from_user.rotation()));
    wobj_decl = "  PERS wobjdata " + wobj + ":=[FALSE,TRUE,\"\",[[" + format_fixed(t.x(), 3) + "," +
                format_fixed(t.y(), 3) + "," + format_fixed(t.z(), 3) + "],[" +
                format_fixed(q[0], 8) + "," + format_fixed(q[1], 8) + "," + format_fixed(q[2], 8) +
                "," + format_fixed(q[3], 8) + "]],[[0,0,0],[1,0,0,0]]];";
  }
  const auto lengths = neighbour_lengths(plan);

  RobotProgram prog;
  prog.language = kWriter;
  size_t reduced = 0, raised = 0;

  // Speed and zone data, one declaration per distinct value, named after it.
  std::map<std::string, std::string> speed_decl, zone_decl;
  std::vector<std::string> move_speed(plan.steps.size()), move_zone(plan.steps.size());
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    if (plan.steps[i].kind != PlanStep::Kind::move) continue;
    const auto& m = plan.steps[i].move;
    double v = std::round(m.speed_mm_s * 10.0) / 10.0;
    if (v < 0.1) {
      v = 0.1;
      ++raised;
    }
    if (v > plan.max_tcp_speed_mm_s + 0.05)
      throw std::runtime_error(std::string(kWriter) + ": step " + std::to_string(i) + ": speed " +
                               format_fixed(m.speed_mm_s, 1) + " mm/s exceeds the robot's " +
                               format_fixed(plan.max_tcp_speed_mm_s, 1) + " mm/s");
    const std::string sn = "sd" + number_name(v);
    speed_decl[sn] = "CONST speeddata " + sn + ":=[" + format_fixed(v, 1) + "," +
                     format_fixed(o.v_ori_deg_s, 0) + "," + format_fixed(o.v_leax_mm_s, 0) + "," +
                     format_fixed(o.v_reax_deg_s, 0) + "];";
    move_speed[i] = sn;
    double z = limited_blend_mm(plan, lengths, i, 0.5);
    if (z < m.blend_mm - 1e-9 && lengths.after_mm[i] > 0) ++reduced;
    z = std::floor(z * 10.0) / 10.0;  // never round a zone up past the limit
    if (z <= 0) {
      move_zone[i] = "fine";
    } else {
      // zonedata [finep, pzone_tcp, pzone_ori, pzone_eax, zone_ori, zone_leax, zone_reax] scaled
      // like RAPID's predefined z10 = [FALSE,10,15,15,1.5,15,1.5]
      const std::string zn = "zd" + number_name(z);
      zone_decl[zn] = "CONST zonedata " + zn + ":=[FALSE," + format_fixed(z, 1) + "," +
                      format_fixed(1.5 * z, 2) + "," + format_fixed(1.5 * z, 2) + "," +
                      format_fixed(0.15 * z, 3) + "," + format_fixed(1.5 * z, 2) + "," +
                      format_fixed(0.15 * z, 3) + "];";
      move_zone[i] = zn;
    }
  }
  const size_t budget = size_t(std::max(o.max_lines, 40)) - kOverhead;
  const bool fits = 2 * plan.steps.size() + speed_decl.size() + zone_decl.size() <= budget;
  // Split: each part module declares the speed and zone data it uses as LOCAL CONST, so a move
  // costs its robtarget, its MoveL and at most one speeddata and one zonedata line.
  const auto parts = fits ? std::vector<std::pair<size_t, size_t>>{{0, plan.steps.size()}}
                          : split_steps(plan, budget, 4, 1);
  auto data_for = [&](size_t b, size_t e, bool local) {
    std::map<std::string, std::string> used;
    for (size_t i = b; i < e; ++i) {
      if (plan.steps[i].kind != PlanStep::Kind::move) continue;
      used[move_speed[i]] = speed_decl[move_speed[i]];
      if (move_zone[i] != "fine") used[move_zone[i]] = zone_decl[move_zone[i]];
    }
    std::vector<std::string> l;
    for (const auto& [k, d] : used) l.push_back(std::string(local ? "  LOCAL " : "  ") + d);
    // speeddata (sd...) sort before zonedata (zd...)
    return l;
  };

  size_t target = 0;
  auto body = [&](size_t b, size_t e, std::vector<std::string>& decl,
                  std::vector<std::string>& ins) {
    for (size_t i = b; i < e; ++i) {
      const auto& st = plan.steps[i];
      if (st.kind == PlanStep::Kind::move) {
        const auto& m = st.move;
        const Eigen::Vector4d q = abb_quaternion(m.orientation);
        // Appended, not `"p" + to_string()`: GCC 12 warns falsely (-Wrestrict, bug 105651) on that.
        std::string pn = "p";
        pn += std::to_string(++target);
        // cf1, cf4, cf6, cfx = 0 and ConfL \Off: the controller picks the configuration nearest
        // the current one along linear moves.
        decl.push_back(
            "  CONST robtarget " + pn + ":=[[" + format_fixed(m.position_mm.x(), 3) + "," +
            format_fixed(m.position_mm.y(), 3) + "," + format_fixed(m.position_mm.z(), 3) + "],[" +
            format_fixed(q[0], 8) + "," + format_fixed(q[1], 8) + "," + format_fixed(q[2], 8) +
            "," + format_fixed(q[3], 8) + "],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];");
        ins.push_back("    MoveL " + pn + "," + move_speed[i] + "," + move_zone[i] + "," + tool +
                      "\\WObj:=" + wobj + ";");
      } else if (st.kind == PlanStep::Kind::set_output) {
        ins.push_back("    SetDO " + o.signal_prefix + std::to_string(st.set_output.output) + "," +
                      (st.set_output.on ? "1" : "0") + ";");
      } else {
        ins.push_back("    WaitTime " + format_fixed(st.wait.duration_s, 3) + ";");
      }
    }
  };
  auto header = [](std::vector<std::string>& l, const std::string& module) {
    l.insert(l.end(), {"%%%", "  VERSION:1", "  LANGUAGE:ENGLISH", "%%%", "", "MODULE " + module,
                       "  ! generated by mimic from a demonstration (thesis 4.4.3)"});
  };

  std::vector<std::string> main;
  header(main, base);
  if (!wobj_decl.empty()) main.push_back(wobj_decl);
  if (parts.size() == 1) {
    const auto data = data_for(0, plan.steps.size(), false);
    main.insert(main.end(), data.begin(), data.end());
    std::vector<std::string> decl, ins;
    body(0, plan.steps.size(), decl, ins);
    main.insert(main.end(), decl.begin(), decl.end());
    main.push_back("  PROC main()");
    main.push_back("    ConfL\\Off;");
    main.insert(main.end(), ins.begin(), ins.end());
  } else {
    std::vector<std::string> calls;
    for (size_t p = 0; p < parts.size(); ++p) {
      const std::string pname = base + "_" + std::to_string(p + 1);
      std::vector<std::string> l, decl, ins;
      header(l, pname);
      const auto data = data_for(parts[p].first, parts[p].second, true);
      l.insert(l.end(), data.begin(), data.end());
      body(parts[p].first, parts[p].second, decl, ins);
      l.insert(l.end(), decl.begin(), decl.end());
      l.push_back("  PROC " + pname + "()");
      l.insert(l.end(), ins.begin(), ins.end());
      l.push_back("  ENDPROC");
      l.push_back("ENDMODULE");
      prog.files.push_back({pname + ".mod", join(l)});
      calls.push_back("    " + pname + ";");
    }
    main.push_back("  PROC main()");
    main.push_back("    ConfL\\Off;");
    main.insert(main.end(), calls.begin(), calls.end());
    prog.notes.push_back("split into " + std::to_string(parts.size()) + " modules of at most " +
                         std::to_string(o.max_lines) + " lines, called in order by main()");
  }
  main.push_back("  ENDPROC");
  main.push_back("ENDMODULE");
  prog.files.insert(prog.files.begin(), {base + ".mod", join(main)});
  prog.main_file = base + ".mod";
  prog.positions = target;
  prog.parts = parts.size();
  if (reduced)
    prog.notes.push_back(std::to_string(reduced) +
                         " zones reduced to half the distance to a neighbouring target");
  if (raised) prog.notes.push_back(std::to_string(raised) + " speeds below 0.1 mm/s raised to 0.1");
  return prog;
}

}  // namespace mimic::abb
