// The OpenIGTLink server against a client built from the OpenIGTLink library itself (its
// ClientSocket, header and body unpackers with the CRC-64 check), over loopback: what 3D Slicer's
// OpenIGTLinkIF would read. The 58-byte header is also decoded by hand (big-endian fields) as an
// independent reader of the type, name and time stamp.
#include <arpa/inet.h>
#include <igtlClientSocket.h>
#include <igtlImageMessage.h>
#include <igtlMessageHeader.h>
#include <igtlPolyDataMessage.h>
#include <igtlTransformMessage.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <thread>

#include "ipc/openigtlink/igtl_server.hpp"

namespace {

using ius::igtl::IgtlServer;
using ius::igtl::IgtlServerOptions;

constexpr int kReceiveTimeoutMs = 10000;  // generous: a loaded CI machine, never a figure
constexpr auto kWaitLimit = std::chrono::seconds(20);

bool waitFor(const std::function<bool()>& condition) {
  const auto deadline = std::chrono::steady_clock::now() + kWaitLimit;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

std::uint64_t bigEndian(const unsigned char* bytes, int count) {
  std::uint64_t value = 0;
  for (int i = 0; i < count; ++i) value = (value << 8) | bytes[i];
  return value;
}

// The header fields, read straight from the wire bytes.
struct RawHeader {
  int version = 0;
  std::string type;
  std::string name;
  double timestamp_s = 0.0;
  std::uint64_t body_size = 0;
};

RawHeader decodeHeader(const unsigned char* bytes) {
  RawHeader header;
  header.version = static_cast<int>(bigEndian(bytes, 2));
  header.type.assign(reinterpret_cast<const char*>(bytes + 2),
                     strnlen(reinterpret_cast<const char*>(bytes + 2), 12));
  header.name.assign(reinterpret_cast<const char*>(bytes + 14),
                     strnlen(reinterpret_cast<const char*>(bytes + 14), 20));
  const std::uint64_t stamp = bigEndian(bytes + 34, 8);
  header.timestamp_s =
      static_cast<double>(stamp >> 32) + std::ldexp(static_cast<double>(stamp & 0xFFFFFFFFu), -32);
  header.body_size = bigEndian(bytes + 42, 8);
  return header;
}

// Receives length bytes; true when all arrived before a timeout or a close.
bool receiveAll(igtl::ClientSocket& socket, void* data, int length) {
  auto* bytes = static_cast<char*>(data);
  int got = 0;
  while (got < length) {
    const int n = socket.Receive(bytes + got, length - got);
    if (n <= 0) return false;
    got += n;
  }
  return true;
}

struct ReceivedMessage {
  RawHeader raw;
  igtl::MessageBase::Pointer message;  // unpacked (CRC checked) body, of the header's type
};

class TestClient {
 public:
  explicit TestClient(int port) : socket_(igtl::ClientSocket::New()) {
    REQUIRE(socket_->ConnectToServer("127.0.0.1", port) == 0);
    socket_->SetReceiveTimeout(kReceiveTimeoutMs);
  }
  ~TestClient() { socket_->CloseSocket(); }

  // Reads one message and unpacks it with the CRC check; fails the test on a timeout or a bad
  // CRC.
  ReceivedMessage receive() {
    auto header = igtl::MessageHeader::New();
    header->InitPack();
    REQUIRE(receiveAll(*socket_, header->GetPackPointer(), header->GetPackSize()));
    ReceivedMessage received;
    received.raw = decodeHeader(static_cast<const unsigned char*>(header->GetPackPointer()));
    REQUIRE((header->Unpack() & igtl::MessageHeader::UNPACK_HEADER) != 0);
    const std::string type = header->GetDeviceType();
    if (type == "TRANSFORM") {
      received.message = igtl::TransformMessage::New();
    } else if (type == "IMAGE") {
      received.message = igtl::ImageMessage::New();
    } else if (type == "POLYDATA") {
      received.message = igtl::PolyDataMessage::New();
    } else {
      FAIL("unexpected message type '" << type << "'");
    }
    received.message->SetMessageHeader(header);
    received.message->AllocatePack();
    REQUIRE(receiveAll(*socket_, received.message->GetPackBodyPointer(),
                       received.message->GetPackBodySize()));
    const int unpacked = received.message->Unpack(1);  // 1: check the CRC-64
    REQUIRE((unpacked & igtl::MessageHeader::UNPACK_BODY) != 0);
    return received;
  }

 private:
  igtl::ClientSocket::Pointer socket_;
};

Eigen::Isometry3d somePose(double angle_rad, const Eigen::Vector3d& axis,
                           const Eigen::Vector3d& translation_m) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  pose.translation() = translation_m;
  return pose;
}

Eigen::Matrix4d toEigen(const igtl::Matrix4x4& matrix) {
  Eigen::Matrix4d out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out(r, c) = matrix[r][c];
  }
  return out;
}

}  // namespace

