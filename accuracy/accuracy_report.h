// The outputs of `perigran accuracy`: accuracy.csv (one row per integrator × wall × dt),
// accuracy.md (the same as a table, with the definitions and the notes) and accuracy.png
// (error against cost, one curve per integrator, PLplot).
#pragma once
#include <filesystem>
#include <string>

#include "accuracy/accuracy_study.h"

namespace perigran::accuracy {

// The CSV's header; the first eight columns are the ones the issue names.
extern const char* const kCsvHeader;

void write_csv(const std::filesystem::path& file, const StudyResult& study);
void write_markdown(const std::filesystem::path& file, const StudyResult& study,
                    const std::string& command);
// Three panels against seconds per unit of simulated time: worst restitution error, |energy drift|
// and |J_st deviation|, log–log. Points that are NaN or exactly zero (the reference) are left out.
void write_plot(const std::filesystem::path& file, const StudyResult& study);

// "dt/4", "dt", "2dt", … for a multiple of the paper's step.
std::string dt_label(double factor);

} // namespace perigran::accuracy
