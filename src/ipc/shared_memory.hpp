#pragma once
// A POSIX shared-memory region (shm_open + mmap), owned RAII. The creator sizes it and unlinks
// the name when it goes away, unless the name has been taken over by a newer region meanwhile (a
// restarted writer); openers map an existing region. Setup only (not RT): throws IpcError with
// the name, the call and errno's text.
//
// A region is identified by its object's (st_dev, st_ino). A writer that restarts unlinks the
// name and creates a new object: a reader's mapping keeps the old one alive but silent, so
// readers compare their identity with shmIdentity(name) to notice and reopen.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace ius::ipc {

struct IpcError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ShmIdentity {
  std::uint64_t device = 0;
  std::uint64_t inode = 0;
  bool operator==(const ShmIdentity&) const = default;
  std::string describe() const;  // "dev 24 inode 1234"
};

// The identity of the object `name` refers to now; nullopt if there is none (ENOENT). Throws
// IpcError on any other failure.
std::optional<ShmIdentity> shmIdentity(const std::string& name);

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
  // The object this region maps (stays valid after the name is unlinked or reused).
  const ShmIdentity& identity() const { return identity_; }

 private:
  void release() noexcept;

  std::string name_;
  void* data_ = nullptr;
  std::size_t size_ = 0;
  ShmIdentity identity_;
  bool owner_ = false;
};

// Checks a shm name: starts with '/', no other '/', 2..250 characters. Throws IpcError naming it.
void checkShmName(const std::string& name);

}  // namespace ius::ipc
