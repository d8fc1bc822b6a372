// One component's slice of a checkpoint: an HDF5 group of checkpoint.h5 holding the scalars and
// arrays that component needs to continue bit-identically (as LAMMPS's fixes write their own
// restart data). The run session creates one group per component and hands it over; the component
// writes and reads its own names and knows nothing of the others'.
//
// Reading is defensive: a missing or mistyped dataset, or one whose length is not what the reader
// expects (or more than the file could hold), throws std::runtime_error naming group/name.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace perigran {

// A creation property list of `property_class` (H5P_FILE_CREATE, H5P_GROUP_CREATE,
// H5P_DATASET_CREATE) that records no creation or modification times, so that the same run
// writes the same checkpoint bytes at any hour. The caller closes it (H5Pclose).
hid_t untimed_creation(hid_t property_class);

class CheckpointGroup {
public:
  // Creates the group `name` under `parent` (a file or group) for writing, or opens it for reading.
  static CheckpointGroup create(hid_t parent, const std::string& name);
  static CheckpointGroup open(hid_t parent, const std::string& name);
  static bool exists(hid_t parent, const std::string& name);
  CheckpointGroup(CheckpointGroup&& other) noexcept;
  CheckpointGroup& operator=(CheckpointGroup&&) = delete;
  CheckpointGroup(const CheckpointGroup&) = delete;
  ~CheckpointGroup();

  const std::string& name() const { return name_; }
  hid_t id() const { return id_; }

  void put(const char* name, double value);
  void put(const char* name, std::int64_t value);
  void put(const char* name, const std::string& text);
  // rows × cols values (cols = 0: a one-dimensional dataset of `rows`).
  void put(const char* name, const double* data, std::size_t rows, std::size_t cols = 0);
  void put(const char* name, const std::int64_t* data, std::size_t rows, std::size_t cols = 0);
  void put_strings(const char* name, const std::vector<std::string>& texts);

  bool has(const char* name) const;
  double get_double(const char* name) const;
  std::int64_t get_int(const char* name) const;
  std::string get_text(const char* name) const;
  // Exactly `count` values; count < 0: whatever the dataset holds (no more than the file could).
  std::vector<double> get_doubles(const char* name, std::int64_t count = -1) const;
  std::vector<std::int64_t> get_ints(const char* name, std::int64_t count = -1) const;
  std::vector<std::string> get_strings(const char* name, std::int64_t count = -1) const;
  // The number of elements of a dataset (its first dimension times the others).
  std::int64_t extent(const char* name) const;

private:
  CheckpointGroup(hid_t id, std::string name) : id_(id), name_(std::move(name)) {}
  [[noreturn]] void fail(const char* name, const std::string& what) const;
  void read_into(const char* name, hid_t type, void* data, std::int64_t count) const;
  hid_t id_ = -1;
  std::string name_;
};

// A component that saves and restores its own part of a checkpoint.
class Checkpointed {
public:
  virtual ~Checkpointed() = default;
  virtual void save_checkpoint(CheckpointGroup& group) const = 0;
  virtual void restore_checkpoint(const CheckpointGroup& group) = 0;
};

} // namespace perigran
