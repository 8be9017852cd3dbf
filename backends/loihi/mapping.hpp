#pragma once
// A model compiled for the chip: the lowered blocks, their pieces (one per core), each
// piece's resources and integer parameters, and where it sits. map_model runs the passes
// of chip_model.hpp in order; the emulator and the reports read the result.

#include <string>
#include <vector>

#include "chip_model.hpp"
#include "chip_profile.hpp"
#include "discretize.hpp"

namespace nefsim::loihi {

struct PieceResources {
  std::size_t compartments = 0, input_axons = 0, output_axon_slots = 0;
  std::size_t synapse_bits = 0;
};

/// A piece of a block, one core's worth, as the passes fill it in: split_blocks cuts it and
/// counts its resources, discretize_pieces gives its integer parameters, allocate_cores its
/// core (one piece per core).
struct MappedPiece : Piece {
  PieceResources resources;
  DiscretePiece discrete;
  std::size_t core = 0;
};

struct Mapping {
  ChipProfile profile;
  ChipModel chip;
  std::vector<MappedPiece> pieces;             // block order; a block's pieces are consecutive
  std::vector<std::size_t> block_first_piece;  // per block, and one past the end
  std::size_t cores = 0, chips = 0;
  double map_seconds = 0.0;
  std::vector<std::string> warnings;

  std::size_t compartments() const;
  /// Mean over cores of compartments used / compartments per core.
  double utilization() const;
  /// Compartments / neuron density (the paper's "theoretical area").
  double area_theoretical_mm2() const;
  /// Area per core x mean utilization x cores (the paper's "experimental area").
  double area_experimental_mm2() const;
  /// "ensemble 'ctrl'" or "block 'a -> b: readout' (of ensemble 'a')", with "piece 2/3".
  std::string describe_piece(std::size_t piece) const;
};

/// Lower, split, discretize, validate and allocate. Throws BuildError naming the object.
Mapping map_model(const BuiltModel& model, const ChipProfile& profile);

// The passes (one file each).
/// Synapse memory of one input axon with n dense 8-bit weights (loihi.md §1c): groups of at
/// most 64 weights, each (n x 8 + 10) bits rounded up to 64.
std::size_t synapse_bits_per_axon(std::size_t n_weights);
void split_blocks(Mapping& m);
void discretize_pieces(Mapping& m);
void validate_mapping(const Mapping& m);
void allocate_cores(Mapping& m);

}  // namespace nefsim::loihi
