// One owner for one HDF5 identifier (a file, group, dataset, dataspace, datatype, attribute or
// property list): it is closed with the matching H5*close when the owner goes, on every way out.
#pragma once
#include <hdf5.h>

namespace perigran::h5 {

class Handle {
public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) reset(), id_ = o.id_, o.id_ = -1;
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes the identifier now (a negative one is left alone).
  void reset();
  // Gives the identifier up without closing it: for a file a failed write left in a state that
  // HDF5 cannot close safely (sim/io/run_file.cpp), which is left to the kernel.
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }

private:
  hid_t id_ = -1;
};

} // namespace perigran::h5