TEST_CASE("igtl server streams a transform an image and a polydata Slicer can read", "[igtl]") {
  IgtlServer server(IgtlServerOptions{.port = 0});
  REQUIRE(server.port() > 0);
  TestClient client(server.port());
  REQUIRE(waitFor([&] { return server.clientCount() == 1; }));

  // TRANSFORM: the probe pose, metres in, millimetres on the wire.
  const Eigen::Isometry3d base_T_probe = somePose(0.7, {1.0, 2.0, 3.0}, {0.123, -0.456, 0.789});
  const double transform_time_s = 12.345678;
  server.sendTransform("Probe", base_T_probe, transform_time_s);

  // IMAGE: a non-continuous 64 x 48 view into a larger frame, each pixel its own value.
  cv::Mat frame(60, 80, CV_8UC1);
  for (int v = 0; v < frame.rows; ++v) {
    for (int u = 0; u < frame.cols; ++u)
      frame.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>((7 * u + 13 * v) % 256);
  }
  const cv::Mat image = frame(cv::Rect(5, 3, 64, 48));
  REQUIRE_FALSE(image.isContinuous());
  const double spacing_x_m = 0.2e-3;
  const double spacing_y_m = 0.15e-3;
  const Eigen::Isometry3d base_T_image = somePose(-1.1, {0.3, -1.0, 0.5}, {0.05, 0.31, -0.02});
  const double image_time_s = 12.5;
  server.sendImage("Image_Reference", image, spacing_x_m, spacing_y_m, base_T_image, image_time_s);

  // POLYDATA: a small closed mesh (a tetrahedron).
  const std::vector<Eigen::Vector3d> vertices_m = {
      {0.0, 0.0, 0.0}, {0.1, 0.0, 0.001}, {0.0, 0.2, -0.003}, {0.01, 0.02, 0.3}};
  const std::vector<std::array<int, 3>> triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  const double mesh_time_s = 13.0;
  server.sendPolyData("CortexMesh", vertices_m, triangles, mesh_time_s);

  // In the order sent, each CRC checked.
  const ReceivedMessage transform = client.receive();
  const ReceivedMessage image_message = client.receive();
  const ReceivedMessage mesh = client.receive();

  SECTION("transform") {
    CHECK(transform.raw.version == 1);
    CHECK(transform.raw.type == "TRANSFORM");
    CHECK(transform.raw.name == "Probe");
    CHECK(std::abs(transform.raw.timestamp_s - transform_time_s) < 1e-9);
    auto* message = dynamic_cast<igtl::TransformMessage*>(transform.message.GetPointer());
    REQUIRE(message != nullptr);
    CHECK(std::string(message->GetDeviceName()) == "Probe");
    unsigned int sec = 0, frac = 0;
    message->GetTimeStamp(&sec, &frac);
    CHECK(std::abs(sec + std::ldexp(frac, -32) - transform_time_s) < 1e-9);
    igtl::Matrix4x4 matrix;
    message->GetMatrix(matrix);
    Eigen::Matrix4d expected = base_T_probe.matrix();
    expected.topRightCorner<3, 1>() *= 1000.0;  // mm
    const Eigen::Matrix4d received = toEigen(matrix);
    CHECK((received.topLeftCorner<3, 3>() - expected.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff() <
          1e-6);
    CHECK((received.topRightCorner<3, 1>() - expected.topRightCorner<3, 1>()).norm() < 1e-3);
    CHECK(received.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)));
  }

  SECTION("image") {
    CHECK(image_message.raw.type == "IMAGE");
    CHECK(image_message.raw.name == "Image_Reference");
    CHECK(std::abs(image_message.raw.timestamp_s - image_time_s) < 1e-9);
    auto* message = dynamic_cast<igtl::ImageMessage*>(image_message.message.GetPointer());
    REQUIRE(message != nullptr);
    int size[3];
    message->GetDimensions(size);
    CHECK(size[0] == 64);
    CHECK(size[1] == 48);
    CHECK(size[2] == 1);
    float spacing[3];
    message->GetSpacing(spacing);
    CHECK(spacing[0] == Approx(0.2).epsilon(1e-6));
    CHECK(spacing[1] == Approx(0.15).epsilon(1e-6));
    CHECK(message->GetScalarType() == igtl::ImageMessage::TYPE_UINT8);
    CHECK(message->GetNumComponents() == 1);
    CHECK(message->GetCoordinateSystem() == igtl::ImageMessage::COORDINATE_RAS);
    REQUIRE(message->GetImageSize() == 64 * 48);
    const auto* pixels = static_cast<const std::uint8_t*>(message->GetScalarPointer());
    int mismatches = 0;
    for (int v = 0; v < 48; ++v) {
      for (int u = 0; u < 64; ++u) mismatches += pixels[v * 64 + u] != image.at<std::uint8_t>(v, u);
    }
    CHECK(mismatches == 0);

    // The matrix: unit pixel axes equal the pose's rotation; its translation is the grid's
    // centre (OpenIGTLink's convention), in mm.
    igtl::Matrix4x4 matrix;
    message->GetMatrix(matrix);
    const Eigen::Matrix4d received = toEigen(matrix);
    const Eigen::Matrix3d rotation = received.topLeftCorner<3, 3>();
    CHECK((rotation - base_T_image.rotation()).cwiseAbs().maxCoeff() < 1e-6);
    const Eigen::Vector3d centre_mm =
        1000.0 *
        (base_T_image * Eigen::Vector3d(spacing_x_m * 63 / 2.0, spacing_y_m * 47 / 2.0, 0.0));
    CHECK((received.topRightCorner<3, 1>() - centre_mm).norm() < 1e-3);

    // Where Slicer puts pixels: its reader (OpenIGTLinkIO's IGTLTransformToVTKTransform) takes
    // the corner as centre - R (spacing (size - 1) / 2), then ijk -> RAS. Pixel (0, 0) and the
    // far corner (63, 47) must land where base_T_image puts their centres.
    const Eigen::Vector3d spacing_mm(spacing[0], spacing[1], spacing[2]);
    const Eigen::Vector3d half_extent_mm(spacing_mm.x() * (size[0] - 1) / 2.0,
                                         spacing_mm.y() * (size[1] - 1) / 2.0, 0.0);
    const Eigen::Vector3d corner_mm = received.topRightCorner<3, 1>() - rotation * half_extent_mm;
    auto slicerPixelMm = [&](int u, int v) {
      return Eigen::Vector3d(
          corner_mm + rotation * Eigen::Vector3d(u * spacing_mm.x(), v * spacing_mm.y(), 0.0));
    };
    CHECK((slicerPixelMm(0, 0) - 1000.0 * base_T_image.translation()).norm() < 1e-3);
    CHECK((slicerPixelMm(63, 47) -
           1000.0 * (base_T_image * Eigen::Vector3d(63 * spacing_x_m, 47 * spacing_y_m, 0.0)))
              .norm() < 1e-3);
  }

  SECTION("polydata") {
    CHECK(mesh.raw.type == "POLYDATA");
    CHECK(mesh.raw.name == "CortexMesh");
    CHECK(std::abs(mesh.raw.timestamp_s - mesh_time_s) < 1e-9);
    auto* message = dynamic_cast<igtl::PolyDataMessage*>(mesh.message.GetPointer());
    REQUIRE(message != nullptr);
    igtl::PolyDataPointArray* points = message->GetPoints();
    REQUIRE(points != nullptr);
    REQUIRE(points->GetNumberOfPoints() == static_cast<int>(vertices_m.size()));
    for (std::size_t i = 0; i < vertices_m.size(); ++i) {
      igtlFloat32 xyz[3];
      points->GetPoint(static_cast<unsigned int>(i), xyz);
      const Eigen::Vector3d received(xyz[0], xyz[1], xyz[2]);
      CHECK((received - 1000.0 * vertices_m[i]).norm() < 1e-4);
    }
    igtl::PolyDataCellArray* polygons = message->GetPolygons();
    REQUIRE(polygons != nullptr);
    REQUIRE(polygons->GetNumberOfCells() == triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      REQUIRE(polygons->GetCellSize(static_cast<unsigned int>(t)) == 3);
      igtlUint32 cell[3];
      polygons->GetCell(static_cast<unsigned int>(t), cell);
      for (int k = 0; k < 3; ++k) CHECK(static_cast<int>(cell[k]) == triangles[t][k]);
    }
  }

  // The server counts a message once send() returned, which may be after the client read it.
  CHECK(waitFor([&] { return server.counters().messages_sent == 3; }));
  const IgtlServer::Counters counters = server.counters();
  CHECK(counters.clients_accepted == 1);
  CHECK(counters.clients_dropped == 0);
  CHECK(counters.bytes_sent ==
        3 * 58 + transform.raw.body_size + image_message.raw.body_size + mesh.raw.body_size);
}

