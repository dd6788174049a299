// Helpers shared by the robot-language writers (plugins/writers/*): number formatting that does
// not depend on the C locale, identifier rules, plan checks, blending limits and splitting a plan
// into parts that fit a controller's program size limit (thesis §4.4.3; the format limits are
// those of each controller's programming manual).
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "mimic/packets/motion_plan.hpp"

namespace mimic {

// Fixed-point with `decimals` digits, '.' as separator whatever the locale, and no "-0.000".
std::string format_fixed(double value, int decimals);

// An identifier a controller accepts: characters outside [A-Za-z0-9_] become '_', runs of '_'
// collapse, a leading non-letter gets `lead` prepended, the result is cut to max_length (and
// upper-cased when `upper`). An empty result becomes `fallback`.
std::string safe_identifier(const std::string& wanted, size_t max_length, bool upper,
                            const std::string& fallback = "MIMIC", char lead = 'P');

// Throws std::runtime_error naming `writer` and the step when the plan cannot be written: no
// steps, no move, a non-finite number, a zero quaternion, a speed that is not > 0, a negative
// blend, a negative wait, an output number below `min_output`.
void check_plan(const MotionPlan& plan, const std::string& writer, int min_output = 0);

// For each step that is a move: the distance from the previous move's target (0 for the first)
// and to the next move's target (0 for the last). Entries for other steps are 0.
struct NeighbourLengths {
  std::vector<double> before_mm, after_mm;
};
NeighbourLengths neighbour_lengths(const MotionPlan& plan);

// The blending distance of move `i` limited to `fraction` of the shorter neighbouring segment
// (UR: 0.4; ABB and KUKA reduce a zone larger than half the distance themselves, so we write at
// most 0.5). The last move of a plan and a move followed by no other move get 0.
double limited_blend_mm(const MotionPlan& plan, const NeighbourLengths& lengths, size_t i,
                        double fraction);

// Splits [0, steps) into consecutive parts whose cost fits `budget` lines each: a move costs
// `move_cost`, any other step `other_cost`. Never splits when everything fits.
std::vector<std::pair<size_t, size_t>> split_steps(const MotionPlan& plan, size_t budget,
                                                   size_t move_cost, size_t other_cost);

// The same with a cost per step (costs.size() == number of steps).
std::vector<std::pair<size_t, size_t>> split_by_cost(const std::vector<size_t>& costs,
                                                     size_t budget);

// "x, y, z mm, rx, ry, rz deg" of a frame in the MOTOMAN/KUKA/Fanuc Euler convention, for notes
// that tell the user which frame to teach on the controller.
std::string describe_frame(const Eigen::Isometry3d& base_from_frame);

// Number of decimal digits of n (>= 1).
int decimal_digits(size_t n);

// Count of '\n' in text (lines when every line ends with a newline).
size_t count_lines(const std::string& text);

}  // namespace mimic
