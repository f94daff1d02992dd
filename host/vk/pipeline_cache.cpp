#include "host/vk/pipeline_cache.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "host/vk/vk_check.h"
#include "host/vk/vk_struct.h"

namespace facemote::vk {
namespace {

// What the file holds before the driver's data: whose cache it is and a check of its bytes, so
// that a truncated, corrupt or foreign file never reaches the driver.
struct FileHeader {
  std::array<char, 8> magic;
  std::uint64_t key;        // PipelineCache's key: device, driver and content
  std::uint64_t dataBytes;  // the driver's data that follows
  std::uint64_t dataHash;   // hashBytes of it
};
static_assert(sizeof(FileHeader) == 32);
constexpr std::array<char, 8> kMagic{'F', 'M', 'P', 'C', 'A', 'C', 'H', '1'};

template <class T>
std::uint64_t hashValue(const T& value, std::uint64_t seed) {
  return hashBytes(std::as_bytes(std::span(&value, 1)), seed);
}

// The device, the driver and the content: a cache is only read where all three match.
std::uint64_t cacheKey(const DeviceInfo& info, std::uint64_t contentKey) {
  std::uint64_t key = hashBytes(std::as_bytes(std::span(&contentKey, 1)));
  key = hashValue(info.vendorId, key);
  key = hashValue(info.deviceId, key);
  key = hashValue(info.driverVersion, key);
  return hashBytes(std::as_bytes(std::span(info.pipelineCacheUuid)), key);
}

// Why the driver's own header (VkPipelineCacheHeaderVersionOne) is not this device's; empty if
// it is.
std::string headerMismatch(std::span<const std::byte> data, const DeviceInfo& info) {
  VkPipelineCacheHeaderVersionOne header{};
  if (data.size() < sizeof(header)) return "shorter than the driver's header";
  std::memcpy(&header, data.data(), sizeof(header));
  if (header.headerVersion != VK_PIPELINE_CACHE_HEADER_VERSION_ONE) return "header version";
  if (header.headerSize < sizeof(header) || header.headerSize > data.size()) return "header size";
  if (header.vendorID != info.vendorId || header.deviceID != info.deviceId) return "another device";
  if (std::memcmp(header.pipelineCacheUUID, info.pipelineCacheUuid.data(), VK_UUID_SIZE) != 0) {
    return "another pipelineCacheUUID";
  }
  return "";
}

// The whole of `fd`, a regular file of at most kMaxPipelineCacheBytes; empty with `why` set
// otherwise.
std::vector<std::byte> readAll(int fd, std::string& why) {
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    why = "not a regular file";
    return {};
  }
  if (static_cast<std::uint64_t>(st.st_size) > kMaxPipelineCacheBytes + sizeof(FileHeader)) {
    why = std::to_string(st.st_size) + " bytes, more than a cache may be";
    return {};
  }
  std::vector<std::byte> bytes(static_cast<std::size_t>(st.st_size));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      why = n < 0 ? std::strerror(errno) : "shorter than its size";
      return {};
    }
    done += static_cast<std::size_t>(n);
  }
  return bytes;
}

bool writeAll(int fd, std::span<const std::byte> bytes) {
  while (!bytes.empty()) {
    const ssize_t n = write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes = bytes.subspan(static_cast<std::size_t>(n));
  }
  return true;
}

std::string hex(std::uint64_t value) {
  std::array<char, 17> text{};
  std::snprintf(text.data(), text.size(), "%016llx", static_cast<unsigned long long>(value));
  return text.data();
}

}  // namespace

std::uint64_t hashBytes(std::span<const std::byte> bytes, std::uint64_t seed) {
  for (const std::byte b : bytes) {
    seed = (seed ^ static_cast<std::uint8_t>(b)) * 0x100000001b3ull;
  }
  return seed;
}

