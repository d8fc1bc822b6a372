#include "render/compare_job.h"

#include "render/input_error.h"
#include "render/png_io.h"

#include <algorithm>
#include <ostream>
#include <set>

namespace fs = std::filesystem;

namespace perigran::render {

bool CompareReport::all_within() const {
  return !pairs.empty() &&
         std::all_of(pairs.begin(), pairs.end(), [](const PairOutcome& p) { return p.within; });
}

namespace {

Image read_or_throw(const fs::path& path) {
  try {
    return read_png(path);
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
}

std::set<std::string> png_names(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file() && entry.path().extension() == ".png")
      names.insert(entry.path().filename().string());
  return names;
}

PairOutcome compare_pair(const std::string& name, const fs::path& a, const fs::path& b,
                         const std::optional<fs::path>& out_dir,
                         const CompareTolerance& tolerance) {
  const Image image_a = read_or_throw(a), image_b = read_or_throw(b);
  PairOutcome outcome{name, compare_images(image_a, image_b, tolerance.pixel_threshold), false, ""};
  outcome.within = outcome.result.within(tolerance);
  if (!outcome.result.same_size)
    outcome.problem = std::to_string(image_a.width) + "x" + std::to_string(image_a.height) +
                      " vs " + std::to_string(image_b.width) + "x" + std::to_string(image_b.height);
  if (out_dir) {
    const std::string stem = fs::path(name).stem().string();
    if (outcome.result.same_size)
      write_png(*out_dir / (stem + "_diff.png"), difference_image(image_a, image_b));
    write_png(*out_dir / (stem + "_panel.png"),
              comparison_panel(image_a, image_b, "A: " + a.filename().string(),
                               "B: " + b.filename().string()));
  }
  return outcome;
}

} // namespace

CompareReport compare_paths(const fs::path& a, const fs::path& b,
                            const std::optional<fs::path>& out_dir,
                            const CompareTolerance& tolerance, std::ostream& log) {
  for (const fs::path& p : {a, b})
    if (!fs::exists(p)) throw InputError(p.string() + " does not exist");
  if (fs::is_directory(a) != fs::is_directory(b))
    throw InputError("compare two PNG files or two folders, not one of each");
  if (out_dir) {
    std::error_code error;
    fs::create_directories(*out_dir, error);
    if (!fs::is_directory(*out_dir))
      throw InputError("cannot create output folder " + out_dir->string());
  }
  CompareReport report;
  if (!fs::is_directory(a)) {
    report.pairs.push_back(compare_pair(a.filename().string(), a, b, out_dir, tolerance));
  } else {
    const std::set<std::string> in_a = png_names(a), in_b = png_names(b);
    std::set<std::string> all = in_a;
    all.insert(in_b.begin(), in_b.end());
    if (all.empty())
      throw InputError("neither " + a.string() + " nor " + b.string() + " holds PNG files");
    bool any_common = false;
    for (const std::string& name : all) {
      if (!in_a.count(name) || !in_b.count(name)) {
        report.pairs.push_back(
            {name, {}, false, in_a.count(name) ? "missing in B" : "missing in A"});
        continue;
      }
      any_common = true;
      report.pairs.push_back(compare_pair(name, a / name, b / name, out_dir, tolerance));
    }
    if (!any_common)
      throw InputError(a.string() + " and " + b.string() + " share no PNG file name");
  }
  for (const PairOutcome& p : report.pairs) {
    log << (p.within ? "ok      " : "DIFFERS ") << p.name << "  ";
    if (!p.problem.empty() && !p.result.same_size && p.problem.rfind("missing", 0) == 0)
      log << p.problem;
    else
      log << p.result.summary() << (p.problem.empty() ? "" : " (" + p.problem + ")");
    log << "\n";
  }
  log << (report.all_within() ? "within" : "beyond") << " tolerance (rms <= " << tolerance.max_rms
      << ", share <= " << tolerance.max_share << " of pixels differing by more than "
      << tolerance.pixel_threshold << ")\n";
  return report;
}

} // namespace perigran::render
