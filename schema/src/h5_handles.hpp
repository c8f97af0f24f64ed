#pragma once
// Internal: RAII ownership of HDF5 identifiers, the error-stack guard, and the HDF5 type of each C++ scalar.
// Only schema/src includes this header; hdf5.h never reaches users of g2t::schema.

#include <hdf5.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <utility>

namespace g2t::schema::h5 {

/// Owns one HDF5 identifier and releases it with Close.
template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      close();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  ~Handle() { close(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Releases the identifier; returns HDF5's result (negative on failure, 0 if nothing was held).
  herr_t close() {
    const herr_t r = id_ >= 0 ? Close(id_) : 0;
    id_ = H5I_INVALID_HID;
    return r;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using File = Handle<H5Fclose>;
using Group = Handle<H5Gclose>;
using Dataset = Handle<H5Dclose>;
using Dataspace = Handle<H5Sclose>;
using Datatype = Handle<H5Tclose>;
using Plist = Handle<H5Pclose>;
using Attribute = Handle<H5Aclose>;

/// Serialises all our HDF5 use and, for its lifetime, turns off HDF5's automatic error printing (the
/// previous handler is restored afterwards). Errors are read from the stack by lastError() instead.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

 private:
  std::unique_lock<std::mutex> lock_;
  H5E_auto2_t old_func_ = nullptr;
  void* old_data_ = nullptr;
};

/// The innermost description on HDF5's error stack ("" if empty); clears the stack.
std::string lastError();

/// HDF5 file (little-endian, fixed) and memory types of the scalars we store.
template <typename T> struct TypeOf;
template <> struct TypeOf<int8_t> { static hid_t file() { return H5T_STD_I8LE; } static hid_t mem() { return H5T_NATIVE_INT8; } static const char* name() { return "int8"; } };
template <> struct TypeOf<uint8_t> { static hid_t file() { return H5T_STD_U8LE; } static hid_t mem() { return H5T_NATIVE_UINT8; } static const char* name() { return "uint8"; } };
template <> struct TypeOf<int16_t> { static hid_t file() { return H5T_STD_I16LE; } static hid_t mem() { return H5T_NATIVE_INT16; } static const char* name() { return "int16"; } };
template <> struct TypeOf<uint16_t> { static hid_t file() { return H5T_STD_U16LE; } static hid_t mem() { return H5T_NATIVE_UINT16; } static const char* name() { return "uint16"; } };
template <> struct TypeOf<uint32_t> { static hid_t file() { return H5T_STD_U32LE; } static hid_t mem() { return H5T_NATIVE_UINT32; } static const char* name() { return "uint32"; } };
template <> struct TypeOf<int32_t> { static hid_t file() { return H5T_STD_I32LE; } static hid_t mem() { return H5T_NATIVE_INT32; } static const char* name() { return "int32"; } };
template <> struct TypeOf<int64_t> { static hid_t file() { return H5T_STD_I64LE; } static hid_t mem() { return H5T_NATIVE_INT64; } static const char* name() { return "int64"; } };
template <> struct TypeOf<uint64_t> { static hid_t file() { return H5T_STD_U64LE; } static hid_t mem() { return H5T_NATIVE_UINT64; } static const char* name() { return "uint64"; } };
template <> struct TypeOf<float> { static hid_t file() { return H5T_IEEE_F32LE; } static hid_t mem() { return H5T_NATIVE_FLOAT; } static const char* name() { return "float32"; } };
template <> struct TypeOf<double> { static hid_t file() { return H5T_IEEE_F64LE; } static hid_t mem() { return H5T_NATIVE_DOUBLE; } static const char* name() { return "float64"; } };

}  // namespace g2t::schema::h5
