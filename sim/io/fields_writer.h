// The fields writer: an observer that bins the spheres along the tube (sim/observe/tube_fields.h)
// and hands each row to the run file's /fields group.
#pragma once
#include "sim/io/run_file.h"
#include "sim/observe/tube_fields.h"
#include "sim/run/observer.h"

namespace perigran {

class FieldsRecorder : public Observer {
public:
  FieldsRecorder(const Scene& scene, RunFile& file)
      : file_(file), length_(scene.tube.length), bins_(scene.output.field_bins) {}
  void observe(const Snapshot& snap) override {
    bin_along_tube(snap.state, length_, bins_, row_);
    file_.append(row_);
  }
  void flush() override { file_.flush(); }

private:
  RunFile& file_;
  double length_;
  std::int64_t bins_;
  TubeFields row_;
};

} // namespace perigran
