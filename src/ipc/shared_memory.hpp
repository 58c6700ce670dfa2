#pragma once
// A POSIX shared-memory region (shm_open + mmap), owned RAII. The creator sizes it and unlinks
// the name when it goes away; openers map an existing region. Setup only (not RT): throws
// IpcError with the name, the call and errno's text.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace ius::ipc {

struct IpcError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class SharedMemoryRegion {
 public:
  // Creates (or replaces) the region `name` ("/ius-..."), zero-filled, `size` bytes.
  static SharedMemoryRegion create(const std::string& name, std::size_t size);
  // Opens an existing region; its size is read from the object.
  static SharedMemoryRegion open(const std::string& name, bool writable = false);

  SharedMemoryRegion() = default;
  SharedMemoryRegion(SharedMemoryRegion&& other) noexcept;
  SharedMemoryRegion& operator=(SharedMemoryRegion&& other) noexcept;
  SharedMemoryRegion(const SharedMemoryRegion&) = delete;
  SharedMemoryRegion& operator=(const SharedMemoryRegion&) = delete;
  ~SharedMemoryRegion();

  void* data() const { return data_; }
  std::size_t size() const { return size_; }
  const std::string& name() const { return name_; }
  bool valid() const { return data_ != nullptr; }

 private:
  void release() noexcept;

  std::string name_;
  void* data_ = nullptr;
  std::size_t size_ = 0;
  bool owner_ = false;
};

// Checks a shm name: starts with '/', no other '/', 2..250 characters. Throws IpcError naming it.
void checkShmName(const std::string& name);

}  // namespace ius::ipc
