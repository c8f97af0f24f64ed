// Internal: see mapped_floats.hpp.
#include "mapped_floats.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>

namespace g2t::schema::detail {
namespace {

class FileMappedFloats final : public MappedFloats {
 public:
  FileMappedFloats(int fd, std::uint64_t offset, void* base, std::size_t length, std::size_t skip, std::size_t count)
      : MappedFloats(static_cast<const unsigned char*>(base) + skip, count), fd_(fd), offset_(offset), base_(base), length_(length) {}
  ~FileMappedFloats() override {
    ::munmap(base_, length_);
    ::close(fd_);
  }

  bool copy(std::size_t first, std::size_t count, float* out) const override {
    if (first > size_ || count > size_ - first) return false;
    auto* to = reinterpret_cast<char*>(out);
    std::size_t left = count * sizeof(float);
    auto at = static_cast<off_t>(offset_ + first * sizeof(float));
    while (left > 0) {
      const ssize_t got = ::pread(fd_, to, left, at);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return false;
      to += got;
      at += got;
      left -= static_cast<std::size_t>(got);
    }
    return true;
  }

 private:
  int fd_;                 // kept open for copy()
  std::uint64_t offset_;   // of value 0 in the file
  void* base_;
  std::size_t length_;
};

bool littleEndianHost() {
#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__)
  return __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
#else
  return false;
#endif
}

/// Whether `d` holds its values as plain little-endian float32 bytes in contiguous storage of the file.
bool plainInFile(const h5::Data& d) {
  h5::Plist dcpl(H5Dget_create_plist(d.ds.get()));
  h5::Datatype t(H5Dget_type(d.ds.get()));
  return dcpl.valid() && t.valid() && H5Pget_layout(dcpl.get()) == H5D_CONTIGUOUS && H5Pget_nfilters(dcpl.get()) == 0 &&
         H5Pget_external_count(dcpl.get()) == 0 && H5Tequal(t.get(), H5T_IEEE_F32LE) > 0 && littleEndianHost();
}

/// A duplicate of the descriptor HDF5 reads `d`'s file through (the sec2 driver's), so that the mapping
/// is of the very file HDF5 parsed, not of whatever the path names now; -1 for another driver.
int openedFile(const h5::Data& d) {
  const hid_t file = H5Iget_file_id(d.ds.get());
  if (file < 0) return -1;
  h5::Plist fapl(H5Fget_access_plist(file));
  void* handle = nullptr;  // for sec2: the address of its int descriptor
  const bool ok = fapl.valid() && H5Pget_driver(fapl.get()) == H5FD_SEC2 && H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) >= 0 &&
                  handle != nullptr;
  H5Fclose(file);  // releases the reference H5Iget_file_id took, not the file
  return ok ? ::fcntl(*static_cast<int*>(handle), F_DUPFD_CLOEXEC, 0) : -1;
}

}  // namespace

std::shared_ptr<const MappedFloats> mapFloats(const h5::Reader& r, const h5::Data& d) {
  if (d.count == 0 || !plainInFile(d)) return nullptr;
  const haddr_t offset = H5Dget_offset(d.ds.get());  // from the start of the file, user block (seal) included
  const std::uint64_t bytes = d.count * sizeof(float);
  if (offset == HADDR_UNDEF || H5Dget_storage_size(d.ds.get()) != bytes) return nullptr;  // any alignment: read by memcpy
  const int fd = openedFile(d);
  if (fd < 0) return nullptr;
  struct stat st {};
  const bool stat_ok = ::fstat(fd, &st) == 0;
  if (stat_ok && (offset > static_cast<std::uint64_t>(st.st_size) || bytes > static_cast<std::uint64_t>(st.st_size) - offset)) {
    ::close(fd);
    r.fail(d.path, "its " + std::to_string(bytes) + " bytes at offset " + std::to_string(offset) + " extend beyond the end of the file (" +
                       std::to_string(st.st_size) + " bytes)");
  }
  const auto page = static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
  const std::uint64_t start = offset / page * page, skip = offset - start;
  void* base = stat_ok ? ::mmap(nullptr, skip + bytes, PROT_READ, MAP_PRIVATE, fd, static_cast<off_t>(start)) : MAP_FAILED;
  if (base == MAP_FAILED) {
    ::close(fd);
    return nullptr;
  }
  return std::make_shared<FileMappedFloats>(fd, offset, base, skip + bytes, skip, d.count);
}

}  // namespace g2t::schema::detail