TEST_CASE("igtl server drops a client that never reads and keeps serving the others", "[igtl]") {
  constexpr std::size_t kQueueLimit = 256 * 1024;
  IgtlServer server(IgtlServerOptions{.port = 0, .max_queued_bytes_per_client = kQueueLimit});

  // The stalled client: a plain socket with a small receive buffer that is never read.
  const int stalled = ::socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(stalled >= 0);
  const int small_buffer = 4096;
  ::setsockopt(stalled, SOL_SOCKET, SO_RCVBUF, &small_buffer, sizeof small_buffer);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::connect(stalled, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0);

  TestClient reader(server.port());
  REQUIRE(waitFor([&] { return server.clientCount() == 2; }));

  // 16 KiB frames: the reader takes each before the next is sent, so only the stalled client's
  // queue grows; once the kernel's buffers are full it passes the limit and is dropped.
  cv::Mat image(128, 128, CV_8UC1, cv::Scalar(99));
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  constexpr int kMaxFrames = 4000;  // far above what the socket buffers hold
  int frames_sent = 0;
  while (server.counters().clients_dropped == 0 && frames_sent < kMaxFrames) {
    server.sendImage("Live", image, 1e-4, 1e-4, pose, 0.01 * frames_sent);
    ++frames_sent;
    const ReceivedMessage received = reader.receive();
    REQUIRE(received.raw.type == "IMAGE");
    REQUIRE(std::abs(received.raw.timestamp_s - 0.01 * (frames_sent - 1)) < 1e-6);
  }
  INFO("frames sent before the drop: " << frames_sent);
  REQUIRE(server.counters().clients_dropped == 1);
  CHECK(server.clientCount() == 1);
  CHECK(frames_sent > static_cast<int>(kQueueLimit / (128 * 128)));  // the queue did fill

  // The reader is still served.
  server.sendTransform("Probe", pose, 99.0);
  const ReceivedMessage after = reader.receive();
  CHECK(after.raw.type == "TRANSFORM");
  CHECK(after.raw.timestamp_s == 99.0);

  // The stalled client was disconnected: reading what reached it ends in end-of-file.
  std::vector<char> buffer(1 << 16);
  bool end_of_file = false;
  const auto deadline = std::chrono::steady_clock::now() + kWaitLimit;
  while (!end_of_file && std::chrono::steady_clock::now() < deadline) {
    pollfd fd{stalled, POLLIN, 0};
    if (::poll(&fd, 1, 100) <= 0) continue;
    const ssize_t n = ::recv(stalled, buffer.data(), buffer.size(), 0);
    end_of_file = n == 0 || (n < 0 && errno == ECONNRESET);
  }
  CHECK(end_of_file);
  ::close(stalled);
  CHECK(server.counters().clients_accepted == 2);
}