PipelineCache::PipelineCache(const Context& context, std::uint64_t contentKey,
                             PipelineCacheOptions options)
    : context_(&context),
      options_(std::move(options)),
      key_(cacheKey(context.info(), contentKey)),
      cache_(context.device(), vkDestroyPipelineCache) {
  if (!options_.directory.empty()) {
    file_ = options_.directory / ("pipelines-" + hex(key_) + ".bin");
    loaded_ = readValidFile();
  }
  auto info = vkStruct<VkPipelineCacheCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO);
  info.initialDataSize = loaded_.size();
  info.pInitialData = loaded_.data();
  VK_CHECK(vkCreatePipelineCache(context.device(), &info, nullptr, cache_.out()));
}

PipelineCache::~PipelineCache() {
  save();
}

void PipelineCache::tell(const std::string& text) const {
  if (options_.note) options_.note("pipeline cache: " + text);
}

std::vector<std::byte> PipelineCache::readValidFile() const {
  const int fd = open(file_.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    tell(errno == ENOENT ? "none yet at " + file_.string()
                         : "cannot read " + file_.string() + ": " + std::strerror(errno));
    return {};
  }
  std::string why;
  std::vector<std::byte> bytes = readAll(fd, why);
  close(fd);
  FileHeader header{};
  if (why.empty() && bytes.size() < sizeof(header)) why = "shorter than its header";
  if (why.empty()) {
    std::memcpy(&header, bytes.data(), sizeof(header));
    const auto data = std::span(bytes).subspan(sizeof(header));
    if (header.magic != kMagic || header.key != key_) {
      why = "not facemote's cache for this device, driver and build";
    } else if (header.dataBytes != data.size() || header.dataHash != hashBytes(data)) {
      why = "truncated or corrupt";
    } else if (const std::string mismatch = headerMismatch(data, context_->info());
               !mismatch.empty()) {
      why = "the driver's header does not match (" + mismatch + ")";
    }
  }
  if (!why.empty()) {
    tell("ignored " + file_.string() + ": " + why);
    return {};
  }
  tell("read " + file_.string() + " (" + std::to_string(header.dataBytes) + " bytes)");
  return {bytes.begin() + sizeof(header), bytes.end()};
}

void PipelineCache::save() noexcept {
  if (file_.empty() || !cache_.get()) return;
  try {
    std::size_t size = 0;
    VK_CHECK(vkGetPipelineCacheData(context_->device(), cache_.get(), &size, nullptr));
    std::vector<std::byte> data(size);
    VK_CHECK(vkGetPipelineCacheData(context_->device(), cache_.get(), &size, data.data()));
    data.resize(size);
    if (data == loaded_) return;  // nothing new: leave the file as it is
    if (data.size() > kMaxPipelineCacheBytes) {
      tell("not written: " + std::to_string(data.size()) + " bytes");
      return;
    }
    writeFile(data);
  } catch (const std::exception& e) {
    tell(std::string("not written: ") + e.what());
  }
}

// The temporary is made fresh (O_EXCL, O_NOFOLLOW) and renamed over the file, which replaces a
// file but never writes through a link; a link where the file goes is left alone.
void PipelineCache::writeFile(std::span<const std::byte> data) const {
  std::error_code error;
  std::filesystem::create_directories(options_.directory, error);
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(file_, error))) {
    tell("not written: " + file_.string() + " is a symbolic link");
    return;
  }
  const std::string temporary =
      file_.string() + ".tmp-" + std::to_string(static_cast<long long>(getpid()));
  const int fd =
      open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    tell("not written: " + temporary + ": " + std::strerror(errno));
    return;
  }
  const FileHeader header{kMagic, key_, data.size(), hashBytes(data)};
  const bool written = writeAll(fd, std::as_bytes(std::span(&header, 1))) && writeAll(fd, data);
  // No fsync: a cache lost in a crash costs one slow start, and a torn file fails its check.
  const bool closed = close(fd) == 0;
  if (!written || !closed || std::rename(temporary.c_str(), file_.c_str()) != 0) {
    tell("not written: " + file_.string() + ": " + std::strerror(errno));
    unlink(temporary.c_str());
    return;
  }
  tell("wrote " + file_.string() + " (" + std::to_string(data.size()) + " bytes)");
}

}  // namespace facemote::vk
