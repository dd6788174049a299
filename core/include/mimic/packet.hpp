// A packet is one immutable, reference-counted value moving along a pipeline edge. Its type is a
// string name (the port type) so that the graph can be checked before anything runs, and so that a
// plugin built separately names the same type the same way.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>

namespace mimic {

// Every packet type declares its port-type name once, beside its definition, and whether a live
// source's edge may drop it under load:
//   MIMIC_PACKET_TYPE(MarkerPose, "pose");            // never dropped
//   MIMIC_DROPPABLE_PACKET_TYPE(BlobSet, "blobs");     // the next frame's supersedes it
template <typename T>
struct PacketTraits;

#define MIMIC_PACKET_TYPE_TRAITS(T, NAME, DROPPABLE) \
  template <>                                        \
  struct PacketTraits<T> {                           \
    static constexpr std::string_view name = NAME;   \
    static constexpr bool droppable = DROPPABLE;     \
  }
#define MIMIC_PACKET_TYPE(T, NAME) MIMIC_PACKET_TYPE_TRAITS(T, NAME, false)
#define MIMIC_DROPPABLE_PACKET_TYPE(T, NAME) MIMIC_PACKET_TYPE_TRAITS(T, NAME, true)

// Whether packets of type T may be dropped (false for a trait written without the flag).
template <typename T>
constexpr bool packet_droppable() {
  if constexpr (requires { PacketTraits<T>::droppable; })
    return PacketTraits<T>::droppable;
  else
    return false;
}

class Packet {
 public:
  Packet() = default;

  // `frame` and `t_s` identify the packet in messages ("frame 42, t = 1.680 s"); batch packets that
  // span a whole stream use frame = -1.
  template <typename T>
  static Packet make(T value, int64_t frame = -1, double t_s = 0.0) {
    Packet p;
    p.type_ = PacketTraits<T>::name;
    p.data_ = std::make_shared<const T>(std::move(value));
    p.frame_ = frame;
    p.t_s_ = t_s;
    return p;
  }

  bool empty() const { return data_ == nullptr; }
  std::string_view type() const { return type_; }
  int64_t frame() const { return frame_; }
  double t_s() const { return t_s_; }

  template <typename T>
  bool holds() const {
    return data_ && type_ == PacketTraits<T>::name;
  }

  // Throws std::logic_error naming both types when the packet is not a T; port types are checked at
  // validation time, so this only fires on a plugin bug.
  template <typename T>
  const T& get() const {
    if (!holds<T>())
      throw std::logic_error("packet of type '" + std::string(type_) + "' read as '" +
                             std::string(PacketTraits<T>::name) + "'");
    return *static_cast<const T*>(data_.get());
  }

  template <typename T>
  std::shared_ptr<const T> share() const {
    get<T>();
    return std::static_pointer_cast<const T>(data_);
  }

  // "frame 42 (t = 1.680 s)" or "the end-of-stream batch"
  std::string describe() const;

 private:
  std::string_view type_;  // points at a PacketTraits<T>::name literal
  std::shared_ptr<const void> data_;
  int64_t frame_ = -1;
  double t_s_ = 0.0;
};

}  // namespace mimic
