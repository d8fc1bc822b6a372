// What the neighbour loop (contact_forces.h) keeps from one force evaluation to the next.
#pragma once
#include <cstdint>
#include <memory>
#include <typeinfo>
#include <vector>

#include "sim/contact/contact_rows.h"
#include "sim/contact/pair_search.h"
#include "sim/neighbor/cell_list.h"

namespace perigran {

// The scratch of the neighbour loop, kept from one evaluation to the next so that a step does not
// allocate: the cell list, the pair search's cell-ordered copies, the rows of the contacts found,
// and where each sphere's wall rows end.
struct NeighborScratch {
  SlabCellList cells;
  PairSearch pairs;
  ContactRows rows;
  std::vector<std::int32_t> wall_end; // where sphere i's wall rows end (spheres with rows only)
  NeighborScratch(double length, double cutoff) : cells(length, cutoff) {}

  // The wall model's search scratch (W::Scratch), made on first use: the wall stays const, and
  // one wall can serve several loops, each with its own working memory.
  template <class S> S& wall_scratch() {
    if (!wall_scratch_ || wall_scratch_type_ != &typeid(S)) {
      wall_scratch_ = std::make_shared<S>();
      wall_scratch_type_ = &typeid(S);
    }
    return *static_cast<S*>(wall_scratch_.get());
  }

private:
  std::shared_ptr<void> wall_scratch_;
  const std::type_info* wall_scratch_type_ = nullptr;
};

} // namespace perigran
