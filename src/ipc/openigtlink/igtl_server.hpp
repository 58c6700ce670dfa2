#pragma once
// A live OpenIGTLink server for 3D Slicer's OpenIGTLinkIF (Slicer connects as a client to
// bind_address:port, 18944 by default): the probe pose as TRANSFORM, the B-mode frame as IMAGE
// and the perceived mesh as POLYDATA.
//
// Units: inputs are in the robot base frame in metres; every message carries millimetres, as
// Slicer's scene is in mm (TRANSFORM translation, IMAGE spacing and matrix, POLYDATA points).
// The base frame is sent as Slicer's RAS frame, unflipped; a TRANSFORM's matrix maps the
// device's coordinates to the base frame (Slicer's "to parent" matrix). IMAGE: uint8, one
// component, size (cols, rows, 1); pixel (u, v) has its centre at image coordinates (u sx, v sy,
// 0), x along columns, y along rows; the message's matrix translation is the pixel grid's CENTRE,
// as OpenIGTLink defines it and Slicer reads it (see igtl_messages.hpp).
//
// Threading: one background thread accepts clients (up to max_clients; more are refused by
// closing them) and writes per-client queues with non-blocking sockets (MSG_NOSIGNAL). Every
// send* packs the message once, queues it for every connected client and returns: it never
// waits on a client. A client whose queued bytes would pass max_queued_bytes_per_client is
// dropped (disconnected, counted in clients_dropped). Data that clients send is read and ignored.
// The send* calls are thread-safe; they allocate and may throw std::invalid_argument naming a
// bad field and value, so keep them off the RT thread.
//
//   IgtlServer server({.port = 18944});
//   server.sendTransform("Probe", base_T_probe, t_s);
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace ius::igtl {

struct IgtlServerOptions {
  int port = 18944;                        // 0: any free port (see IgtlServer::port())
  std::string bind_address = "127.0.0.1";  // IPv4, e.g. "0.0.0.0" for every interface
  std::size_t max_clients = 4;
  std::size_t max_queued_bytes_per_client = 16 << 20;
};

class IgtlServer {
 public:
  // Binds and listens; throws std::runtime_error naming address:port and the errno text, or
  // std::invalid_argument naming a bad option.
  explicit IgtlServer(const IgtlServerOptions& options);
  ~IgtlServer();  // closes every socket and joins the thread
  IgtlServer(const IgtlServer&) = delete;
  IgtlServer& operator=(const IgtlServer&) = delete;

  int port() const;                 // the bound port
  std::size_t clientCount() const;  // connected clients, not counting dropped ones

  // device_name: 1 to 20 characters (OpenIGTLink's name field). timestamp_s: >= 0, sent as
  // OpenIGTLink's 32.32 fixed-point time stamp.
  void sendTransform(const std::string& device_name, const Eigen::Isometry3d& base_T_probe,
                     double timestamp_s);
  // image_u8: CV_8UC1 (a non-continuous view is fine); base_T_image: pixel (0, 0)'s centre.
  void sendImage(const std::string& device_name, const cv::Mat& image_u8, double pixel_spacing_x_m,
                 double pixel_spacing_y_m, const Eigen::Isometry3d& base_T_image,
                 double timestamp_s);
  // Triangles index vertices_m; sent as POLYDATA polygons.
  void sendPolyData(const std::string& device_name, const std::vector<Eigen::Vector3d>& vertices_m,
                    const std::vector<std::array<int, 3>>& triangles, double timestamp_s);

  struct Counters {
    std::uint64_t clients_accepted = 0;
    std::uint64_t clients_dropped = 0;  // disconnected by the server for an overfull queue
    std::uint64_t messages_sent = 0;    // messages written in full, summed over clients
    std::uint64_t bytes_sent = 0;       // bytes written, summed over clients
  };
  Counters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ius::igtl
