// A text output that grows while a run streams into it (a sink's CSV), written under
// <file>.part and renamed to <file> by commit(): a reader sees the old file or the whole new one,
// never a part. The streaming form of write_text_file (trajectory_io.hpp). Destroyed without
// commit() (the run failed), it removes the part.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace mimic {

class PartFile {
 public:
  // `who` starts every message ("poses_csv: cannot write 'out/poses.csv': No such file ...").
  PartFile(std::filesystem::path file, std::string who);
  ~PartFile();
  PartFile(const PartFile&) = delete;
  PartFile& operator=(const PartFile&) = delete;

  std::ostream& stream() { return out_; }
  // Throws when a write failed (disk full, file system gone).
  void check() const;
  // Closes, checks and renames the part into place.
  void commit();

 private:
  std::filesystem::path file_, part_;
  std::string who_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace mimic
