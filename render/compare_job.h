// `perigran compare A B` as a library call: two PNGs, or two folders of PNGs matched by file
// name. Prints the figures per image, writes a diff image and an A | B | diff panel per pair,
// and reports whether all pairs are within tolerance. The golden-image tests call this too.
#pragma once
#include "render/image_compare.h"

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace perigran::render {

struct PairOutcome {
  std::string name;
  CompareResult result;
  bool within = false;
  std::string problem; // e.g. "missing in B"; empty when both images were read
};

struct CompareReport {
  std::vector<PairOutcome> pairs;
  bool all_within() const;
};

// Throws InputError if A or B is missing or unreadable, if one is a folder and the other not,
// or if two folders share no PNG name. With out_dir, writes NAME_diff.png and NAME_panel.png.
CompareReport compare_paths(const std::filesystem::path& a, const std::filesystem::path& b,
                            const std::optional<std::filesystem::path>& out_dir,
                            const CompareTolerance& tolerance, std::ostream& log);

} // namespace perigran::render
