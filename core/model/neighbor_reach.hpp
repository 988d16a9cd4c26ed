#pragma once
// How far the neighbour list must reach (docs/model.md section 5), and what that costs, from
// the config alone: the validator refuses a reach whose cell grid or list would not fit.
#include "model/parameters.hpp"

namespace millfire {

// Every contact (centre distance < 2a) and, with the reaction on, every pair within d_ig.
double interaction_radius_of(const RunConfig& c);

// Cells of the grid the list is built on (cell size interaction radius + skin), over the
// vial's box: a count the grid numbers with an int.
double neighbor_grid_cells(const RunConfig& c);

// Entries the list would hold for a powder spread evenly through the vial, each grain
// listing every other within interaction radius + skin.
double neighbor_list_entries(const RunConfig& c);

}  // namespace millfire
