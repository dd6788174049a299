// The block every run ends with (on stderr): what came in, what was tracked and lost and why, what
// the trajectory stages did, the program and its timing, the warnings by kind, and the lines that
// stages contribute themselves (Emitter::summary). Filled from the packets that flow, so that a
// new stage's packets of a known type are counted without the summary knowing the stage.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "mimic/packet.hpp"

namespace mimic {

// The share of lost poses above which a run ends with a warning (an error under --strict).
constexpr double kDefaultMaxLostFraction = 0.5;

struct LostVerdict {
  bool too_many = false;  // every pose lost, or more than the threshold
  std::string why;        // "1500 of 1500 poses lost (100 %): 1500 no marker candidates"
};

class RunSummary {
 public:
  // A packet emitted by `stage` (thread-safe). Frame sets are counted per source: packets of one
  // frame number are one set.
  void observe(const std::string& stage, bool from_source, const Packet& p);
  // A stage's own line under `key`; a later line with the same stage and key replaces it.
  void stage_line(const std::string& stage, const std::string& key, const std::string& line);
  // A warning as printed; counted by kind: the stage and the message with its numbers masked.
  void warning(const std::string& stage, const std::string& message);
  // A source that knows its length.
  void expect_frames(const std::string& stage, int64_t total);

  uint64_t frame_sets() const;
  int64_t expected_frames() const;  // -1 when no source said
  LostVerdict lost_verdict(double max_lost_fraction) const;
  // The block, lines starting with "  ", headed "mimic: summary".
  std::string text(double max_lost_fraction) const;

 private:
  struct SourceCount {
    int64_t last_frame = -2;
    uint64_t sets = 0;
    int64_t expected = -1;
  };
  mutable std::mutex mu_;
  std::map<std::string, SourceCount> sources_;
  // Poses from stages (a tracker), and from sources (a recorded pose file, or a renderer's
  // truth): the sources' count only when no stage emits poses.
  struct PoseCount {
    uint64_t ok = 0, lost = 0;
    std::map<std::string, uint64_t> lost_by_reason;
  };
  PoseCount stage_poses_, source_poses_;
  const PoseCount& poses() const {
    return stage_poses_.ok + stage_poses_.lost > 0 ? stage_poses_ : source_poses_;
  }
  Packet raw_, last_trajectory_, plan_;
  std::vector<Packet> programs_;
  std::vector<std::pair<std::string, std::string>> stage_keys_;  // (stage, key) in order
  std::map<std::pair<std::string, std::string>, std::string> stage_lines_;
  struct Kind {
    std::string stage, first;
    uint64_t count = 0;
  };
  std::vector<std::string> kind_order_;
  std::map<std::string, Kind> kinds_;
  uint64_t warnings_ = 0;
};

// "1 file", "3 files".
std::string plural(uint64_t n, const std::string& one, const std::string& many);

}  // namespace mimic
