// N GigE Vision cameras on loopback addresses, each one Aravis's own ArvGvFakeCamera (the GVCP
// control and GVSP stream protocols of a real camera), serving the pictures of a SceneFrames.
// Camera i listens on the i-th address after `base_address` (127.0.0.1, 127.0.0.2, ...); Linux
// delivers the whole 127.0.0.0/8 to the loopback interface, so no namespace is needed (the
// process lists the extra addresses as the loopback interface's, see loopback_aliases.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mimic/fake_cameras/scene_frames.hpp"

namespace mimic::fake_cameras {

struct ServerOptions {
  int cameras = 2;
  std::string base_address = "127.0.0.1";
  std::string serial_prefix = "MIMIC";  // camera i: serial <prefix><i>, device id Aravis-Fake-...
  int sensor_width = 0, sensor_height = 0;  // the cameras' sensor size (0: the simulator's 2048)
  double packet_loss = 0.0;                 // share of GVSP packets the cameras drop (0..1)
  double software_fps = 25.0;               // frame spacing of the scenario under software triggers
  // How often a camera in software-trigger mode looks for a trigger command (Aravis's simulator
  // polls): sets the trigger-to-exposure delay, at most 1 / this.
  double trigger_poll_hz = 2000.0;
};

// "127.0.0.1" + 2 -> "127.0.0.3"; throws std::invalid_argument on an address that is not IPv4
// or runs past 127.255.255.254.
std::string loopback_address(const std::string& base, int offset);

class Server {
 public:
  // Called once per trigger (from the thread of the first camera serving it) with its frame and
  // the trigger's realtime (s since 1970).
  using OnFrame = std::function<void(const SceneFrame&, double t_trigger_s)>;
  // Starts every camera; throws std::runtime_error naming the camera and address when one cannot
  // listen (its GVCP port 3956 taken, or the address not on loopback).
  Server(std::shared_ptr<SceneFrames> scene, const ServerOptions& options, OnFrame on_frame = {});
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int cameras() const;
  std::string address(int camera) const;
  std::string device_id(int camera) const;
  // Takes camera i off the network (as a pulled cable): it stops answering GVCP and streaming.
  void remove(int camera);
  // Frames whose buffer the client's settings made unfillable (another pixel format), per camera.
  int64_t unfilled(int camera) const;

 private:
  struct Camera;
  ServerOptions options_;
  OnFrame on_frame_;
  std::vector<std::unique_ptr<Camera>> cams_;
};

}  // namespace mimic::fake_cameras
