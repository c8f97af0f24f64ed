// HDF5 error-stack guard and message extraction (see h5_handles.hpp).
#include "h5_handles.hpp"

namespace g2t::schema::h5 {
namespace {

std::mutex& hdf5Mutex() {
  static std::mutex m;
  return m;
}

herr_t innermost(unsigned n, const H5E_error2_t* e, void* out) {
  // Walking upward starts at the function where the error was detected: that description is the useful one.
  auto* s = static_cast<std::string*>(out);
  if (n == 0 && e->desc != nullptr) *s = e->desc;
  return 0;
}

}  // namespace

Session::Session() : lock_(hdf5Mutex()) {
  H5Eget_auto2(H5E_DEFAULT, &old_func_, &old_data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

Session::~Session() {
  H5Eclear2(H5E_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, old_func_, old_data_);
}

std::string lastError() {
  std::string s;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &s);
  H5Eclear2(H5E_DEFAULT);
  return s;
}

}  // namespace g2t::schema::h5
