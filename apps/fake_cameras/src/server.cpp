#include "mimic/fake_cameras/server.hpp"

#include <arpa/inet.h>
#include <arv.h>

#include <atomic>
#include <mimic/aravis_camera/frame_sync.hpp>
#include <stdexcept>

namespace mimic::fake_cameras {

std::string loopback_address(const std::string& base, int offset) {
  in_addr a{};
  if (inet_pton(AF_INET, base.c_str(), &a) != 1)
    throw std::invalid_argument("'" + base + "' is not an IPv4 address");
  const uint32_t host = ntohl(a.s_addr) + static_cast<uint32_t>(offset);
  if ((host >> 24) != 127 || (host & 0xffu) == 0xffu || (host & 0xffu) == 0u)
    throw std::invalid_argument("camera address " + base + " + " + std::to_string(offset) +
                                " leaves 127.0.0.0/8 or ends in .0 or .255");
  a.s_addr = htonl(host);
  char text[INET_ADDRSTRLEN];
  inet_ntop(AF_INET, &a, text, sizeof text);
  return text;
}

struct Server::Camera {
  int index = 0;
  std::string address, serial;
  ArvGvFakeCamera* gv = nullptr;
  ArvFakeCamera* fake = nullptr;
  std::shared_ptr<SceneFrames> scene;
  const ServerOptions* options = nullptr;
  const OnFrame* on_frame = nullptr;
  int64_t software_triggers = 0;  // fill calls in software-trigger mode (this camera's thread)
  std::atomic<int64_t> unfilled{0};

  ~Camera() {
    if (gv) g_object_unref(gv);  // joins the camera's thread and closes its sockets
  }

  // Aravis's fill-pattern hook, called from the camera's own thread for every frame it sends.
  static void fill(ArvBuffer* buffer, void* data, guint32, guint32, ArvPixelFormat pfnc) {
    auto* c = static_cast<Camera*>(data);
    const int64_t t_us = static_cast<int64_t>(arv_buffer_get_timestamp(buffer) / 1000);
    int64_t trigger = 0;
    double period_s = 1.0 / c->options->software_fps;
    double t_trigger_s = static_cast<double>(t_us) * 1e-6;
    if (arv_fake_camera_is_in_software_trigger_mode(c->fake)) {
      trigger = c->software_triggers++;
    } else {
      guint32 period_us = 0;
      arv_fake_camera_read_register(c->fake, ARV_FAKE_CAMERA_REGISTER_ACQUISITION_FRAME_PERIOD_US,
                                    &period_us);
      if (period_us == 0) period_us = 1000000;  // the simulator's own fallback
      period_s = period_us * 1e-6;
      trigger = trigger_index(t_us, period_us);
      t_trigger_s = static_cast<double>(trigger) * period_s;
      // The frame carries the trigger instant, as a hardware-triggered camera's timestamp does,
      // however late this thread got to send it.
      const auto t_ns = static_cast<guint64>(trigger) * period_us * 1000u;
      arv_buffer_set_timestamp(buffer, t_ns);
      arv_buffer_set_system_timestamp(buffer, t_ns);
    }
    bool fresh = false;
    const auto frame = c->scene->at(trigger, period_s, &fresh);
    if (fresh && c->on_frame && *c->on_frame) (*c->on_frame)(*frame, t_trigger_s);
    // The simulator allocated the buffer with the payload size; arv_buffer_get_data reports the
    // bytes received, which a buffer being filled does not have yet.
    const size_t size = arv_fake_camera_get_payload(c->fake);
    auto* dst = static_cast<uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, nullptr)));
    const int w = arv_buffer_get_image_width(buffer), h = arv_buffer_get_image_height(buffer);
    std::optional<PixelFormat> format;
    for (PixelFormat f : {PixelFormat::mono8, PixelFormat::rgb8, PixelFormat::bayer_rggb8})
      if (aravis::pixel_format_info(f).pfnc == static_cast<uint32_t>(pfnc)) format = f;
    const auto& images = frame->frames.cameras;
    const bool ok = format && c->index < static_cast<int>(images.size()) &&
                    fill_buffer(images[c->index].image, w, h, *format, dst, size);
    if (!ok) ++c->unfilled;
  }
};

Server::Server(std::shared_ptr<SceneFrames> scene, const ServerOptions& options, OnFrame on_frame)
    : options_(options), on_frame_(std::move(on_frame)) {
  if (options.cameras < 1) throw std::invalid_argument("at least one camera");
  if (options.cameras > scene->cameras())
    throw std::invalid_argument(std::to_string(options.cameras) +
                                " cameras asked for, but the rig calibration has " +
                                std::to_string(scene->cameras()));
  for (int i = 0; i < options.cameras; ++i) {
    auto c = std::make_unique<Camera>();
    c->index = i;
    c->address = loopback_address(options.base_address, i);
    c->serial = options.serial_prefix + std::to_string(i);
    c->scene = scene;
    c->options = &options_;
    c->on_frame = &on_frame_;
    c->gv = ARV_GV_FAKE_CAMERA(g_object_new(ARV_TYPE_GV_FAKE_CAMERA, "interface-name",
                                            c->address.c_str(), "serial-number", c->serial.c_str(),
                                            "gvsp-lost-ratio", options.packet_loss, nullptr));
    if (!c->gv || !arv_gv_fake_camera_is_running(c->gv))
      throw std::runtime_error("fake camera " + std::to_string(i) + " cannot listen on " +
                               c->address +
                               ":3956 (GVCP port taken by another program, or the "
                               "address is not on the loopback interface)");
    c->fake = arv_gv_fake_camera_get_fake_camera(c->gv);
    if (options.sensor_width > 0 && options.sensor_height > 0) {
      // A camera of that sensor, showing all of it.
      const auto w = static_cast<guint32>(options.sensor_width);
      const auto h = static_cast<guint32>(options.sensor_height);
      arv_fake_camera_write_register(c->fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_WIDTH, w);
      arv_fake_camera_write_register(c->fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_HEIGHT, h);
      arv_fake_camera_write_register(c->fake, ARV_FAKE_CAMERA_REGISTER_WIDTH, w);
      arv_fake_camera_write_register(c->fake, ARV_FAKE_CAMERA_REGISTER_HEIGHT, h);
    }
    arv_fake_camera_set_trigger_frequency(c->fake, options.trigger_poll_hz);
    arv_fake_camera_set_fill_pattern(c->fake, &Camera::fill, c.get());
    cams_.push_back(std::move(c));
  }
}

Server::~Server() = default;

int Server::cameras() const { return static_cast<int>(cams_.size()); }
std::string Server::address(int camera) const { return cams_.at(camera)->address; }
std::string Server::device_id(int camera) const {
  // What Aravis's discovery calls it: vendor-model-serial of the simulator.
  return "Aravis-Fake-" + cams_.at(camera)->serial;
}
void Server::remove(int camera) {
  auto& c = cams_.at(camera);
  if (c->gv) g_object_unref(c->gv);
  c->gv = nullptr;
}
int64_t Server::unfilled(int camera) const { return cams_.at(camera)->unfilled.load(); }

}  // namespace mimic::fake_cameras
