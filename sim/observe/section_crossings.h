// Signed crossings of the section z = z' (Eq. another flow rate). Counted along the wave's
// direction: +1 when a sphere passes z' moving with the wave (toward −z), −1 against it. The
// observer must run every step; it compares each sphere's unwrapped height z + image·L with the
// previous step's, so a crossing through the periodic boundary is never missed or doubled.
// Σ directions over a run = (net displacement along the wave) / L, to within one crossing.
#pragma once
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <vector>

#include "sim/hdf5/checkpoint_group.h"
#include "sim/observe/diagnostics.h"
#include "sim/run/observer.h"

namespace perigran {

struct CrossingEvent {
  double t;              // linearly interpolated crossing time
  std::int64_t particle; // sphere id (0-based)
  int direction;         // +1 along the wave, −1 against it
};

class SectionCrossings : public Observer, public Checkpointed {
public:
  using Sink = std::function<void(const CrossingEvent&)>;
  SectionCrossings(double section_z, double length, Sink sink)
      : section_(section_z), length_(length), sink_(std::move(sink)) {}

  void observe(const Snapshot& snap) override {
    const auto& s = snap.state;
    const std::int64_t n = s.size();
    if (previous_.size() != static_cast<std::size_t>(n)) { // first call: remember, no events
      previous_.resize(n);
      cell_.resize(n);
      for (std::int64_t i = 0; i < n; ++i) {
        previous_[i] = unwrapped(s, i);
        cell_[i] = cell_of(previous_[i]);
      }
      set_bounds();
      previous_time_ = s.time;
      return;
    }
    // Which spheres left their copy of the section interval (or have a NaN height) is found in a
    // vectorised pass that marks them; in a step where one did (a third of the steps on the paper's
    // scene), a scan of the marks, taken only at a mark, reports its crossings. The unwrapped
    // heights come first, the images going to double through exact_double(): a plain conversion
    // of int64 to double in lanes takes AVX-512, and without it GCC leaves the pass scalar. Both
    // loops run in lanes.
    now_.resize(n);
    gone_.resize(n);
    const double* z = s.position.data() + 2; // z of sphere i at z[3 i]
    const std::int64_t* image = s.image.data();
    const double *low = low_.data(), length = length_;
    double* now = now_.data();
    std::uint8_t* gone = gone_.data();
    std::int64_t huge = 0;
#pragma omp simd reduction(| : huge)
    for (std::int64_t i = 0; i < n; ++i) {
      now[i] = z[3 * i] + exact_double(image[i]) * length; // as unwrapped(s, i)
      huge |= beyond_exact(image[i]);
    }
    if (huge) // 2^51 periodic images or more: never on a real run, but then the plain conversion
      for (std::int64_t i = 0; i < n; ++i)
        now[i] = unwrapped(s, i);
    std::int64_t left = 0;
#pragma omp simd reduction(| : left)
    for (std::int64_t i = 0; i < n; ++i) {
      const std::int64_t out = static_cast<std::int64_t>(!(now[i] >= low[i])) |
                               static_cast<std::int64_t>(!(now[i] < low[i] + length)); // cell test
      gone[i] = static_cast<std::uint8_t>(out);
      left |= out;
    }
    // The marks are read 8 at a time: a word of eight 0/1 bytes is zero for eight spheres that
    // stayed, and otherwise its set bits (one a marked sphere) are taken lowest first, so the
    // crossings come in the order of the spheres, without a branch a byte.
    static_assert(std::endian::native == std::endian::little); // byte k is bits 8k … 8k + 7
    if (left)
      for (std::int64_t base = 0; base < n; base += 8) {
        std::uint64_t word = 0;
        std::memcpy(&word, gone + base,
                    static_cast<std::size_t>(std::min<std::int64_t>(8, n - base)));
        for (; word != 0; word &= word - 1)
          report(s, base + std::countr_zero(word) / 8);
      }
    previous_.swap(now_);
    previous_time_ = s.time;
  }

  // The double nearest an image, in operations that run in lanes with AVX2: for |v| < 2^51, the
  // bits of the double 2^52 + 2^51 plus v are those of the double 2^52 + 2^51 + v (the same
  // exponent, v units of 1 in the mantissa), and subtracting 2^52 + 2^51 from it is exact. So it
  // equals static_cast<double>(v) to the bit there; beyond_exact(v) is nonzero outside.
  static double exact_double(std::int64_t v) {
    constexpr std::uint64_t kBits = 0x4338000000000000; // the double 2^52 + 2^51
    return std::bit_cast<double>(static_cast<std::uint64_t>(v) + kBits) - 6755399441055744.0;
  }
  static std::int64_t beyond_exact(std::int64_t v) {
    return static_cast<std::int64_t>((static_cast<std::uint64_t>(v) + (std::uint64_t{1} << 51)) >>
                                     52);
  }
  // What a checkpoint keeps so that a resumed run reports exactly the same crossings: each
  // sphere's last unwrapped z and section cell, and the time of the last observation.
  void save_checkpoint(CheckpointGroup& g) const override {
    g.put("previous_time", previous_time_);
    g.put("previous", previous_.data(), previous_.size());
    g.put("cell", cell_.data(), cell_.size());
  }
  void restore_checkpoint(const CheckpointGroup& g) override {
    previous_time_ = g.get_double("previous_time");
    previous_ = g.get_doubles("previous");
    cell_ = g.get_ints("cell", static_cast<std::int64_t>(previous_.size()));
    set_bounds();
  }

private:
  // Sphere i left its copy of the section interval this step: its crossings, to the sink.
  void report(const ParticleState& s, std::int64_t i) {
    const double now = now_[i], before = previous_[i];
    // Cell c spans [z' + cL, z' + (c+1)L): leaving it means crossing a copy of the section.
    const std::int64_t cell_before = cell_[i], cell_now = cell_of(now);
    cell_[i] = cell_now;
    low_[i] = low_of(cell_now);
    const int dz_sign = cell_now > cell_before ? +1 : -1; // +1: moved toward +z
    const int direction = static_cast<int>(kWaveDirection) * dz_sign;
    for (std::int64_t c = cell_before; c != cell_now; c += dz_sign) {
      const double plane = section_ + length_ * static_cast<double>(dz_sign > 0 ? c + 1 : c);
      const double fraction = (plane - before) / (now - before);
      sink_({previous_time_ + fraction * (s.time - previous_time_), i, direction});
    }
  }
  double unwrapped(const ParticleState& s, std::int64_t i) const {
    return s.position(2, i) + static_cast<double>(s.image[i]) * length_;
  }
  std::int64_t cell_of(double z) const {
    return static_cast<std::int64_t>(std::floor((z - section_) / length_));
  }
  double low_of(std::int64_t cell) const {
    return section_ + length_ * static_cast<double>(cell);
  }
  void set_bounds() {
    low_.resize(cell_.size());
    for (std::size_t i = 0; i < cell_.size(); ++i)
      low_[i] = low_of(cell_[i]);
  }
  double section_, length_;
  Sink sink_;
  std::vector<double> previous_;
  std::vector<std::int64_t> cell_; // periodic copy of the section interval each sphere is in
  std::vector<double> low_;        // its lower end, z' + cell · L
  std::vector<double> now_;        // this observation's unwrapped heights, before they are kept
  std::vector<std::uint8_t> gone_; // 1 for the spheres that left their interval this step
  double previous_time_ = 0;
};

} // namespace perigran