TEST_CASE("igtl server on a port in use fails naming the port", "[igtl]") {
  IgtlServer first(IgtlServerOptions{.port = 0});
  const std::string port = std::to_string(first.port());
  try {
    IgtlServer second(IgtlServerOptions{.port = first.port()});
    FAIL("a second server bound the same port " << port);
  } catch (const std::runtime_error& error) {
    const std::string text = error.what();
    INFO(text);
    CHECK(text.find("127.0.0.1:" + port) != std::string::npos);
    CHECK(text.find("Address already in use") != std::string::npos);
  }
}

TEST_CASE("igtl server rejects bad input naming the field", "[igtl]") {
  CHECK_THROWS_WITH(IgtlServer(IgtlServerOptions{.bind_address = "localhost:1"}),
                    Catch::Contains("bind_address") && Catch::Contains("localhost:1"));
  CHECK_THROWS_WITH(IgtlServer(IgtlServerOptions{.port = 70000}), Catch::Contains("port = 70000"));
  IgtlServer server(IgtlServerOptions{.port = 0});
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  CHECK_THROWS_WITH(
      server.sendTransform("a_name_longer_than_20_chars", pose, 0.0),
      Catch::Contains("device_name") && Catch::Contains("a_name_longer_than_20_chars"));
  CHECK_THROWS_WITH(server.sendTransform("Probe", pose, -1.0), Catch::Contains("timestamp_s = -1"));
  CHECK_THROWS_WITH(server.sendImage("Image", cv::Mat(4, 4, CV_16UC1), 1e-4, 1e-4, pose, 0.0),
                    Catch::Contains("image_u8.type"));
  CHECK_THROWS_WITH(server.sendImage("Image", cv::Mat(4, 4, CV_8UC1), 0.0, 1e-4, pose, 0.0),
                    Catch::Contains("pixel_spacing_x_m = 0"));
  CHECK_THROWS_WITH(server.sendPolyData("Mesh", {{0, 0, 0}}, {{0, 0, 1}}, 0.0),
                    Catch::Contains("triangles[0][2] = 1"));
}

