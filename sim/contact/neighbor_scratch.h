// What the neighbour loop (contact_forces.h) keeps from one force evaluation to the next.
#pragma once
#include <cstdint>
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
};

} // namespace perigran
