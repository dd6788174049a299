#include "mimic/part_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace mimic {

PartFile::PartFile(std::filesystem::path file, std::string who)
    : file_(std::move(file)), part_(file_.string() + ".part"), who_(std::move(who)) {
  out_.open(part_, std::ios::binary | std::ios::trunc);
  if (!out_)
    throw std::runtime_error(who_ + ": cannot write '" + file_.string() +
                             "': " + std::strerror(errno));
}

PartFile::~PartFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(part_, ec);
}

void PartFile::check() const {
  if (!out_)
    throw std::runtime_error(who_ + ": writing '" + file_.string() + "' failed (disk full?)");
}

void PartFile::commit() {
  out_.close();
  check();
  std::error_code ec;
  std::filesystem::rename(part_, file_, ec);
  if (ec)
    throw std::runtime_error(who_ + ": cannot move the new '" + file_.string() +
                             "' into place: " + ec.message());
  committed_ = true;
}

}  // namespace mimic