TEST_CASE("igtl server sends from several threads whole messages in each thread's order",
          "[igtl]") {
  IgtlServer server(IgtlServerOptions{.port = 0});
  TestClient client(server.port());
  REQUIRE(waitFor([&] { return server.clientCount() == 1; }));

  // Each thread sends its own device; the pose's x encodes the sequence number (mm on the wire).
  constexpr int kThreads = 3;
  constexpr int kPerThread = 200;
  std::vector<std::thread> senders;
  for (int thread = 0; thread < kThreads; ++thread) {
    senders.emplace_back([&server, thread] {
      for (int i = 0; i < kPerThread; ++i) {
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.translation() = Eigen::Vector3d(0.001 * i, 0.0, 0.0);
        server.sendTransform("Sender" + std::to_string(thread), pose, i);
      }
    });
  }
  for (auto& sender : senders) sender.join();

  std::array<int, kThreads> next{};
  for (int n = 0; n < kThreads * kPerThread; ++n) {
    const ReceivedMessage received = client.receive();  // whole, CRC checked
    REQUIRE(received.raw.type == "TRANSFORM");
    REQUIRE(received.raw.name.rfind("Sender", 0) == 0);
    const int thread = std::stoi(received.raw.name.substr(6));
    REQUIRE(thread >= 0);
    REQUIRE(thread < kThreads);
    auto* message = dynamic_cast<igtl::TransformMessage*>(received.message.GetPointer());
    REQUIRE(message != nullptr);
    igtl::Matrix4x4 matrix;
    message->GetMatrix(matrix);
    REQUIRE(received.raw.timestamp_s == next[thread]);
    REQUIRE(matrix[0][3] == Approx(1.0 * next[thread]).margin(1e-4));
    ++next[thread];
  }
  for (int thread = 0; thread < kThreads; ++thread) CHECK(next[thread] == kPerThread);
  CHECK(waitFor([&] { return server.counters().messages_sent == kThreads * kPerThread; }));
}

TEST_CASE("igtl server refuses clients past max_clients and forgets closed ones", "[igtl]") {
  IgtlServer server(IgtlServerOptions{.port = 0, .max_clients = 1});
  auto first = std::make_unique<TestClient>(server.port());
  REQUIRE(waitFor([&] { return server.clientCount() == 1; }));

  // The second connection is accepted by the kernel, then closed by the server: end-of-file.
  const int refused = ::socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(refused >= 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::connect(refused, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0);
  pollfd fd{refused, POLLIN, 0};
  REQUIRE(::poll(&fd, 1, kReceiveTimeoutMs) == 1);
  char byte = 0;
  const ssize_t n = ::recv(refused, &byte, 1, 0);
  CHECK((n == 0 || (n < 0 && errno == ECONNRESET)));
  ::close(refused);
  CHECK(server.clientCount() == 1);
  CHECK(server.counters().clients_accepted == 1);

  // A client that leaves is removed without counting as dropped; a new one then fits.
  first.reset();
  REQUIRE(waitFor([&] { return server.clientCount() == 0; }));
  TestClient second(server.port());
  REQUIRE(waitFor([&] { return server.clientCount() == 1; }));
  server.sendTransform("Probe", Eigen::Isometry3d::Identity(), 1.0);
  CHECK(second.receive().raw.name == "Probe");
  CHECK(server.counters().clients_dropped == 0);
  CHECK(server.counters().clients_accepted == 2);
}
